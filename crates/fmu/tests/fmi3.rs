//! The FMI 3.0 libraries through their C ABI: misuse answered with fmi3Error and a message,
//! the state machine against an independent table of the standard (random call sequences),
//! early return at the exact lift-off, serialised states continuing bit for bit, and one
//! trace of bits that every platform's library must give alike. The library is the one the
//! directory `EWB_FMU3_LIBRARIES` names (the shipped builds: target/binaries3/<platform>), else
//! the native build beside the test executable. scripts/test.sh runs this file natively, on
//! the aarch64 libraries under QEMU and on the Windows DLLs under Wine: those write their trace
//! to `EWB_TRACE3_WRITE`, and the native run compares its own with each file
//! `EWB_TRACE3_COMPARE` lists (separated by the platform's path separator).

// The helpers pass the instances the FMU made back to its functions.
#![allow(clippy::not_unsafe_ptr_arg_deref)]

use ewb::ModelId;
use ewb_test_support::ffi3::{self, *};
use std::ffi::CString;
use std::ffi::c_void;

/// Every Real output of the brake table, the states included, and FMI 3.0's two.
const OUTPUTS: [&str; 10] = [
    "F_c",
    "T_b",
    "X_w",
    "V_w",
    "theta_m",
    "omega_m",
    "I_m",
    "V_drive",
    "time",
    "contact_indicator",
];

fn bits(values: &[f64]) -> String {
    values
        .iter()
        .map(|x| format!("{:016x}", x.to_bits()))
        .collect::<Vec<_>>()
        .join(" ")
}

/// The voltage of the lift-off case: apply 12 V, retract from 0.1 s.
fn lift_off_voltage(t: f64) -> f64 {
    if t < 0.1 - 1e-12 { 12.0 } else { -12.0 }
}

// ---- misuse ----

