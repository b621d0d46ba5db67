//! A zoo of ordinary masters (issue 32), each on every brake in both control modes, against
//! the plain master (FMI 2.0 Co-Simulation at t = k h): a clock that adds up its steps
//! (t += h), communication points moved by a few ulps, every communication interval cut at
//! random, FMI 3.0 with Event Mode and early return continuing from lastSuccessfulTime with
//! the inputs set in Event Mode (the first one after initialization too), and an FMU state
//! handed from FMI 2.0 to FMI 3.0 and back, in Co-Simulation and Model Exchange. Every run's
//! outputs must equal the plain master's to 1e-9 of their peak; the state hand-overs and the
//! added clock bit for bit. The runs take 12 s of 1 ms steps: an added clock parts from
//! t = k h by more than 1e-12 s (the ECU's old tolerance) from about 8 s on.
//!
//! The libraries are the shipped ones where `EWB_FMU_LIBRARIES` and `EWB_FMU3_LIBRARIES` name
//! them (scripts/test.sh: natively, and under Wine and QEMU), else the native builds.

// The helpers pass the instances the FMU made back to its functions.
#![allow(clippy::not_unsafe_ptr_arg_deref)]

use ewb::ModelId;
use ewb::fmi::sys::{fmi2Component, fmi2EventInfo};
use ewb_test_support::fmi2::{self, Fmu, vr, vrs};
use ewb_test_support::fmi3::{self, Fmu3};

const H: f64 = 1e-3;
const STEPS: u32 = 12_000;
const OUTPUTS: [&str; 6] = ["F_c", "T_b", "X_w", "theta_m", "omega_m", "V_drive"];

/// The outputs at each communication point (k + 1) h.
type Trace = Vec<[f64; 6]>;

#[derive(Clone, Copy, Debug, PartialEq)]
enum Control {
    Voltage,
    Force,
}

const CONTROLS: [Control; 2] = [Control::Voltage, Control::Force];

/// The input over [k h, (k + 1) h]: 12 V and -12 V in turns of a second (apply, release
/// with lift-off, re-contact), or F_req 4 kN and 0 likewise, under the unilateral law.
fn input(control: Control, k: u32) -> (&'static str, f64) {
    let on = (k / 1000).is_multiple_of(2);
    match control {
        Control::Voltage => ("V_m", if on { 12.0 } else { -12.0 }),
        Control::Force => ("F_req", if on { 4000.0 } else { 0.0 }),
    }
}

/// How an FMI 2.0 master counts and cuts its time.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Clock {
    /// t = k h.
    Multiplied,
    /// t += h.
    Added,
    /// t = k h moved by -2 ... 2 ulps.
    Jittered,
    /// Every 25th [k h, (k + 1) h] cut at random into one to three steps (each piece is a
    /// step size of its own, whose first step makes its step matrices: some 0.5 ms).
    Cut,
}

fn jittered(k: u32) -> f64 {
    let exact = f64::from(k) * H;
    let ulp = exact.next_up() - exact;
    exact + (f64::from(k % 5) - 2.0) * ulp
}

/// A small deterministic generator (xorshift), for the cuts.
struct Cuts(u64);

impl Cuts {
    fn fraction(&mut self) -> f64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
}

// ---- FMI 2.0 ----

fn setup2(fmu: &Fmu, name: &str, control: Control) -> fmi2Component {
    let c = fmu.instantiate(name);
    if control == Control::Force {
        assert_eq!(fmu.set_int(c, &[vr("control")], &[2]), fmi2::OK);
    }
    let (input_name, u) = input(control, 0);
    assert_eq!(fmu.set(c, &[vr(input_name)], &[u]), fmi2::OK);
    fmu.initialize(c);
    c
}

fn outputs2(fmu: &Fmu, c: fmi2Component) -> [f64; 6] {
    let (status, y) = fmu.get(c, &vrs(&OUTPUTS));
    assert_eq!(status, fmi2::OK);
    y.try_into().unwrap()
}

/// The steps (t, h) a master under `clock` takes over [k h, (k + 1) h]; `t` is the added
/// clock's running time.
fn schedule(clock: Clock, k: u32, t: &mut f64, cuts: &mut Cuts) -> Vec<(f64, f64)> {
    match clock {
        Clock::Multiplied => vec![(f64::from(k) * H, H)],
        Clock::Added => {
            let at = *t;
            *t += H;
            vec![(at, H)]
        }
        Clock::Jittered => vec![(jittered(k), jittered(k + 1) - jittered(k))],
        Clock::Cut if !k.is_multiple_of(25) => vec![(f64::from(k) * H, H)],
        Clock::Cut => {
            let (start, end) = (f64::from(k) * H, f64::from(k + 1) * H);
            let mut points = vec![start, end];
            for _ in 0..(cuts.fraction() * 3.0) as usize {
                points.push(start + (0.05 + 0.9 * cuts.fraction()) * H);
            }
            points.sort_by(f64::total_cmp);
            points.windows(2).map(|w| (w[0], w[1] - w[0])).collect()
        }
    }
}

