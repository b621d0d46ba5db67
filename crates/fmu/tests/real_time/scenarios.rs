//! The real-time scenarios both heap tests run (`heap_calls.rs` with a counting global
//! allocator, `malloc_calls.rs` with an interposed malloc): every brake through the FMI 2.0
//! calls a real-time master makes, in every mode a rig meets (issue 26).

use ewb::ModelId;
use ewb::fmi::sys::*;
use ewb_test_support::fmi2::{DoStep, Free, Get, Instantiate, One, Set, SetI, Setup};

/// The FMI 2.0 calls of a Co-Simulation master, as C function pointers: from the shipped
/// library (`Library`) or the same generic functions linked in-process.
#[derive(Clone, Copy)]
pub struct Calls {
    pub instantiate: Instantiate,
    pub setup: Setup,
    pub enter_init: One,
    pub exit_init: One,
    pub set_real: Set,
    pub set_integer: SetI,
    pub get_real: Get,
    pub do_step: DoStep,
    pub free: Free,
}

impl Calls {
    /// A Co-Simulation instance named `name` of the FMU whose GUID is `guid`; the strings
    /// are made by the caller, outside any count of heap calls.
    ///
    /// # Safety
    /// The calls are one FMU library's; the instance is freed by `free`.
    unsafe fn instantiate_cs(
        &self,
        name: &std::ffi::CStr,
        guid: &std::ffi::CStr,
        callbacks: &fmi2CallbackFunctions,
    ) -> fmi2Component {
        // SAFETY: valid strings and callbacks, as fmi2Instantiate takes them.
        unsafe {
            (self.instantiate)(
                name.as_ptr(),
                fmi2Type_fmi2CoSimulation,
                guid.as_ptr(),
                c"file:///nowhere".as_ptr(),
                callbacks,
                0,
                0,
            )
        }
    }
}

/// The value reference of the variable `name` of brake `info`.
fn value_reference(info: &ewb::fmi::variables::FmuInfo, name: &str) -> u32 {
    info.value_reference(name)
        .unwrap_or_else(|| panic!("no variable {name}"))
        .0
}

/// How a scenario commands the brake.
#[derive(Clone, Copy, Debug)]
pub enum Drive {
    /// A bang-bang master: V_m = -amplitude once X_w exceeds 0.05 mm, +amplitude once it is
    /// below -0.05 mm: apply, release, lift-off and re-contact in a limit cycle (a square
    /// wave in time does not do: the slow motor drifts off the disc for good), saturation at
    /// V_max = 12 V when the amplitude exceeds it.
    Voltage { amplitude: f64 },
    /// control = force, F_req = 4 kN and 0 in turns of 0.7 s, sampled by the ECU at
    /// T_ctrl = 1 ms; under the unilateral law with a clearance x_gap = 0.1 mm, so that each
    /// release lifts the pads off and each apply brings them back.
    Force,
}

/// How the master counts its time.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Clock {
    /// t = n h.
    Multiplied,
    /// t += h, as Ecos and many C masters do (continuing from lastSuccessfulTime is the
    /// same sum): after some 8,000 steps of 1 ms its time is off n h by more than 1e-12 s.
    Added,
    /// t = n h moved by -2 ... 2 ulps, each step's size the difference of two such points.
    Jittered,
    /// A step size that changes every step (issue 33): h (0.5 + frac(n phi)), phi the golden
    /// ratio, from 0.5 h to 1.5 h, t += that.
    Changing,
}

impl Clock {
    /// The communication point of step n, given the master's previous point and step.
    fn point(self, n: u64, h: f64, previous: f64, last_h: f64) -> f64 {
        let exact = n as f64 * h;
        match self {
            Clock::Multiplied => exact,
            Clock::Added | Clock::Changing if n == 0 => 0.0,
            Clock::Added | Clock::Changing => previous + last_h,
            Clock::Jittered => {
                let ulp = exact.next_up() - exact;
                exact + ((n % 5) as f64 - 2.0) * ulp
            }
        }
    }

    /// The size of step n of a master whose steps are nominally h long.
    fn size(self, n: u64, h: f64, t: f64) -> f64 {
        match self {
            Clock::Jittered => self.point(n + 1, h, t, h) - t,
            Clock::Changing => h * (0.5 + (n as f64 * 0.618_033_988_749_895).fract()),
            Clock::Multiplied | Clock::Added => h,
        }
    }
}