#[test]
fn misuse_is_refused_with_a_message() {
    let fmu = Fmu3::load(ModelId::Rom1);
    // NULL and a wrong token.
    assert_eq!(fmu.one(std::ptr::null_mut(), "fmi3Terminate"), ERROR);
    let key = 1001;
    assert!(fmu.cs(key, false, Some("{not-this-one}")).is_null());
    assert!(
        messages(key)
            .iter()
            .any(|m| m.contains("instantiationToken") && m.contains("does not match"))
    );
    let key = 1002;
    let c = fmu.cs(key, false, None);
    assert!(!c.is_null());
    // Illegal in Instantiated: a step.
    assert_eq!(fmu.do_step(c, 0.0, 1e-3).status, ERROR);
    assert!(
        messages(key)
            .iter()
            .any(|m| m.contains("fmi3DoStep: illegal call in state Instantiated"))
    );
    assert_eq!(fmu.one(c, "fmi3Reset"), OK);
    // An enumeration read as Int32, a scalar count off, a type the FMU has none of.
    assert_eq!(fmu.enter_init(c, 0.0), OK);
    let contact = fmu.vr("contact");
    let mut i = 0;
    // SAFETY: arrays of one.
    let s = unsafe { fmu.sym::<GetI32>("fmi3GetInt32")(c, &contact, 1, &mut i, 1) };
    assert_eq!(s, ERROR);
    assert!(
        messages(key)
            .iter()
            .any(|m| m.contains("fmi3GetInt32") && m.contains("fmi3GetInt64"))
    );
    assert_eq!(fmu.one(c, "fmi3Reset"), OK);
    assert_eq!(fmu.enter_init(c, 0.0), OK);
    let mut e = 0i64;
    // SAFETY: arrays of one.
    let s = unsafe { fmu.sym::<GetI64>("fmi3GetInt64")(c, &contact, 1, &mut e, 1) };
    assert_eq!((s, e), (OK, 2), "the unilateral law is item 2");
    let too_big = i64::from(i32::MAX) + 1;
    // SAFETY: arrays of one.
    let s = unsafe { fmu.sym::<SetI64>("fmi3SetInt64")(c, &contact, 1, &too_big, 1) };
    assert_eq!(s, ERROR);
    assert!(
        messages(key)
            .iter()
            .any(|m| m.contains("beyond every enumeration item"))
    );
    assert_eq!(fmu.one(c, "fmi3Reset"), OK);
    assert_eq!(fmu.enter_init(c, 0.0), OK);
    let vr = fmu.vr("V_m");
    let mut two = [0.0; 2];
    // SAFETY: the output array holds two.
    let s = unsafe { fmu.sym::<GetF64>("fmi3GetFloat64")(c, &vr, 1, two.as_mut_ptr(), 2) };
    assert_eq!(s, ERROR);
    assert!(messages(key).iter().any(|m| m.contains("nValues = 2")));
    assert_eq!(fmu.one(c, "fmi3Reset"), OK);
    assert_eq!(fmu.enter_init(c, 0.0), OK);
    // SAFETY: no value references.
    let s = unsafe {
        fmu.sym::<GetF64>("fmi3GetFloat32")(c, std::ptr::null(), 0, std::ptr::null_mut(), 0)
    };
    assert_eq!(s, OK, "no Float32 asked for, none refused");
    // SAFETY: an array of one.
    let s = unsafe { fmu.sym::<GetF64>("fmi3GetFloat32")(c, &vr, 1, two.as_mut_ptr(), 1) };
    assert_eq!(s, ERROR);
    // Event Mode without eventModeUsed; Configuration Mode; NULL flags of fmi3DoStep.
    assert_eq!(fmu.one(c, "fmi3Reset"), OK);
    assert_eq!(fmu.enter_init(c, 0.0), OK);
    assert_eq!(fmu.one(c, "fmi3ExitInitializationMode"), OK);
    assert_eq!(fmu.one(c, "fmi3EnterEventMode"), ERROR);
    assert!(
        messages(key)
            .iter()
            .any(|m| m.contains("eventModeUsed = false"))
    );
    assert_eq!(fmu.one(c, "fmi3Reset"), OK);
    assert_eq!(fmu.one(c, "fmi3EnterConfigurationMode"), ERROR);
    assert!(
        messages(key)
            .iter()
            .any(|m| m.contains("no structural parameters"))
    );
    assert_eq!(fmu.one(c, "fmi3Reset"), OK);
    assert_eq!(fmu.enter_init(c, 0.0), OK);
    assert_eq!(fmu.one(c, "fmi3ExitInitializationMode"), OK);
    let mut flag = 0u8;
    let mut time = 0.0;
    // SAFETY: one output pointer is NULL on purpose.
    let s = unsafe {
        fmu.sym::<DoStep>("fmi3DoStep")(
            c,
            0.0,
            1e-3,
            0,
            &mut flag,
            std::ptr::null_mut(),
            &mut flag,
            &mut time,
        )
    };
    assert_eq!(s, ERROR);
    fmu.free(c);
    // Model Exchange of the vehicle: not offered.
    let vehicle = Fmu3::load_named("QuarterVehicle", ModelId::Rom1);
    let f: InstantiateMe = vehicle.sym("fmi3InstantiateModelExchange");
    let token = CString::new(
        ewb::vehicle_fmu::model_description3()
            .split("instantiationToken=\"")
            .nth(1)
            .unwrap()
            .split('"')
            .next()
            .unwrap(),
    )
    .unwrap();
    let key = 1003;
    // SAFETY: valid strings and logger.
    let c = unsafe {
        f(
            c"v".as_ptr(),
            token.as_ptr(),
            std::ptr::null(),
            0,
            0,
            key as *mut c_void,
            Some(ffi3::log_message),
        )
    };
    assert!(c.is_null());
    assert!(
        messages(key)
            .iter()
            .any(|m| m.contains("Co-Simulation only"))
    );
}

// ---- the state machine against an independent table ----

/// The calls of the random sequences.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Op {
    EnterInit,
    ExitInit,
    EnterEvent,
    Update,
    EnterStep,
    EnterContinuous,
    Completed,
    SetTime,
    GetStates,
    SetVm,
    GetFc,
    DoStep,
    Terminate,
    Reset,
}

const OPS: [Op; 14] = [
    Op::EnterInit,
    Op::ExitInit,
    Op::EnterEvent,
    Op::Update,
    Op::EnterStep,
    Op::EnterContinuous,
    Op::Completed,
    Op::SetTime,
    Op::GetStates,
    Op::SetVm,
    Op::GetFc,
    Op::DoStep,
    Op::Terminate,
    Op::Reset,
];