/// Whether this platform has the FMI 2.0 libraries (aarch64 ships FMI 3.0 alone).
fn has_fmi2() -> bool {
    fmi2::library(ModelId::Benchmark.name()).exists()
}

/// Steps k = from .. to of an FMI 2.0 Co-Simulation instance under `clock`.
fn steps2(
    fmu: &Fmu,
    c: fmi2Component,
    control: Control,
    clock: Clock,
    ks: std::ops::Range<u32>,
) -> Trace {
    let mut trace = Vec::new();
    let (mut t, mut cuts) = (f64::from(ks.start) * H, Cuts(0x9e37_79b9_7f4a_7c15));
    for k in ks {
        let (name, u) = input(control, k);
        assert_eq!(fmu.set(c, &[vr(name)], &[u]), fmi2::OK);
        for (t, h) in schedule(clock, k, &mut t, &mut cuts) {
            assert_eq!(fmu.step(c, t, h), fmi2::OK, "{}: {clock:?} at {t}", fmu.id);
        }
        trace.push(outputs2(fmu, c));
    }
    trace
}

fn run2(id: ModelId, control: Control, clock: Clock) -> Trace {
    let fmu = Fmu::load(id);
    let c = setup2(&fmu, &format!("zoo-{id}-{control:?}-{clock:?}"), control);
    let trace = steps2(&fmu, c, control, clock, 0..STEPS);
    fmu.free(c);
    trace
}

// ---- FMI 3.0 ----

use fmi3::{SetI64, SetVector};

fn set_control3(fmu: &Fmu3, c: fmi3::Instance, control: Control) {
    if control == Control::Force {
        let vr = fmu.vr("control");
        // SAFETY: arrays of one.
        let s = unsafe { fmu.sym::<SetI64>("fmi3SetInt64")(c, &vr, 1, &2, 1) };
        assert_eq!(s, fmi3::OK);
    }
}

fn outputs3(fmu: &Fmu3, c: fmi3::Instance) -> [f64; 6] {
    let (status, y) = fmu.get(c, &OUTPUTS);
    assert_eq!(status, fmi3::OK);
    y.try_into().unwrap()
}

/// Enters Event Mode (unless `in_it` already: after initialization), lets `set` set inputs
/// there, updates, and returns to Step Mode.
fn event3(fmu: &Fmu3, c: fmi3::Instance, in_it: bool, set: impl FnOnce()) {
    if !in_it {
        assert_eq!(fmu.one(c, "fmi3EnterEventMode"), fmi3::OK);
    }
    set();
    assert_eq!(fmu.update(c).0, fmi3::OK);
    assert_eq!(fmu.one(c, "fmi3EnterStepMode"), fmi3::OK);
}

/// How an FMI 3.0 master steps.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Master3 {
    /// Without Event Mode, under a clock.
    Clocked(Clock),
    /// With Event Mode and early return, going on from lastSuccessfulTime towards each
    /// communication point and setting each new input in Event Mode (the first in the Event
    /// Mode after initialization).
    Events,
}

fn run3(id: ModelId, control: Control, master: Master3) -> Trace {
    let fmu = Fmu3::load(id);
    let events = master == Master3::Events;
    let key = 1000 + id as usize * 100 + usize::from(control == Control::Force);
    let c = fmu.cs(key, events, None);
    assert!(!c.is_null(), "{:?}", fmi3::messages(key));
    set_control3(&fmu, c, control);
    assert_eq!(fmu.enter_init(c, 0.0), fmi3::OK);
    let (name, u) = input(control, 0);
    if events {
        assert_eq!(fmu.one(c, "fmi3ExitInitializationMode"), fmi3::OK);
        event3(&fmu, c, true, || assert_eq!(fmu.set(c, name, u), fmi3::OK));
    } else {
        assert_eq!(fmu.set(c, name, u), fmi3::OK);
        assert_eq!(fmu.one(c, "fmi3ExitInitializationMode"), fmi3::OK);
    }
    let (mut t, mut trace, mut cuts) = (0.0, Vec::new(), Cuts(0x9e37_79b9_7f4a_7c15));
    for k in 0..STEPS {
        let (name, u) = input(control, k);
        if let Master3::Clocked(clock) = master {
            assert_eq!(fmu.set(c, name, u), fmi3::OK);
            for (at, h) in schedule(clock, k, &mut t, &mut cuts) {
                let s = fmu.do_step(c, at, h);
                assert_eq!(s.status, fmi3::OK, "{id} {:?}", fmi3::messages(key));
            }
        } else {
            if k > 0 && u != input(control, k - 1).1 {
                event3(&fmu, c, false, || assert_eq!(fmu.set(c, name, u), fmi3::OK));
            }
            let target = f64::from(k + 1) * H;
            for _ in 0..64 {
                let s = fmu.do_step(c, t, target - t);
                assert_eq!(s.status, fmi3::OK, "{id} at {t}: {:?}", fmi3::messages(key));
                assert!(s.time > t, "{id}: an early return at {t} without progress");
                t = s.time;
                if s.event {
                    event3(&fmu, c, false, || {});
                }
                if !s.early {
                    break;
                }
            }
        }
        trace.push(outputs3(&fmu, c));
    }
    fmu.free(c);
    trace
}

