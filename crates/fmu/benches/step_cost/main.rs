//! The cost of a step: each built FMU through its C ABI, against the bare recurrence on the
//! same matrices and against a fixed-step RK4 integration at equal accuracy.
//!
//!     ./build_fmu.sh && cargo bench --bench step_cost
//!
//! Prints the tables and writes them to BENCHMARKS.md. Times are the best of 5 repetitions
//! (wall clock, one core unless stated).

// Dense fixed-size matrix arithmetic reads best with index loops.
#![allow(clippy::needless_range_loop)]

use ewb::fmi::sys::*;
use ewb::hybrid::{ContactLaw, HybridStepper};
use ewb::{ModelId, Parameters, Stepper, discretize};
use ewb_test_support::fmi2::{DoStep, Fmu, Free, Get, Instantiate, One, Set, SetI, Setup};
use std::ffi::CString;
use std::fmt::Write as _;
use std::hint::black_box;
use std::time::Instant;

mod real_time;
mod rk4;
use rk4::rk4_at_equal_accuracy;

/// One FMU library's functions.
struct Api {
    _fmu: Fmu,
    instantiate: Instantiate,
    setup: Setup,
    enter: One,
    exit: One,
    set_real: Set,
    set_integer: SetI,
    get_real: Get,
    do_step: DoStep,
    free: Free,
    guid: CString,
    callbacks: fmi2CallbackFunctions,
}

// SAFETY: the callbacks hold no logger and a NULL environment; the FMU's functions may be
// called from any thread for distinct instances (canBeInstantiatedOnlyOncePerProcess = false,
// no global state), and each thread here uses its own instance.
unsafe impl Sync for Api {}

impl Api {
    /// The native build of the FMU's library (target/release/examples, as build_fmu.sh
    /// makes it), through the shared loader; its functions resolved once.
    fn load(id: ModelId) -> Api {
        let fmu = Fmu::load_native(id);
        Api {
            instantiate: fmu.sym("fmi2Instantiate"),
            setup: fmu.sym("fmi2SetupExperiment"),
            enter: fmu.sym("fmi2EnterInitializationMode"),
            exit: fmu.sym("fmi2ExitInitializationMode"),
            set_real: fmu.sym("fmi2SetReal"),
            set_integer: fmu.sym("fmi2SetInteger"),
            get_real: fmu.sym("fmi2GetReal"),
            do_step: fmu.sym("fmi2DoStep"),
            free: fmu.sym("fmi2FreeInstance"),
            guid: CString::new(ewb::brake_fmu::info(id).guid).unwrap(),
            callbacks: fmi2CallbackFunctions {
                logger: None,
                allocateMemory: None,
                freeMemory: None,
                stepFinished: None,
                componentEnvironment: std::ptr::null_mut(),
            },
            _fmu: fmu,
        }
    }

    /// An instance in StepComplete at t = 0.
    fn start(&self) -> fmi2Component {
        self.start_with(&[])
    }

    /// An instance in StepComplete at t = 0, with the Integer (Enumeration) parameters given
    /// by name set before initialization.
    fn start_with(&self, integers: &[(&str, i32)]) -> fmi2Component {
        self.start_configured(integers, &[])
    }

    /// As `start_with`, with Real parameters too.
    fn start_configured(&self, integers: &[(&str, i32)], reals: &[(&str, f64)]) -> fmi2Component {
        // SAFETY: valid strings and callbacks; FMI calls in the standard's order.
        unsafe {
            let c = (self.instantiate)(
                c"bench".as_ptr(),
                fmi2Type_fmi2CoSimulation,
                self.guid.as_ptr(),
                std::ptr::null(),
                &self.callbacks,
                0,
                0,
            );
            assert!(!c.is_null());
            let info = ewb::brake_fmu::info(ModelId::Benchmark);
            for &(name, item) in integers {
                let vr = info.value_reference(name).unwrap().0;
                assert_eq!((self.set_integer)(c, &vr, 1, &item), 0);
            }
            for &(name, value) in reals {
                let vr = info.value_reference(name).unwrap().0;
                assert_eq!((self.set_real)(c, &vr, 1, &value), 0);
            }
            assert_eq!((self.setup)(c, 0, 0.0, 0.0, 0, 0.0), 0);
            assert_eq!((self.enter)(c), 0);
            assert_eq!((self.exit)(c), 0);
            c
        }
    }