/// The oracle's states: the standard's names, written here from the FMI 3.0 text
/// (sections 3.2 and 4.2), not from the layer.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Mode {
    Instantiated,
    Initialization,
    Event,
    ContinuousTime,
    Step,
    Terminated,
    Error,
}

/// The oracle: the state after `op` from `mode` (`Err` for a call the standard forbids there,
/// which the FMU answers with fmi3Error and enters Error).
fn oracle(mode: Mode, op: Op, me: bool, event_mode: bool) -> Result<Mode, ()> {
    use Mode::*;
    let ok = |next| Ok(next);
    match (op, mode) {
        (Op::Reset, _) => ok(Instantiated),
        (Op::EnterInit, Instantiated) => ok(Initialization),
        (Op::ExitInit, Initialization) => ok(if me || event_mode { Event } else { Step }),
        (Op::EnterEvent, ContinuousTime) if me => ok(Event),
        (Op::EnterEvent, Step) if !me && event_mode => ok(Event),
        (Op::Update, Event) => ok(Event),
        (Op::EnterStep, Event) if !me => ok(Step),
        (Op::EnterContinuous, Event) if me => ok(ContinuousTime),
        (Op::Completed, ContinuousTime) if me => ok(ContinuousTime),
        (Op::SetTime, Event | ContinuousTime) if me => ok(mode),
        (Op::GetStates, Initialization | Event | ContinuousTime | Terminated | Error) if me => {
            ok(mode)
        }
        (Op::SetVm, Instantiated | Initialization | Event | ContinuousTime | Step) => ok(mode),
        // FMI 3.0.2 lets an importer get values in Instantiated too.
        (
            Op::GetFc,
            Instantiated | Initialization | Event | ContinuousTime | Step | Terminated | Error,
        ) => ok(mode),
        (Op::DoStep, Step) if !me => ok(Step),
        (Op::Terminate, Event | ContinuousTime | Step) => ok(Terminated),
        _ => Err(()),
    }
}

/// Runs one call; returns its status and, for a step, the time reached.
fn run(fmu: &Fmu3, c: Instance, op: Op, time: &mut f64) -> Status {
    match op {
        Op::EnterInit => fmu.enter_init(c, *time),
        Op::ExitInit => fmu.one(c, "fmi3ExitInitializationMode"),
        Op::EnterEvent => fmu.one(c, "fmi3EnterEventMode"),
        Op::Update => fmu.update(c).0,
        Op::EnterStep => fmu.one(c, "fmi3EnterStepMode"),
        Op::EnterContinuous => fmu.one(c, "fmi3EnterContinuousTimeMode"),
        Op::Completed => {
            let (mut e, mut t) = (7u8, 7u8);
            // SAFETY: two valid output pointers.
            unsafe { fmu.sym::<Completed>("fmi3CompletedIntegratorStep")(c, 1, &mut e, &mut t) }
        }
        Op::SetTime => {
            // SAFETY: as for `one`.
            let s = unsafe { fmu.sym::<SetTime>("fmi3SetTime")(c, *time + 1e-4) };
            if s == OK {
                *time += 1e-4;
            }
            s
        }
        Op::GetStates => {
            let mut x = vec![0.0; fmu.id.order()];
            // SAFETY: an array of the model's order.
            unsafe { fmu.sym::<Vector>("fmi3GetContinuousStates")(c, x.as_mut_ptr(), x.len()) }
        }
        Op::SetVm => fmu.set(c, "V_m", 6.0),
        Op::GetFc => fmu.get(c, &["F_c"]).0,
        Op::DoStep => {
            let s = fmu.do_step(c, *time, 1e-3);
            if s.status == OK {
                *time = s.time;
            }
            s.status
        }
        Op::Terminate => fmu.one(c, "fmi3Terminate"),
        Op::Reset => {
            let s = fmu.one(c, "fmi3Reset");
            *time = 0.0;
            s
        }
    }
}