// ---- the comparison ----

/// Asserts that `got` equals `want` to `tolerance` of each output's peak.
fn assert_close(got: &Trace, want: &Trace, tolerance: f64, what: &str) {
    assert_eq!(got.len(), want.len(), "{what}");
    for (j, name) in OUTPUTS.iter().enumerate() {
        let peak = want.iter().map(|y| y[j].abs()).fold(0.0, f64::max);
        let (k, worst) = got
            .iter()
            .zip(want)
            .map(|(a, b)| (a[j] - b[j]).abs())
            .enumerate()
            .fold((0, 0.0), |m, (k, d)| if d > m.1 { (k, d) } else { m });
        assert!(
            worst <= tolerance * peak,
            "{what}: {name} differs by {worst:e} (peak {peak:e}) at t = {} s",
            f64::from(k as u32 + 1) * H
        );
    }
}

fn assert_same_bits(got: &Trace, want: &Trace, what: &str) {
    for (k, (a, b)) in got.iter().zip(want).enumerate() {
        let bits = |y: &[f64; 6]| y.map(f64::to_bits);
        assert_eq!(bits(a), bits(b), "{what}: at step {k}");
    }
}

/// The masters that count, cut and move time otherwise meet the plain master's outputs; the
/// added clock bit for bit (each step is the plain step: the instants on its communication
/// points stay at the steps' starts). The plain master is FMI 2.0's where the platform has it
/// (FMI 3.0's steps equal it bit for bit), else FMI 3.0's.
#[test]
fn every_master_meets_the_plain_master() {
    let fmi2 = has_fmi2();
    for id in ModelId::ALL {
        for control in CONTROLS {
            let what = |m: &str| format!("{id}, {control:?}, {m}");
            let plain3 = run3(id, control, Master3::Clocked(Clock::Multiplied));
            let plain = if fmi2 {
                let plain = run2(id, control, Clock::Multiplied);
                assert_same_bits(&plain3, &plain, &what("FMI 3.0, t = k h"));
                assert_same_bits(&run2(id, control, Clock::Added), &plain, &what("t += h"));
                assert_close(
                    &run2(id, control, Clock::Jittered),
                    &plain,
                    1e-9,
                    &what("points moved by ulps"),
                );
                assert_close(
                    &run2(id, control, Clock::Cut),
                    &plain,
                    1e-9,
                    &what("random cuts"),
                );
                plain
            } else {
                plain3
            };
            let fmi3 = |clock| run3(id, control, Master3::Clocked(clock));
            assert_same_bits(&fmi3(Clock::Added), &plain, &what("FMI 3.0, t += h"));
            assert_close(
                &fmi3(Clock::Jittered),
                &plain,
                1e-9,
                &what("FMI 3.0, points moved by ulps"),
            );
            assert_close(
                &fmi3(Clock::Cut),
                &plain,
                1e-9,
                &what("FMI 3.0, random cuts"),
            );
            assert_close(
                &run3(id, control, Master3::Events),
                &plain,
                1e-9,
                &what("FMI 3.0 Event Mode, from lastSuccessfulTime, inputs in Event Mode"),
            );
        }
    }
}

// ---- hand-overs ----

/// The bytes of an FMI 2.0 instance's serialised state.
fn blob2(fmu: &Fmu, c: fmi2Component) -> Vec<u8> {
    let state = fmu.new_state(c);
    fmu.serialize(c, state).unwrap()
}