/// One scenario: a drive, a contact law, a step size and a master's clock.
#[derive(Clone, Copy, Debug)]
pub struct Scenario {
    pub drive: Drive,
    /// 1 linear, 2 unilateral (the FMUs' default).
    pub contact: i32,
    pub h: f64,
    /// Simulated time [s].
    pub duration: f64,
    pub clock: Clock,
    /// Whether the importer declares h (`prepared_step_size`, issue 33): then its first step
    /// is counted too.
    pub declared: bool,
}

impl Scenario {
    pub fn name(&self) -> String {
        let law = if self.contact == 1 {
            "linear"
        } else {
            "unilateral"
        };
        let drive = match self.drive {
            Drive::Voltage { amplitude } => {
                format!("voltage +-{amplitude} V, {law}, h = {} s", self.h)
            }
            Drive::Force => format!("force 4 kN / 0 every 0.7 s, {law}, h = {} s", self.h),
        };
        let drive = match self.clock {
            Clock::Multiplied => drive,
            clock => format!("{drive}, clock {clock:?}"),
        };
        if self.declared {
            format!("{drive}, declared")
        } else {
            drive
        }
    }

    fn steps(&self) -> u64 {
        (self.duration / self.h).round() as u64
    }
}

/// The scenarios: lift-off and re-contact with and without saturation, the linear law, and
/// force-request mode with steps shorter than, equal to and longer than T_ctrl.
pub fn scenarios(duration: f64) -> Vec<Scenario> {
    let on = |drive, contact, h, clock| Scenario {
        drive,
        contact,
        h,
        duration,
        clock,
        declared: false,
    };
    let declared = |drive, contact, h, clock| Scenario {
        declared: true,
        ..on(drive, contact, h, clock)
    };
    let s = |drive, contact, h| on(drive, contact, h, Clock::Multiplied);
    vec![
        s(Drive::Voltage { amplitude: 12.0 }, 2, 1e-3),
        s(Drive::Voltage { amplitude: 15.0 }, 2, 1e-3),
        s(Drive::Voltage { amplitude: 15.0 }, 1, 1e-3),
        s(Drive::Force, 2, 1e-3),
        s(Drive::Force, 2, 2.5e-4),
        s(Drive::Force, 2, 4e-3),
        s(Drive::Force, 1, 1e-3),
        // Masters that count time otherwise (issue 32): the instants on their communication
        // points stay there, and no step is cut at a drifted one.
        on(Drive::Force, 2, 1e-3, Clock::Added),
        on(Drive::Force, 2, 2.5e-4, Clock::Added),
        on(Drive::Force, 2, 1e-3, Clock::Jittered),
        on(Drive::Voltage { amplitude: 12.0 }, 2, 1e-3, Clock::Added),
        // Issue 33: force mode at an h that is neither a divisor nor a multiple of T_ctrl (its
        // pieces between instants change from step to step), a step size that changes every
        // step, and a declared step size, counted from the first step.
        s(Drive::Force, 2, 3.7e-4),
        on(Drive::Voltage { amplitude: 12.0 }, 2, 1e-3, Clock::Changing),
        on(Drive::Force, 2, 1e-3, Clock::Changing),
        declared(
            Drive::Voltage { amplitude: 12.0 },
            2,
            1e-3,
            Clock::Multiplied,
        ),
        declared(Drive::Force, 2, 3.7e-4, Clock::Added),
    ]
}

/// What a run saw: heap calls after the first step (from the first, with a declared step
/// size), the steps counted, contact switches seen.
#[derive(Debug)]
pub struct Run {
    pub heap_calls: u64,
    pub steps: u64,
    /// Sign changes of X_w between steps (a lower bound on the switches).
    pub crossings: u64,
    /// Steps at which V_drive sat at the supply limit.
    pub saturated: u64,
}