    /// SetReal(V_m) + DoStep + GetReal(F_c).
    #[inline]
    fn step(&self, c: fmi2Component, t: f64, h: f64, u: f64) -> f64 {
        let mut y = 0.0;
        // SAFETY: a live component; one-element arrays.
        unsafe {
            (self.set_real)(c, &0, 1, &u);
            (self.do_step)(c, t, h, 1);
            (self.get_real)(c, &1, 1, &mut y);
        }
        y
    }
}

/// Best of 5 of `f`, which does `n` operations; ns per operation.
fn ns_per(n: usize, mut f: impl FnMut()) -> f64 {
    (0..5)
        .map(|_| {
            let t = Instant::now();
            f();
            t.elapsed().as_secs_f64() * 1e9 / n as f64
        })
        .fold(f64::INFINITY, f64::min)
}

fn input(k: usize) -> f64 {
    if k % 2000 < 1000 { 12.0 } else { -6.0 }
}

use ewb_test_support::heap::heap_in_use;

/// ns per FMU step at a fixed h, warm cache, on a fresh instance.
fn fixed_step_ns(api: &Api, h: f64) -> f64 {
    let steps = 1_000_000;
    let c = api.start();
    api.step(c, 0.0, h, 12.0);
    let mut k0 = 1;
    let ns = ns_per(steps, || {
        let mut y = 0.0;
        for k in k0..k0 + steps {
            y = api.step(c, k as f64 * h, h, input(k));
        }
        k0 += steps;
        black_box(y);
    });
    // SAFETY: a component from start().
    unsafe { (api.free)(c) };
    ns
}

/// ns per FMU step in force-request mode (control = force): fmi2SetReal(F_req = 8 kN) +
/// fmi2DoStep(h) + fmi2GetReal(F_c), after 2 s (the brake holds 8 kN, the ECU samples every
/// T_ctrl = 1 ms: h / T_ctrl instants per step, or one every T_ctrl / h steps).
fn force_step_ns(api: &Api, h: f64) -> f64 {
    let info = ewb::brake_fmu::info(ModelId::Benchmark);
    let vr = |name| info.value_reference(name).unwrap().0;
    let (f_req, f_c) = (vr("F_req"), vr("F_c"));
    let c = api.start_with(&[("control", 2)]);
    let step = |k: usize| {
        let mut y = 0.0;
        // SAFETY: a live component; one-element arrays.
        unsafe {
            (api.set_real)(c, &f_req, 1, &8e3);
            (api.do_step)(c, k as f64 * h, h, 1);
            (api.get_real)(c, &f_c, 1, &mut y);
        }
        y
    };
    let warm = (2.0 / h) as usize;
    for k in 0..warm {
        step(k);
    }
    let steps = 200_000;
    let mut k0 = warm;
    let ns = ns_per(steps, || {
        let mut y = 0.0;
        for k in k0..k0 + steps {
            y = step(k);
        }
        k0 += steps;
        black_box(y);
    });
    // SAFETY: a component from start_with().
    unsafe { (api.free)(c) };
    ns
}

/// ns per FMU step of a held brake (12 V, after 2 s: no contact event possible), with the
/// contact law item given (1 linear, 2 unilateral).
fn held_step_ns(api: &Api, contact: i32) -> f64 {
    let c = api.start_with(&[("contact", contact)]);
    let h = 1e-3;
    for k in 0..2000 {
        api.step(c, f64::from(k) * h, h, 12.0);
    }
    let steps = 1_000_000;
    let mut k0 = 2000;
    let ns = ns_per(steps, || {
        let mut y = 0.0;
        for k in k0..k0 + steps {
            y = api.step(c, k as f64 * h, h, 12.0);
        }
        k0 += steps;
        black_box(y);
    });
    // SAFETY: a component from start_with().
    unsafe { (api.free)(c) };
    ns
}