/// A state serialised by one version's FMU continues in the other's instance bit for bit,
/// both ways, in Co-Simulation.
#[test]
fn a_co_simulation_state_crosses_between_fmi_versions() {
    if !has_fmi2() {
        println!("skipped: this platform has no FMI 2.0 libraries");
        return;
    }
    let half = STEPS / 2;
    for id in ModelId::ALL {
        for control in CONTROLS {
            let plain = run2(id, control, Clock::Multiplied);
            // FMI 2.0, then FMI 3.0.
            let fmu2 = Fmu::load(id);
            let c2 = setup2(&fmu2, &format!("handover-2-{id}-{control:?}"), control);
            let mut trace = steps2(&fmu2, c2, control, Clock::Multiplied, 0..half);
            let blob = blob2(&fmu2, c2);
            fmu2.free(c2);
            let fmu3 = Fmu3::load(id);
            let key = 2000 + id as usize * 2 + usize::from(control == Control::Force);
            let c3 = fmu3.cs(key, false, None);
            assert_eq!(
                fmu3.restore(c3, &blob),
                fmi3::OK,
                "{id}: {:?}",
                fmi3::messages(key)
            );
            for k in half..STEPS {
                let (name, u) = input(control, k);
                assert_eq!(fmu3.set(c3, name, u), fmi3::OK);
                assert_eq!(fmu3.do_step(c3, f64::from(k) * H, H).status, fmi3::OK);
                trace.push(outputs3(&fmu3, c3));
            }
            assert_same_bits(
                &trace,
                &plain,
                &format!("{id}, {control:?}: FMI 2.0 -> 3.0"),
            );
            // FMI 3.0, then FMI 2.0.
            let back = fmu3.cs(key + 500, false, None);
            set_control3(&fmu3, back, control);
            assert_eq!(fmu3.enter_init(back, 0.0), fmi3::OK);
            let (name, u) = input(control, 0);
            assert_eq!(fmu3.set(back, name, u), fmi3::OK);
            assert_eq!(fmu3.one(back, "fmi3ExitInitializationMode"), fmi3::OK);
            let mut trace = Vec::new();
            for k in 0..half {
                let (name, u) = input(control, k);
                assert_eq!(fmu3.set(back, name, u), fmi3::OK);
                assert_eq!(fmu3.do_step(back, f64::from(k) * H, H).status, fmi3::OK);
                trace.push(outputs3(&fmu3, back));
            }
            let blob = fmu3.serialize(back);
            fmu3.free(back);
            fmu3.free(c3);
            let name = format!("handover-3-{id}-{control:?}");
            let c2 = fmu2.instantiate(&name);
            assert_eq!(
                fmu2.restore(c2, &blob),
                fmi2::OK,
                "{:?}",
                fmi2::messages(&name)
            );
            trace.extend(steps2(&fmu2, c2, control, Clock::Multiplied, half..STEPS));
            fmu2.free(c2);
            assert_same_bits(
                &trace,
                &plain,
                &format!("{id}, {control:?}: FMI 3.0 -> 2.0"),
            );
        }
    }
}