/// Runs `scenario` on model `id`; `count(on)` starts (`true`) and stops counting heap calls
/// on this thread and returns the count so far. Between the calls only the FMI calls run:
/// every value reference and buffer is made before.
pub fn run(calls: Calls, id: ModelId, scenario: Scenario, count: &dyn Fn(bool) -> u64) -> Run {
    let info = ewb::brake_fmu::info(id);
    let vr = |name: &str| value_reference(&info, name);
    let (v_m, f_req, x_w, f_c, v_drive) =
        (vr("V_m"), vr("F_req"), vr("X_w"), vr("F_c"), vr("V_drive"));
    let (contact, control, x_gap) = (vr("contact"), vr("control"), vr("x_gap"));
    let prepared = vr("prepared_step_size");
    let name = std::ffi::CString::new(format!("real-time {id}")).unwrap();
    let guid = std::ffi::CString::new(info.guid.clone()).unwrap();
    let callbacks = ewb_test_support::fmi2::callbacks();
    let force = matches!(scenario.drive, Drive::Force);
    // SAFETY: valid strings and callbacks; the component is used only while it lives, with
    // arrays of the lengths given.
    unsafe {
        let c = calls.instantiate_cs(&name, &guid, &callbacks);
        assert!(!c.is_null(), "{id}: instantiation failed");
        let ok = fmi2Status_fmi2OK;
        assert_eq!((calls.set_integer)(c, &contact, 1, &scenario.contact), ok);
        assert_eq!(
            (calls.set_integer)(c, &control, 1, &(if force { 2 } else { 1 })),
            ok
        );
        if force && scenario.contact == 2 {
            assert_eq!((calls.set_real)(c, &x_gap, 1, &1e-4), ok);
        }
        if scenario.declared {
            assert_eq!((calls.set_real)(c, &prepared, 1, &scenario.h), ok);
        }
        assert_eq!((calls.setup)(c, 0, 0.0, 0.0, 0, 0.0), ok);
        assert_eq!((calls.enter_init)(c), ok);
        assert_eq!((calls.exit_init)(c), ok);
        let (input, steps) = (if force { f_req } else { v_m }, scenario.steps());
        let outputs = [f_c, x_w, v_drive];
        let mut y = [0.0; 3];
        let (mut crossings, mut saturated, mut last_x) = (0, 0, 0.0f64);
        let mut pushing = true;
        let (mut t, mut last_h) = (0.0, scenario.h);
        let first_counted = u64::from(!scenario.declared);
        for n in 0..steps {
            if n == first_counted {
                count(true);
            }
            t = scenario.clock.point(n, scenario.h, t, last_h);
            let h = scenario.clock.size(n, scenario.h, t);
            last_h = h;
            let u = match scenario.drive {
                Drive::Voltage { amplitude } => {
                    pushing = (pushing && last_x < 5e-5) || last_x < -5e-5;
                    if pushing { amplitude } else { -amplitude }
                }
                Drive::Force if ((t / 0.7) as u64).is_multiple_of(2) => 4000.0,
                Drive::Force => 0.0,
            };
            assert_eq!((calls.set_real)(c, &input, 1, &u), ok);
            let status = (calls.do_step)(c, t, h, 1);
            assert_eq!(status, ok, "{id}, {}: step {n}", scenario.name());
            assert_eq!((calls.get_real)(c, outputs.as_ptr(), 3, y.as_mut_ptr()), ok);
            if n > 0 && (y[1] < 0.0) != (last_x < 0.0) {
                crossings += 1;
            }
            saturated += u64::from(y[2].abs() == 12.0 && u.abs() > 12.0);
            last_x = y[1];
        }
        let heap_calls = count(false);
        (calls.free)(c);
        Run {
            heap_calls,
            steps: steps - first_counted,
            crossings,
            saturated,
        }
    }
}