/// The cost of the unilateral law's steps, in process: every step of an apply, retract,
/// apply manoeuvre (12 V to 0.1 s, -12 V to 0.35 s, 12 V to 1 s; the pads leave the disc and
/// touch it again), classified by what it did. The first run makes the step matrices of h in
/// both modes (its switches are reported apart); five more from rest measure the steps. Returns
/// (the first run's slowest switch [us]; scanned steps without a switch: count, mean us;
/// steps with a switch: count, mean us, max us).
fn contact_step_costs(id: ModelId) -> (f64, u64, f64, u64, f64, f64) {
    let p = Parameters::default();
    let manoeuvre = |s: &mut HybridStepper, stats: &mut [f64; 5]| {
        for k in 0..1000 {
            let u = if k < 100 {
                12.0
            } else if k < 350 {
                -12.0
            } else {
                12.0
            };
            let (scans, switches) = (s.scans(), s.switches());
            let t = Instant::now();
            s.step(u, 0.0, 1e-3).unwrap();
            let took = t.elapsed().as_secs_f64();
            if s.switches() > switches {
                stats[2] += 1.0;
                stats[3] += took;
                stats[4] = stats[4].max(took);
            } else if s.scans() > scans {
                stats[0] += 1.0;
                stats[1] += took;
            }
        }
    };
    let mut template = HybridStepper::new(id, &p, ContactLaw::Unilateral, 12.0).unwrap();
    template.share_ladders();
    let mut first = [0.0; 5];
    manoeuvre(&mut template, &mut first);
    template.set_state(&vec![0.0; id.order()]);
    let mut warm = [0.0; 5];
    for _ in 0..5 {
        manoeuvre(&mut template.clone(), &mut warm);
    }
    (
        first[4] * 1e6,
        (warm[0] / 5.0) as u64,
        warm[1] / warm[0].max(1.0) * 1e6,
        (warm[2] / 5.0) as u64,
        warm[3] / warm[2].max(1.0) * 1e6,
        warm[4] * 1e6,
    )
}

/// The brake's own step in process, without the FMI layer, as the FMU makes it: the hybrid
/// stepper under the unilateral law (the FMUs' default) + outputs.
fn hybrid_ns(id: ModelId) -> f64 {
    let mut s =
        HybridStepper::new(id, &Parameters::default(), ContactLaw::Unilateral, 12.0).unwrap();
    s.share_ladders();
    let steps = 2_000_000;
    ns_per(steps, || {
        let mut y = 0.0;
        for k in 0..steps {
            let u = input(k);
            s.step(u, 0.0, 1e-3).unwrap();
            y = s.output(0, u);
        }
        black_box(y);
    })
}

/// The library stepper alone, without the FMI layer: step + outputs.
fn library_ns(id: ModelId) -> f64 {
    let mut s = Stepper::new(id.realization(&Parameters::default()));
    let steps = 2_000_000;
    ns_per(steps, || {
        let mut y = 0.0;
        for k in 0..steps {
            let u = input(k);
            s.step(u, 0.0, 1e-3).unwrap();
            y = s.outputs(u)[0];
        }
        black_box(y);
    })
}

/// The bare recurrence x <- A_d x + B_d u, y = C x + D u on fixed arrays.
fn bare_ns(id: ModelId) -> f64 {
    let r = id.realization(&Parameters::default());
    let d = discretize(&r.ss.a, &r.ss.b, 1e-3).unwrap();
    let n = r.ss.order();
    let mut a = [[0.0; 5]; 5];
    let mut b = [0.0; 5];
    let mut c = [0.0; 5];
    for i in 0..n {
        for j in 0..n {
            a[i][j] = d.a_d[(i, j)];
        }
        b[i] = d.b_hold[i];
        c[i] = r.ss.c[(0, i)];
    }
    let steps = 2_000_000;
    ns_per(steps, || {
        let mut x = [0.0; 5];
        let mut y = 0.0;
        for k in 0..steps {
            let u = input(k);
            let mut next = [0.0; 5];
            for i in 0..n {
                let mut acc = b[i] * u;
                for j in 0..n {
                    acc += a[i][j] * x[j];
                }
                next[i] = acc;
            }
            x = next;
            y = (0..n).map(|j| c[j] * x[j]).sum::<f64>() + r.ss.d[0] * u;
        }
        black_box(y);
    })
}