#[test]
fn random_call_sequences_follow_the_standards_state_machine() {
    // A small deterministic generator (xorshift), so that a failure repeats.
    let mut seed = 0x2545_f491_4f6c_dd1du64;
    let mut next = move || {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        seed
    };
    let mut checked = 0;
    for (id, me, event_mode) in [
        (ModelId::Benchmark, false, false),
        (ModelId::Rom3, false, true),
        (ModelId::Rom5, true, false),
    ] {
        let fmu = Fmu3::load(id);
        for sequence in 0..40 {
            let key = 2000 + sequence;
            let c = if me {
                fmu.me(key)
            } else {
                fmu.cs(key, event_mode, None)
            };
            assert!(!c.is_null());
            let (mut mode, mut time) = (Mode::Instantiated, 0.0);
            for step in 0..60 {
                let op = OPS[(next() % OPS.len() as u64) as usize];
                let expected = oracle(mode, op, me, event_mode);
                let status = run(&fmu, c, op, &mut time);
                let context = || {
                    format!(
                        "{id} me={me} events={event_mode} #{sequence}.{step}: {op:?} in {mode:?}"
                    )
                };
                match expected {
                    Ok(next_mode) => {
                        assert_eq!(status, OK, "{}: {:?}", context(), messages(key));
                        mode = next_mode;
                    }
                    Err(()) => {
                        assert_eq!(status, ERROR, "{}", context());
                        mode = Mode::Error;
                    }
                }
                checked += 1;
            }
            fmu.free(c);
        }
    }
    assert_eq!(checked, 3 * 40 * 60);
}

// ---- early return ----

#[test]
fn a_step_returns_early_exactly_where_the_pads_leave_the_disc() {
    for id in ModelId::ALL {
        let fmu = Fmu3::load(id);
        let c = fmu.cs(3000 + id.index(), true, None);
        assert_eq!(fmu.enter_init(c, 0.0), OK);
        assert_eq!(fmu.one(c, "fmi3ExitInitializationMode"), OK);
        assert_eq!(fmu.update(c).0, OK);
        assert_eq!(fmu.one(c, "fmi3EnterStepMode"), OK);
        let (mut t, mut last_x) = (0.0, 0.0);
        let mut early = None;
        for _ in 0..1000 {
            assert_eq!(fmu.set(c, "V_m", lift_off_voltage(t)), OK);
            let end = (t * 1e3 + 1.0).round() * 1e-3;
            let s = fmu.do_step(c, t, end - t);
            assert_eq!(s.status, OK);
            let x = fmu.get(c, &["X_w", "contact_indicator", "time"]).1;
            assert_eq!(x[2], s.time, "{id}: time is the instance's");
            if s.early {
                assert!(s.event && s.time < end && s.time > t, "{id}: {s:?}");
                early = Some((s.time, x[0], last_x));
                break;
            }
            assert!(!s.event, "{id}: no event without an early return");
            last_x = x[0];
            t = s.time;
        }
        let (at, x_w, before) = early.unwrap_or_else(|| panic!("{id}: the pads never lifted"));
        // Just past the root, on the lifted side: X_w < 0, by no more than the rate times a
        // few ulps of time (|V_w| < 1 m/s); the communication point before was in contact.
        assert!(x_w < 0.0 && x_w > -1e-15, "{id}: X_w = {x_w:e} at {at}");
        assert!(before > 0.0, "{id}");
        let f_c = fmu.get(c, &["F_c"]).1[0];
        assert_eq!(f_c, 0.0, "{id}: lifted, no force");
        fmu.handle_event(c);
        // On from the event to the next communication point, as a master does.
        let end = (at * 1e3).ceil() * 1e-3;
        let s = fmu.do_step(c, at, end - at);
        assert_eq!((s.status, s.early, s.time), (OK, false, end), "{id}");
        fmu.free(c);
    }
}