/// Runs every scenario on every brake and asserts that none touched the heap after its
/// first step, that the scenarios met what they are for (switches under the unilateral
/// law, saturation beyond 12 V), and that at least `min_steps` steps were counted.
pub fn assert_no_heap_calls(
    calls_of: &dyn Fn(ModelId) -> Calls,
    duration: f64,
    min_steps: u64,
    count: &dyn Fn(bool) -> u64,
) {
    let mut failures = Vec::new();
    let mut counted = 0;
    for id in ModelId::ALL {
        let calls = calls_of(id);
        for scenario in scenarios(duration) {
            let r = run(calls, id, scenario, count);
            println!("{id}, {}: {r:?}", scenario.name());
            counted += r.steps;
            if scenario.contact == 2 {
                assert!(
                    r.crossings >= 2,
                    "{id}, {}: no lift-off: {r:?}",
                    scenario.name()
                );
            }
            if matches!(scenario.drive, Drive::Voltage { amplitude } if amplitude > 12.0) {
                assert!(
                    r.saturated > 0,
                    "{id}, {}: no saturation: {r:?}",
                    scenario.name()
                );
            }
            if r.heap_calls != 0 {
                failures.push(format!(
                    "{id}, {}: {} heap calls in {} steps",
                    scenario.name(),
                    r.heap_calls,
                    r.steps
                ));
            }
        }
    }
    assert!(counted >= min_steps, "only {counted} steps counted");
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// What a fleet of instances of one design did (issue 33): the heap calls of the first
/// instance's instantiation and initialisation (which make the design's ladders), the most of
/// any later one's, and those of every step after each instance's first.
#[derive(Debug)]
pub struct Fleet {
    pub first: u64,
    pub later: u64,
    pub stepping: u64,
    pub steps: u64,
    /// Steps that ended with the pads lifted.
    pub lifted: u64,
}

/// `size` instances of brake `id` (the default design with D_m 0.1 % up), stepped in turn at
/// 1 ms, each by the bang-bang master of [`Drive::Voltage`] at ±12 V, switching at ±0.01 mm
/// (lift-off and re-contact), `rounds` steps each.
pub fn fleet(
    calls: Calls,
    id: ModelId,
    size: usize,
    rounds: u64,
    count: &dyn Fn(bool) -> u64,
) -> Fleet {
    let info = ewb::brake_fmu::info(id);
    let vr = |name: &str| value_reference(&info, name);
    let (v_m, x_w, d_m) = (vr("V_m"), vr("X_w"), vr("D_m"));
    let guid = std::ffi::CString::new(info.guid.clone()).unwrap();
    let callbacks = ewb_test_support::fmi2::callbacks();
    let ok = fmi2Status_fmi2OK;
    let (mut first, mut later) = (0, 0);
    let h = 1e-3;
    // SAFETY: valid strings and callbacks; each component is used only while it lives.
    unsafe {
        let mut fleet = Vec::with_capacity(size);
        for k in 0..size {
            let name = std::ffi::CString::new(format!("fleet {id} {k}")).unwrap();
            count(true);
            let c = calls.instantiate_cs(&name, &guid, &callbacks);
            assert!(!c.is_null(), "{id}: instantiation {k} failed");
            assert_eq!((calls.setup)(c, 0, 0.0, 0.0, 0, 0.0), ok);
            assert_eq!((calls.enter_init)(c), ok);
            // A design of the fleet's own, so that no other test of the process holds its
            // ladders (tests run in parallel threads): the motor's friction 0.1 % up.
            let mut friction = 0.0;
            assert_eq!((calls.get_real)(c, &d_m, 1, &mut friction), ok);
            friction *= 1.001;
            assert_eq!((calls.set_real)(c, &d_m, 1, &friction), ok);
            assert_eq!((calls.exit_init)(c), ok);
            let made = count(false);
            if k == 0 {
                first = made;
            } else {
                later = later.max(made);
            }
            assert_eq!((calls.set_real)(c, &v_m, 1, &12.0), ok);
            assert_eq!((calls.do_step)(c, 0.0, h, 1), ok);
            fleet.push(c);
        }
        // Each instance's X_w and whether it is pushing.
        let mut state = vec![(0.0f64, true); size];
        let mut lifted = 0;
        count(true);
        for n in 1..rounds {
            for (&c, (x, pushing)) in fleet.iter().zip(state.iter_mut()) {
                *pushing = (*pushing && *x < 1e-5) || *x < -1e-5;
                let u = if *pushing { 12.0 } else { -12.0 };
                assert_eq!((calls.set_real)(c, &v_m, 1, &u), ok);
                assert_eq!((calls.do_step)(c, n as f64 * h, h, 1), ok);
                assert_eq!((calls.get_real)(c, &x_w, 1, x), ok);
                lifted += u64::from(*x < 0.0);
            }
        }
        let stepping = count(false);
        for c in fleet {
            (calls.free)(c);
        }
        Fleet {
            first,
            later,
            stepping,
            steps: (rounds - 1) * size as u64,
            lifted,
        }
    }
}

/// A thousand instances of one design: every step after each one's first free of heap calls,
/// and every instance after the first made with at most half the first one's heap calls (it
/// shares the design's ladders instead of making them; without the sharing they are equal).
pub fn assert_fleet_shares(calls: Calls, count: &dyn Fn(bool) -> u64) {
    let f = fleet(calls, ModelId::Benchmark, 1000, 1000, count);
    println!("1000 instances of EwbBenchmark: {f:?}");
    assert!(f.lifted > 0, "the fleet's pads never lifted off: {f:?}");
    assert_eq!(f.stepping, 0, "heap calls in {} steps: {f:?}", f.steps);
    assert!(2 * f.later <= f.first, "the instances do not share: {f:?}");
}