/// Model Exchange: an instance in Continuous-Time Mode with the pads lifted, moving, its state
/// handed to the other version's instance, gives the same derivatives, event indicator and
/// outputs, bit for bit, and the same next event at its next Event Mode; both ways.
#[test]
fn a_model_exchange_state_crosses_between_fmi_versions() {
    type Indicators = fmi2::EventIndicators;
    if !has_fmi2() {
        println!("skipped: this platform has no FMI 2.0 libraries");
        return;
    }
    for id in ModelId::ALL {
        for control in CONTROLS {
            let n = id.order();
            let fmu2 = Fmu::load(id);
            let fmu3 = Fmu3::load(id);
            let name = format!("me-handover-{id}-{control:?}");
            let c2 = fmu2.instantiate_me(&name);
            if control == Control::Force {
                assert_eq!(fmu2.set_int(c2, &[vr("control")], &[2]), fmi2::OK);
            }
            let (input_name, u) = input(control, 0);
            assert_eq!(fmu2.set(c2, &[vr(input_name)], &[u]), fmi2::OK);
            fmu2.initialize(c2);
            let new_discrete: fmi2::NewDiscrete = fmu2.sym("fmi2NewDiscreteStates");
            let indicators2: Indicators = fmu2.sym("fmi2GetEventIndicators");
            let mut info = fmi2EventInfo::default();
            // SAFETY: a valid event info.
            assert_eq!(unsafe { new_discrete(c2, &mut info) }, fmi2::OK);
            assert_eq!(fmu2.one("fmi2EnterContinuousTimeMode", c2), fmi2::OK);
            // Lifted (theta_m < 0, X_w < 0), moving; at 0.4 ms.
            let mut x = vec![0.0; n];
            for (k, s) in id.states().iter().enumerate() {
                x[k] = match *s {
                    "X_w" => -2e-5,
                    "theta_m" => -0.3,
                    "omega_m" => -20.0,
                    "V_w" => -1e-3,
                    _ => 1.5,
                };
            }
            assert_eq!(fmu2.set_time(c2, 4e-4), fmi2::OK);
            assert_eq!(fmu2.set_states(c2, &x), fmi2::OK);
            let blob = blob2(&fmu2, c2);
            let key = 3000 + id as usize * 2 + usize::from(control == Control::Force);
            let c3 = fmu3.me(key);
            assert_eq!(
                fmu3.restore(c3, &blob),
                fmi3::OK,
                "{id}: {:?}",
                fmi3::messages(key)
            );
            let seen2 = |c: fmi2Component| {
                let (s, dx) = fmu2.derivatives(c);
                assert_eq!(s, fmi2::OK);
                let mut z = [f64::NAN];
                // SAFETY: an array of one.
                assert_eq!(unsafe { indicators2(c, z.as_mut_ptr(), 1) }, fmi2::OK);
                let (s, y) = fmu2.get(c, &vrs(&OUTPUTS));
                assert_eq!(s, fmi2::OK);
                (dx, z[0], y)
            };
            let seen3 = |c: fmi3::Instance| {
                let mut dx = vec![f64::NAN; n];
                let mut z = [f64::NAN];
                // SAFETY: arrays of n and of one.
                unsafe {
                    let d: fmi3::Vector = fmu3.sym("fmi3GetContinuousStateDerivatives");
                    assert_eq!(d(c, dx.as_mut_ptr(), n), fmi3::OK);
                    let e: fmi3::Vector = fmu3.sym("fmi3GetEventIndicators");
                    assert_eq!(e(c, z.as_mut_ptr(), 1), fmi3::OK);
                }
                let (s, y) = fmu3.get(c, &OUTPUTS);
                assert_eq!(s, fmi3::OK);
                (dx, z[0], y)
            };
            let bits = |(dx, z, y): (Vec<f64>, f64, Vec<f64>)| {
                (
                    dx.iter().map(|v| v.to_bits()).collect::<Vec<_>>(),
                    z.to_bits(),
                    y.iter().map(|v| v.to_bits()).collect::<Vec<_>>(),
                )
            };
            let what = format!("{id}, {control:?}");
            assert_eq!(bits(seen3(c3)), bits(seen2(c2)), "{what}: FMI 2.0 -> 3.0");
            // Both at their next event: the same next time event.
            assert_eq!(fmu2.one("fmi2EnterEventMode", c2), fmi2::OK);
            // SAFETY: a valid event info.
            assert_eq!(unsafe { new_discrete(c2, &mut info) }, fmi2::OK);
            assert_eq!(fmu3.one(c3, "fmi3EnterEventMode"), fmi3::OK);
            let (s, next3) = fmu3.update(c3);
            assert_eq!(s, fmi3::OK);
            let next2 = (info.nextEventTimeDefined != 0).then_some(info.nextEventTime);
            assert_eq!(next3, next2, "{what}: the next time event");
            assert_eq!(bits(seen3(c3)), bits(seen2(c2)), "{what}: after the event");
            // And back: FMI 3.0's state into a fresh FMI 2.0 instance.
            assert_eq!(fmu3.one(c3, "fmi3EnterContinuousTimeMode"), fmi3::OK);
            assert_eq!(fmu2.one("fmi2EnterContinuousTimeMode", c2), fmi2::OK);
            let moved: Vec<f64> = x.iter().map(|v| v * 0.5).collect();
            // SAFETY: an array of n.
            unsafe {
                let set: SetVector = fmu3.sym("fmi3SetContinuousStates");
                assert_eq!(set(c3, moved.as_ptr(), n), fmi3::OK);
            }
            assert_eq!(fmu2.set_states(c2, &moved), fmi2::OK);
            let blob = fmu3.serialize(c3);
            let name = format!("me-handover-back-{id}-{control:?}");
            let back = fmu2.instantiate_me(&name);
            assert_eq!(
                fmu2.restore(back, &blob),
                fmi2::OK,
                "{:?}",
                fmi2::messages(&name)
            );
            assert_eq!(bits(seen2(back)), bits(seen2(c2)), "{what}: FMI 3.0 -> 2.0");
            for c in [c2, back] {
                fmu2.free(c);
            }
            fmu3.free(c3);
        }
    }
}