#[test]
fn a_serialised_state_continues_bit_for_bit_in_event_mode() {
    for id in [ModelId::Benchmark, ModelId::Rom3, ModelId::Rom6] {
        let fmu = Fmu3::load(id);
        let c = fmu.cs(4000 + id.index(), true, None);
        assert_eq!(fmu.enter_init(c, 0.0), OK);
        assert_eq!(fmu.one(c, "fmi3ExitInitializationMode"), OK);
        assert_eq!(fmu.update(c).0, OK);
        assert_eq!(fmu.one(c, "fmi3EnterStepMode"), OK);
        let mut t = 0.0;
        loop {
            assert_eq!(fmu.set(c, "V_m", lift_off_voltage(t)), OK);
            let s = fmu.do_step(c, t, 1e-3);
            t = s.time;
            if s.event {
                break;
            }
        }
        assert_eq!(fmu.one(c, "fmi3EnterEventMode"), OK);
        let blob = fmu.serialize(c);
        let go_on = |c: Instance| -> Vec<String> {
            assert_eq!(fmu.update(c).0, OK);
            assert_eq!(fmu.one(c, "fmi3EnterStepMode"), OK);
            let mut now = t;
            (0..200)
                .map(|_| {
                    assert_eq!(fmu.set(c, "V_m", if now < 0.35 { -12.0 } else { 12.0 }), OK);
                    let s = fmu.do_step(c, now, 2e-3);
                    now = s.time;
                    if s.event {
                        fmu.handle_event(c);
                    }
                    bits(&fmu.get(c, &OUTPUTS).1)
                })
                .collect()
        };
        let first = go_on(c);
        // Into a fresh instance that uses Event Mode; one that does not refuses it.
        let other = fmu.cs(4100 + id.index(), true, None);
        assert_eq!(fmu.restore(other, &blob), OK);
        assert_eq!(go_on(other), first, "{id}");
        let plain = fmu.cs(4200 + id.index(), false, None);
        assert_eq!(fmu.restore(plain, &blob), ERROR);
        for i in [c, other, plain] {
            fmu.free(i);
        }
    }
}

// ---- one trace for every platform ----

/// Every output as bits after each step: voltage mode with and without Event Mode (lift-off
/// and re-contact), force-request mode with Event Mode at steps of 4 T_ctrl, Model Exchange's
/// derivatives, indicator and nominals, and a serialised state.
fn trace(id: ModelId, lines: &mut Vec<String>) {
    let fmu = Fmu3::load(id);
    for event_mode in [false, true] {
        let c = fmu.cs(5000 + id.index(), event_mode, None);
        assert_eq!(fmu.enter_init(c, 0.0), OK);
        assert_eq!(fmu.one(c, "fmi3ExitInitializationMode"), OK);
        if event_mode {
            fmu.handle_event_after_init(c);
        }
        let mut t = 0.0;
        for k in 0..500 {
            let v = if t < 0.1 {
                12.0
            } else if t < 0.35 {
                -12.0
            } else {
                12.0
            };
            assert_eq!(fmu.set(c, "V_m", v), OK);
            let end = f64::from(k + 1) * 1e-3;
            loop {
                let s = fmu.do_step(c, t, end - t);
                assert_eq!(s.status, OK);
                t = s.time;
                lines.push(format!(
                    "{id} voltage {event_mode} {k} {}: {}",
                    bits(&[t]),
                    bits(&fmu.get(c, &OUTPUTS).1)
                ));
                if s.event {
                    fmu.handle_event(c);
                }
                if !s.early {
                    break;
                }
            }
        }
        lines.push(format!("{id} blob {event_mode}: {:?}", fmu.serialize(c)));
        fmu.free(c);
    }
    // Force-request mode, 4 ms steps, early returns at every instant.
    let c = fmu.cs(5100 + id.index(), true, None);
    let control = fmu.vr("control");
    // SAFETY: arrays of one.
    assert_eq!(
        unsafe { fmu.sym::<SetI64>("fmi3SetInt64")(c, &control, 1, &2, 1) },
        OK
    );
    assert_eq!(fmu.enter_init(c, 0.0), OK);
    assert_eq!(fmu.one(c, "fmi3ExitInitializationMode"), OK);
    fmu.handle_event_after_init(c);
    let mut t = 0.0;
    for k in 0..100 {
        let end = f64::from(k + 1) * 4e-3;
        loop {
            assert_eq!(fmu.set(c, "F_req", if t < 0.2 { 4000.0 } else { 0.0 }), OK);
            let s = fmu.do_step(c, t, end - t);
            assert_eq!(s.status, OK);
            t = s.time;
            lines.push(format!(
                "{id} force {k} {}: {}",
                bits(&[t]),
                bits(&fmu.get(c, &OUTPUTS).1)
            ));
            if s.event {
                fmu.handle_event(c);
            }
            if !s.early {
                break;
            }
        }
    }
    fmu.free(c);
    // Model Exchange at two states: derivatives, indicator, nominals.
    let c = fmu.me(5200 + id.index());
    assert_eq!(fmu.set(c, "V_m", 12.0), OK);
    assert_eq!(fmu.enter_init(c, 0.0), OK);
    assert_eq!(fmu.one(c, "fmi3ExitInitializationMode"), OK);
    assert_eq!(fmu.update(c).0, OK);
    assert_eq!(fmu.one(c, "fmi3EnterContinuousTimeMode"), OK);
    let n = id.order();
    for scale in [1e-6, -1e-6] {
        let x: Vec<f64> = (0..n).map(|k| scale * (k as f64 + 1.0)).collect();
        let (mut dx, mut z, mut nominal) = (vec![0.0; n], vec![0.0; 1], vec![0.0; n]);
        // SAFETY: arrays of the lengths passed.
        unsafe {
            assert_eq!(
                fmu.sym::<Vector>("fmi3SetContinuousStates")(c, x.as_ptr() as *mut f64, n),
                OK
            );
            assert_eq!(
                fmu.sym::<Vector>("fmi3GetContinuousStateDerivatives")(c, dx.as_mut_ptr(), n),
                OK
            );
            assert_eq!(
                fmu.sym::<Vector>("fmi3GetEventIndicators")(c, z.as_mut_ptr(), 1),
                OK
            );
            assert_eq!(
                fmu.sym::<Vector>("fmi3GetNominalsOfContinuousStates")(c, nominal.as_mut_ptr(), n),
                OK
            );
        }
        lines.push(format!(
            "{id} me {scale}: {} | {} | {}",
            bits(&dx),
            bits(&z),
            bits(&nominal)
        ));
    }
    fmu.free(c);
}