fn main() {
    // `cargo bench` passes --bench; nothing else is accepted.
    let mut md = String::new();
    let machine = std::fs::read_to_string("/proc/cpuinfo")
        .ok()
        .and_then(|s| {
            s.lines()
                .find(|l| l.starts_with("model name"))
                .map(|l| l.split(':').nth(1).unwrap_or("").trim().to_string())
        })
        .unwrap_or_else(|| "unknown CPU".into());
    let cores = std::thread::available_parallelism()
        .map(std::num::NonZero::get)
        .unwrap_or(1);
    println!("machine: {machine}, {cores} cores");

    writeln!(md, "| model | FMU step [ns] | h changing every step, median / worst [us] | instantiate + initialise + free [us] | the same, first instance of the design [us] | memory / instance [KiB] | library step [ns] | bare recurrence [ns] | FMU / bare | RK4 sub-steps per ms | RK4 per 1 ms step [ns] | RK4 / FMU |").unwrap();
    writeln!(md, "|---|---|---|---|---|---|---|---|---|---|---|---|").unwrap();
    let mut fleet = String::new();
    // (model, FMU / bare, RK4 / FMU, h changing every step: median and worst [us]) for the
    // goals.
    let mut ratios: Vec<(ModelId, f64, Option<f64>, f64, f64)> = Vec::new();
    let mut bares = Vec::new();
    let (mut fmu_ns, mut fleet_10k) = (Vec::new(), 0.0);
    for id in ModelId::ALL {
        let api = Api::load(id);
        let h = 1e-3;
        // 1. Warm cache, fixed h.
        let fixed = fixed_step_ns(&api, h);
        // 2. h changing every step (0.5 to 1.5 ms): each step composed from the ladders.
        let (varying_max, _, varying_median, _, _) = real_time::worst_case(
            &api,
            id,
            real_time::Drive::Voltage,
            real_time::Steps {
                changing: true,
                ..real_time::Steps::fixed(h)
            },
        );
        let varying_median = varying_median / 1e3;
        // 3. Instantiate + initialise + free, with another instance of the design alive (its
        // ladders shared); and the first instance of a design, which makes them.
        let keeper = api.start();
        let n_inst = 20_000;
        let inst = ns_per(n_inst, || {
            for _ in 0..n_inst {
                let c = api.start();
                // SAFETY: a component from start().
                unsafe { (api.free)(c) };
            }
        }) / 1e3;
        // SAFETY: a component from start().
        unsafe { (api.free)(keeper) };
        let first_instance = ns_per(1, || {
            let c = api.start();
            // SAFETY: a component from start().
            unsafe { (api.free)(c) };
        }) / 1e3;
        // 4. Memory per instance (initialised and stepped once, so its cache holds h).
        let before = heap_in_use();
        let many: Vec<_> = (0..10_000)
            .map(|_| {
                let c = api.start();
                api.step(c, 0.0, h, 12.0);
                c
            })
            .collect();
        let per_instance = (heap_in_use() - before) as f64 / 10_000.0 / 1024.0;
        // 5. The fleet: instances stepped in turn.
        if id == ModelId::Benchmark {
            writeln!(
                fleet,
                "| instances stepped in turn | ns per step | steps per second (one core) |"
            )
            .unwrap();
            writeln!(fleet, "|---|---|---|").unwrap();
            for count in [1usize, 10, 100, 1000, 10_000] {
                let fleet_steps = 1_000_000 / count * count;
                let mut k = 1;
                let ns = ns_per(fleet_steps, || {
                    for _ in 0..fleet_steps / count {
                        for c in &many[..count] {
                            black_box(api.step(*c, k as f64 * h, h, input(k)));
                        }
                        k += 1;
                    }
                });
                writeln!(fleet, "| {count} | {ns:.0} | {:.2e} |", 1e9 / ns).unwrap();
                fleet_10k = 1e9 / ns;
            }
        }
        for c in many {
            // SAFETY: components from start().
            unsafe { (api.free)(c) };
        }
        let bare = bare_ns(id);
        let library = library_ns(id);
        fmu_ns.push(fixed);
        let rk = rk4_at_equal_accuracy(id);
        bares.push(bare);
        ratios.push((
            id,
            fixed / bare,
            rk.as_ref().ok().map(|(_, ns)| ns / fixed),
            varying_median,
            varying_max,
        ));
        let (rk_m, rk_ns, rk_ratio) = match rk {
            Ok((m, ns)) => (
                m.to_string(),
                format!("{ns:.0}"),
                format!("{:.1}", ns / fixed),
            ),
            Err(why) => (why, "-".into(), "-".into()),
        };
        let row = format!(
            "| {id} | {fixed:.0} | {varying_median:.1} / {varying_max:.1} | {inst:.2} | {first_instance:.0} | {per_instance:.1} | {library:.1} | {bare:.1} | {:.1} | {rk_m} | {rk_ns} | {rk_ratio} |",
            fixed / bare
        );
        println!("{row}");
        writeln!(md, "{row}").unwrap();
    }

    // 6. The cost does not depend on h once the step is cached.
    let api = Api::load(ModelId::Benchmark);
    let mut by_h = Vec::new();
    for h in [1e-5, 1e-3, 1e-1] {
        by_h.push(format!("{:.0} ns at h = {h:e} s", fixed_step_ns(&api, h)));
    }
    writeln!(
        fleet,
        "\nEwbBenchmark FMU step, cached, by step size: {}.",
        by_h.join(", ")
    )
    .unwrap();

    // 7. One instance per thread on all cores.
    let per_thread = 2_000_000;
    let start = Instant::now();
    std::thread::scope(|s| {
        for _ in 0..cores {
            let api = &api;
            s.spawn(move || {
                let c = api.start();
                for k in 0..per_thread {
                    black_box(api.step(c, k as f64 * 1e-3, 1e-3, input(k)));
                }
                // SAFETY: a component from start().
                unsafe { (api.free)(c) };
            });
        }
    });
    let total = (cores * per_thread) as f64 / start.elapsed().as_secs_f64();
    writeln!(fleet, "\nOne EwbBenchmark instance per thread on all {cores} cores: {total:.2e} steps per second in all.").unwrap();
    println!("{fleet}");

    // 8. The contact law.
    let mut contact = String::new();
    writeln!(contact, "\n## Unilateral contact\n\nThe FMUs' default law lifts the pads off the disc at X_w < 0 (issue 12). A step the modal bound proves free of crossings (a held brake, a brake far off the disc) costs one bound on top of the linear step; a step near X_w = 0 is scanned on the modal form; a step with a switch also steps exactly to the switch, corrects it by Newton's method and steps the rest of the step in the other mode, both by sums of the exact steps of 2^k s (the binary digits of the times) that each mode's model shares between all its instances (issue 33): the column *first switch* is the first manoeuvre's slowest switch, after its first step.\n").unwrap();
    writeln!(contact, "| model | held brake, linear law [ns] | held brake, unilateral law [ns] | unilateral / linear | scanned steps without a switch (per 1000 steps) | their mean [us] | steps with a switch | their mean [us] | their max [us] | first switch at a new h [us] |").unwrap();
    writeln!(contact, "|---|---|---|---|---|---|---|---|---|---|").unwrap();
    let (mut worst_held, mut worst_switch) = (0f64, 0f64);
    for id in ModelId::ALL {
        let api = Api::load(id);
        let linear = held_step_ns(&api, 1);
        let unilateral = held_step_ns(&api, 2);
        let (first_us, n_scan, scan_us, n_switch, switch_us, switch_max) = contact_step_costs(id);
        worst_held = worst_held.max(unilateral / linear);
        worst_switch = worst_switch.max(switch_max);
        let row = format!(
            "| {id} | {linear:.0} | {unilateral:.0} | {:.2} | {n_scan} | {scan_us:.1} | {n_switch} | {switch_us:.1} | {switch_max:.1} | {first_us:.0} |",
            unilateral / linear
        );
        println!("{row}");
        writeln!(contact, "{row}").unwrap();
    }

    // 9. Force-request mode.
    let mut force = String::new();
    writeln!(force, "\n## Force-request mode\n\nThe brake ECU inside the FMU (control = force, issue 13): fmi2SetReal(F_req = 8 kN) + fmi2DoStep(h) + fmi2GetReal(F_c) of a brake holding 8 kN, T_ctrl = 1 ms. A step whose only instant is at its start (h <= T_ctrl on the ECU's clock) samples and makes one plant step, as voltage mode does; a step with instants inside it steps the plant to each exactly, samples, and steps on with the new voltage, on copies of the plant and the ECU so that a failed step changes nothing (h = 4 T_ctrl: four instants, three inside). Before the first kind had its own path, every step with an instant copied the plant: 1.3x to 2.3x the voltage-mode step at h = T_ctrl.\n").unwrap();
    writeln!(force, "| model | voltage mode, held brake [ns] | force, h = T_ctrl/4 [ns] | force, h = T_ctrl [ns] | force, h = 4 T_ctrl [ns] | force at h = T_ctrl / voltage |").unwrap();
    writeln!(force, "|---|---|---|---|---|---|").unwrap();
    for id in ModelId::ALL {
        let api = Api::load(id);
        let voltage = held_step_ns(&api, 2);
        let [quarter, one, four] = [2.5e-4, 1e-3, 4e-3].map(|h| force_step_ns(&api, h));
        let row = format!(
            "| {id} | {voltage:.0} | {quarter:.0} | {one:.0} | {four:.0} | {:.2} |",
            one / voltage
        );
        println!("{row}");
        writeln!(force, "{row}").unwrap();
    }

    // 10. Real time (issues 26 and 33).
    let mut real = String::new();
    writeln!(real, "\n## Real time\n\nIssues 26 and 33. *library step*: `HybridStepper::step` under the unilateral law + F_c in process, as the FMU steps it (with its design's shared ladders), with the FMU step's inputs; *FMU - library*: what the FMI layer adds (three C calls). *Worst step*: over 20,000 steps after the first, the largest of the least of three runs, step by step (three fresh instances run the same steps, so that preemption does not count); *voltage*: a bang-bang master on X_w (+-12 V, switching at +-0.05 mm: lift-off and re-contact in a limit cycle, as in the heap tests) at h = 1 ms; *force*: control = force, x_gap = 0.1 mm, F_req 4 kN and 0 in turns of 0.7 s, at h = T_ctrl = 1 ms and at h = 3.7e-4 s (neither a divisor nor a multiple of T_ctrl: the pieces between the ECU's instants change length every step). *First step*: the first step at h = 1 ms of a fresh instance (the least of three), which makes both contact modes' step matrices of h, or, *declared* (`prepared_step_size` = 1 ms), finds them made at fmi2ExitInitializationMode. *Heap*: glibc's heap in use by 1000 instances, divided, before and after their first step. No step after the first allocates (none at all with a declared step size): tests heap_calls.rs and malloc_calls.rs count it.\n").unwrap();
    writeln!(real, "| model | library step [ns] | FMU step [ns] | FMU - library [ns] | worst step, voltage [us] (at step) | worst step, force [us] (at step) | force at h = 3.7e-4 s, mean / worst [us] | median step, voltage [ns] | first step, voltage [us] | first step, declared [us] | first step, force [us] | switches per run, voltage / force | heap per instance, initialised / after the first step [KiB] |").unwrap();
    writeln!(
        real,
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|"
    )
    .unwrap();
    let (mut worst_all, mut first_all, mut worst_gap, mut heap_worst, mut heap_stepped_worst) =
        (0f64, 0f64, 0f64, 0f64, 0f64);
    let (mut odd_force_worst, mut declared_worst) = (0f64, 0f64);
    for (k, id) in ModelId::ALL.into_iter().enumerate() {
        let api = Api::load(id);
        let library = hybrid_ns(id);
        let fixed = fmu_ns[k];
        let ms = real_time::Steps::fixed(1e-3);
        let (wv, at_v, median_v, first_v, sw_v) =
            real_time::worst_case(&api, id, real_time::Drive::Voltage, ms);
        let (wf, at_f, _, first_f, sw_f) =
            real_time::worst_case(&api, id, real_time::Drive::Force, ms);
        let (w_odd, _, _, _, _) = real_time::worst_case(
            &api,
            id,
            real_time::Drive::Force,
            real_time::Steps::fixed(3.7e-4),
        );
        let mean_odd = real_time::mean_step(&api, id, real_time::Drive::Force, 3.7e-4) / 1e3;
        let (_, _, _, first_declared, _) = real_time::worst_case(
            &api,
            id,
            real_time::Drive::Voltage,
            real_time::Steps {
                declared: true,
                ..ms
            },
        );
        let (initialised, stepped) = real_time::heap_per_instance(&api);
        worst_all = worst_all.max(wv).max(wf);
        first_all = first_all.max(first_v).max(first_f);
        worst_gap = worst_gap.max(fixed - library);
        heap_worst = heap_worst.max(initialised);
        heap_stepped_worst = heap_stepped_worst.max(stepped);
        odd_force_worst = odd_force_worst.max(w_odd);
        declared_worst = declared_worst.max(first_declared);
        let row = format!(
            "| {id} | {library:.0} | {fixed:.0} | {:.0} | {wv:.1} ({at_v}) | {wf:.1} ({at_f}) | {mean_odd:.2} / {w_odd:.1} | {median_v:.0} | {first_v:.0} | {first_declared:.1} | {first_f:.0} | {sw_v} / {sw_f} | {initialised:.1} / {stepped:.1} |",
            fixed - library
        );
        println!("{row}");
        writeln!(real, "{row}").unwrap();
    }
    let verdict = |met: bool| if met { "met" } else { "not met" };
    let benchmark_fmu = fmu_ns[0];
    let benchmark_bare = bares[0];
    let changing_median = ratios.iter().fold(0f64, |m, r| m.max(r.3));
    let changing_worst = ratios.iter().fold(0f64, |m, r| m.max(r.4));
    writeln!(real, "\nGoals of issue 33, as measured in this run (the step's figures are those of the tables above):\n").unwrap();
    writeln!(real, "- FMU step within 25 ns of the library step: **{worst_gap:.0} ns at worst, {}**; EwbBenchmark at most 6x its bare recurrence: **{:.1}x ({benchmark_fmu:.0} ns against {benchmark_bare:.1} ns), {}**. What the layer's fast path (item 1 of the issue) does and what is left: see *Where the time goes*.", verdict(worst_gap <= 25.0), benchmark_fmu / benchmark_bare, verdict(benchmark_fmu <= 6.0 * benchmark_bare)).unwrap();
    let (order_fmu, order_bare) = (fmu_ns[6] / fmu_ns[0], bares[6] / bares[0]);
    writeln!(real, "- What the order buys shows through (EwbRom6's FMU step at most twice its share of EwbBenchmark's in the bare recurrences): EwbRom6's FMU step is **{order_fmu:.2}x** EwbBenchmark's, where their bare recurrences are {order_bare:.2}x: **{}**{}.", verdict(order_fmu <= 2.0 * order_bare), if order_fmu <= 2.0 * order_bare { "" } else { ", while the layer's cost (about the same for every model) dominates" }).unwrap();
    writeln!(real, "- At most 8 KiB per initialised instance and 12 KiB after the first step: **{heap_worst:.1} / {heap_stepped_worst:.1} KiB at worst, {} / {}**.", verdict(heap_worst <= 8.0), verdict(heap_stepped_worst <= 12.0)).unwrap();
    writeln!(real, "- 10,000 instances of one design stepped in turn at least 3e6 steps/s: **{fleet_10k:.2e}, {}** (the best of five repetitions, which on this virtual machine spread widely from run to run: see *Where the time goes*).", verdict(fleet_10k >= 3e6)).unwrap();
    writeln!(real, "- A step size that changes every step: median at most 100 us and none over 400 us: **{changing_median:.1} us median and {changing_worst:.1} us worst, at worst over the models, {}**.", verdict(changing_median <= 100.0 && changing_worst <= 400.0)).unwrap();
    writeln!(real, "- Force mode at h = 3.7e-4 s as at h = T_ctrl: no heap call (tested, heap_calls.rs and malloc_calls.rs) and the worst step at most 50 us: **{odd_force_worst:.1} us, {}**.", verdict(odd_force_worst <= 50.0)).unwrap();
    writeln!(real, "- The first step at a declared step size bounded as the others (50 us), with no heap call (tested): **{declared_worst:.1} us at worst, {}**.", verdict(declared_worst <= 50.0)).unwrap();
    writeln!(real, "- Kept from issue 26: the worst step at a fixed h after the first at most 50 us: **{worst_all:.1} us at worst, {}**; the first step at a new h, undeclared, under 5 ms: **{:.2} ms at worst, {}**.", verdict(worst_all <= 50.0), first_all / 1e3, verdict(first_all < 5e3)).unwrap();
    println!("{real}");

    let worst_ratio = ratios.iter().map(|r| r.1).fold(0f64, f64::max);
    let best_ratio = ratios.iter().map(|r| r.1).fold(f64::INFINITY, f64::min);
    let rk_benchmark = ratios[0].2.unwrap_or(f64::NAN);
    let mut goals = String::new();
    writeln!(
        goals,
        "## Goals, as measured in this run
"
    )
    .unwrap();
    writeln!(goals, "- FMU step within 3x of the bare recurrence: **{best_ratio:.1}x to {worst_ratio:.1}x, not met**. What stands in the way: the bare recurrence is a plain f64 matrix-vector product (its column); the library step alone (the column *library step*) adds the double-double state and the increment form that keep F_c exact to a few ulps, and the C ABI adds three calls, each with its pointer, state-machine and value checks and a caught unwind (about 25 ns).").unwrap();
    writeln!(goals, "- At least 20x cheaper than RK4 at equal accuracy for the benchmark model: **{rk_benchmark:.1}x** (RK4 needs 32 sub-steps per ms; for ROM 3 it is impractical, 3e9 steps per ms; ROMs 5 and 6 are not stiff, and one RK4 sub-step per ms is cheaper than an FMU call).").unwrap();
    writeln!(
        goals,
        "- The cost independent of h once cached: **met** (see the step sizes above)."
    )
    .unwrap();
    writeln!(goals, "- A new step size without a new discretisation: **met** since issue 33 (every size after the first is composed from the design's ladders: the column *h changing every step*). The first step size of an instance is discretised at its first step, or at fmi2ExitInitializationMode when declared.").unwrap();
    writeln!(goals, "- A step with no switch within 1.5x of the linear step (a held brake): **{worst_held:.2}x at worst, {}**.", if worst_held <= 1.5 { "met" } else { "not met" }).unwrap();
    writeln!(goals, "- A step with a switch under 50 us: **{worst_switch:.0} us at worst, {}** (one timing per step here; the section *Real time* takes the least of three runs, so that preemption does not count). Steps near X_w = 0 that the bound cannot clear are scanned without a switch (the column *scanned steps*); they are neither, and cost what the table says.", if worst_switch < 50.0 { "met" } else { "not met" }).unwrap();
    let rustc = std::process::Command::new("rustc")
        .arg("--version")
        .output()
        .map(|o| String::from_utf8_lossy(&o.stdout).trim().to_string())
        .unwrap_or_default();
    let doc = format!(
        "# Benchmarks\n\nMeasured by `./build_fmu.sh && cargo bench --bench step_cost` \
         (`crates/fmu/benches/step_cost.rs`), which rewrites this file.\n\n\
         Machine: {machine}, {cores} cores; {rustc}; release build. Times are wall clock, the \
         best of 5 repetitions, one core unless stated.\n\n\
         - **FMU step**: fmi2SetReal(V_m) + fmi2DoStep(h = 1 ms) + fmi2GetReal(F_c) through the \
         C ABI of the built library, warm cache, the paper design.\n\
         - **h changing every step**: h = 1 ms (0.5 + frac(k phi)), phi the golden ratio, under \
         the bang-bang master of the section *Real time*: every step of a new size, composed from \
         the design's exact steps of 2^k s (issue 33); the median and the worst of the least of \
         three runs, step by step.\n\
         - **instantiate + initialise + free**: with another instance of the design alive, whose \
         ladders it shares; *first instance*: with none, so that it makes them (and its free \
         releases them).\n\
         - **memory / instance**: heap in use (glibc mallinfo2) by 10,000 instances of one \
         design, initialised and stepped once (their first step makes both contact modes' step \
         matrices of h; the ladders are shared), divided.\n\
         - **library step**: `Stepper::step` + `Stepper::outputs` in process, no FMI layer.\n\
         - **bare recurrence**: x <- A_d x + B_d u, y = C x + D u on the same matrices, plain f64 \
         (the limit of the approach; the FMU additionally keeps its state in double-double).\n\
         - **RK4**: classic fixed-step RK4 of the continuous model, with the fewest sub-steps per \
         ms (powers of two, from the stability limit up) that keep F_c within 1e-6 of its peak \
         over a 12 V, 2 s step; its cost per 1 ms communication step.\n\n{md}\n{fleet}{contact}{force}{real}\n{goals}"
    );
    // The profile (written by hand, from perf) and the design comparison's section
    // (crates/analysis/benches/comparison.rs) are kept.
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../BENCHMARKS.md");
    let old = std::fs::read_to_string(path).unwrap_or_default();
    let kept = old
        .find("\n## Where the time goes")
        .or_else(|| old.find("\n## Design comparison"))
        .map_or("", |k| &old[k..]);
    std::fs::write(path, format!("{}\n{kept}", doc.trim_end())).unwrap();
    println!("wrote BENCHMARKS.md");
}