#[test]
fn every_platform_gives_the_same_bits() {
    let mut lines = Vec::new();
    for id in ModelId::ALL {
        trace(id, &mut lines);
    }
    assert!(lines.len() > 7 * 1100, "{}", lines.len());
    if let Some(path) = std::env::var_os("EWB_TRACE3_WRITE") {
        std::fs::write(&path, lines.join("\n") + "\n").unwrap();
        return;
    }
    match std::env::var_os("EWB_TRACE3_COMPARE") {
        Some(paths) => {
            for path in std::env::split_paths(&paths) {
                let theirs = std::fs::read_to_string(&path)
                    .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
                let theirs: Vec<&str> = theirs.lines().collect();
                assert_eq!(theirs.len(), lines.len(), "{}", path.display());
                for (k, (a, b)) in lines.iter().zip(&theirs).enumerate() {
                    assert_eq!(a, b, "line {k} differs from {}", path.display());
                }
            }
        }
        None => {
            let mut again = Vec::new();
            for id in ModelId::ALL {
                trace(id, &mut again);
            }
            assert_eq!(again, lines, "one process, two traces");
        }
    }
}

/// A model's position among the seven, for instance keys.
trait Index {
    fn index(self) -> usize;
}

impl Index for ModelId {
    fn index(self) -> usize {
        ModelId::ALL.iter().position(|&m| m == self).unwrap()
    }
}

// ---- derivatives ----

/// Model Exchange at a state in contact: the directional derivatives of the state
/// derivatives with respect to the states are the columns of A (the model's own matrices, not
/// the FMU's), the adjoint ones with a unit seed its rows; the output F_c's are C's row;
/// with respect to V_m, B and D.
#[test]
fn directional_and_adjoint_derivatives_are_the_models_matrices() {
    let p = ewb::design::Design::default().parameters;
    for id in ModelId::ALL {
        let fmu = Fmu3::load(id);
        let ss = id.state_space_in(&p, ewb::Pads::Contact);
        let c = fmu.me(6000 + id.index());
        assert_eq!(fmu.set(c, "V_m", 12.0), OK);
        assert_eq!(fmu.enter_init(c, 0.0), OK);
        assert_eq!(fmu.one(c, "fmi3ExitInitializationMode"), OK);
        assert_eq!(fmu.update(c).0, OK);
        assert_eq!(fmu.one(c, "fmi3EnterContinuousTimeMode"), OK);
        let n = id.order();
        let states: Vec<u32> = id.states().iter().map(|s| fmu.vr(s)).collect();
        let derivatives: Vec<u32> = id
            .states()
            .iter()
            .map(|s| fmu.vr(&format!("der({s})")))
            .collect();
        // A state in contact: X_w > 0 (theta_m > 0 in ROMs 5 and 6).
        let x = vec![1e-4; n];
        // SAFETY: an array of the model's order.
        assert_eq!(
            unsafe { fmu.sym::<Vector>("fmi3SetContinuousStates")(c, x.as_ptr() as *mut f64, n) },
            OK
        );
        for j in 0..n {
            let mut seed = vec![0.0; n];
            seed[j] = 1.0;
            let column = fmu.derivative(c, false, &derivatives, &states, &seed);
            let row = fmu.derivative(c, true, &derivatives, &states, &seed);
            for i in 0..n {
                assert_eq!(column[i], ss.a[(i, j)], "{id} dA[{i},{j}]");
                assert_eq!(row[i], ss.a[(j, i)], "{id} adjoint A[{j},{i}]");
            }
        }
        let v_m = [fmu.vr("V_m")];
        let db = fmu.derivative(c, false, &derivatives, &v_m, &[1.0]);
        assert_eq!(db, ss.b.iter().copied().collect::<Vec<_>>(), "{id} B");
        let f_c = [fmu.vr("F_c")];
        let dc = fmu.derivative(c, true, &f_c, &states, &[1.0]);
        assert_eq!(
            dc,
            ss.c.row(0).iter().copied().collect::<Vec<_>>(),
            "{id} C of F_c"
        );
        fmu.free(c);
    }
}

/// Co-Simulation: fmi3GetOutputDerivatives equals C (A x + B u) of the library's hybrid
/// stepper after the same steps, and the directional derivative of F_c with respect to V_m
/// is D of F_c (0: F_c has no feed-through).
#[test]
fn output_derivatives_are_the_steppers() {
    let p = ewb::design::Design::default().parameters;
    for id in ModelId::ALL {
        let fmu = Fmu3::load(id);
        let c = fmu.cs(7000 + id.index(), false, None);
        assert_eq!(fmu.enter_init(c, 0.0), OK);
        assert_eq!(fmu.one(c, "fmi3ExitInitializationMode"), OK);
        let mut reference =
            ewb::HybridStepper::new(id, &p, ewb::ContactLaw::Unilateral, 12.0).unwrap();
        let mut t = 0.0;
        for k in 0..50 {
            assert_eq!(fmu.set(c, "V_m", 12.0), OK);
            let end = f64::from(k + 1) * 1e-3;
            assert_eq!(fmu.do_step(c, t, end - t).status, OK);
            reference.step(12.0, 0.0, end - t).unwrap();
            t = end;
        }
        let vrs = [fmu.vr("F_c"), fmu.vr("theta_m")];
        let mut out = [f64::NAN; 2];
        // SAFETY: arrays of two.
        let s = unsafe {
            fmu.sym::<OutputDerivatives>("fmi3GetOutputDerivatives")(
                c,
                vrs.as_ptr(),
                2,
                [1, 1].as_ptr(),
                out.as_mut_ptr(),
                2,
            )
        };
        assert_eq!(s, OK);
        let want = [
            reference.output_derivative(0, 12.0, 0.0),
            reference.output_derivative(ewb::brake::THETA_M, 12.0, 0.0),
        ];
        assert_eq!(out, want, "{id}");
        let d = fmu.derivative(c, false, &[fmu.vr("F_c")], &[fmu.vr("V_m")], &[1.0]);
        assert_eq!(d, [reference.stepper().model().d[0]], "{id}");
        fmu.free(c);
    }
}
