//! What the docs promise an ordinary importer, each broken once by a call the suite's own
//! masters never made (issue 32): continuous states set by their variables in FMI 3.0's
//! Continuous-Time Mode, F_c and T_b >= 0 and written +0 a hair off the disc, no early return
//! without progress, messages that name the caller's numbers in a few digits, and nonsense
//! refused with a message (a time before the last event, time events passed, contradicting
//! settings, an FMI 2.0 ramp handed to FMI 3.0).

#![allow(clippy::not_unsafe_ptr_arg_deref)]

use ewb::ModelId;
use ewb::fmi::sys::fmi2EventInfo;
use ewb_test_support::fmi2::{
    self, Fmu, GetI, NewDiscrete, SetI, SetInputDerivatives as SetRates, logged, messages, vr, vrs,
};
use ewb_test_support::fmi3::{self, Fmu3};

fn logged3(key: usize, text: &str) -> bool {
    fmi3::messages(key).iter().any(|m| m.contains(text))
}

/// An FMI 3.0 Model Exchange instance in Continuous-Time Mode.
fn me3_running(fmu: &Fmu3, key: usize) -> fmi3::Instance {
    let c = fmu.me(key);
    assert_eq!(fmu.enter_init(c, 0.0), fmi3::OK);
    assert_eq!(fmu.one(c, "fmi3ExitInitializationMode"), fmi3::OK);
    assert_eq!(fmu.update(c).0, fmi3::OK);
    assert_eq!(fmu.one(c, "fmi3EnterContinuousTimeMode"), fmi3::OK);
    c
}

/// FMI 3.0.2 lets a Model Exchange importer set a continuous-time state with fmi3SetFloat64
/// in Continuous-Time Mode (it answered "cannot set X_w: it is an output" and went into
/// Error); the state is then what fmi3GetContinuousStates reads. FMI 2.0 keeps its rule.
#[test]
fn fmi3_sets_a_continuous_state_by_its_variable() {
    for id in ModelId::ALL {
        let fmu = Fmu3::load(id);
        let key = 100 + id as usize;
        let c = me3_running(&fmu, key);
        let theta = fmu.vr("theta_m");
        let value = 0.25;
        // SAFETY: arrays of one.
        let s = unsafe { fmu.sym::<fmi3::SetF64>("fmi3SetFloat64")(c, &theta, 1, &value, 1) };
        assert_eq!(s, fmi3::OK, "{id}: {:?}", fmi3::messages(key));
        let n = id.order();
        let mut x = vec![f64::NAN; n];
        // SAFETY: an array of n.
        let s = unsafe { fmu.sym::<fmi3::Vector>("fmi3GetContinuousStates")(c, x.as_mut_ptr(), n) };
        assert_eq!(s, fmi3::OK);
        let k = id.states().iter().position(|s| *s == "theta_m").unwrap();
        assert_eq!(x[k], value, "{id}");
        // A NaN state is refused with a message, and nothing changes.
        let nan = f64::NAN;
        // SAFETY: arrays of one.
        let s = unsafe { fmu.sym::<fmi3::SetF64>("fmi3SetFloat64")(c, &theta, 1, &nan, 1) };
        assert_eq!(s, fmi3::ERROR);
        assert!(
            logged3(key, "it must be finite"),
            "{:?}",
            fmi3::messages(key)
        );
        fmu.free(c);
    }
    // FMI 2.0: fmi2SetReal sets inputs in Continuous-Time Mode, states by fmi2SetContinuousStates.
    let fmu = Fmu::load(ModelId::Rom6);
    let c = fmu.instantiate_me("set-state-2");
    fmu.initialize(c);
    let new_discrete: NewDiscrete = fmu.sym("fmi2NewDiscreteStates");
    let mut info = fmi2EventInfo::default();
    // SAFETY: a valid event info.
    assert_eq!(unsafe { new_discrete(c, &mut info) }, fmi2::OK);
    assert_eq!(fmu.one("fmi2EnterContinuousTimeMode", c), fmi2::OK);
    assert_eq!(fmu.set(c, &[vr("theta_m")], &[0.25]), fmi2::ERROR);
    fmu.free(c);
}

/// Starts a hair off the disc with a hair of voltage (X_w0 down to -1e-300 m, V_m down to
/// 1e-300 V, both signs): F_c and T_b are never below 0 and never -0, in either version;
/// with Event Mode every early return moves the time (some returned at their own
/// communication point, and F_c read -3.7e-296 N).
#[test]
fn forces_stay_physical_a_hair_off_the_disc() {
    let starts = [-1e-300, -1e-250, -1e-200, -1e-100, 0.0, 1e-300, 1e-200];
    let voltages = [1e-300, -1e-300, 1e-200, 12.0, -12.0];
    for id in [
        ModelId::Benchmark,
        ModelId::Rom1,
        ModelId::Rom3,
        ModelId::Rom4,
    ] {
        let fmu2 = Fmu::load(id);
        let fmu3 = Fmu3::load(id);
        for &x0 in &starts {
            for &v in &voltages {
                let name = format!("hair-{id}-{x0:e}-{v:e}");
                let c = fmu2.instantiate(&name);
                assert_eq!(
                    fmu2.set(c, &[vr("X_w"), vr("V_m")], &[x0, v]),
                    fmi2::OK,
                    "{name}"
                );
                fmu2.initialize(c);
                let key = 200;
                let c3 = fmu3.cs(key, true, None);
                assert_eq!(fmu3.set(c3, "X_w", x0), fmi3::OK);
                assert_eq!(fmu3.set(c3, "V_m", v), fmi3::OK);
                assert_eq!(fmu3.enter_init(c3, 0.0), fmi3::OK);
                assert_eq!(fmu3.one(c3, "fmi3ExitInitializationMode"), fmi3::OK);
                assert_eq!(fmu3.update(c3).0, fmi3::OK);
                assert_eq!(fmu3.one(c3, "fmi3EnterStepMode"), fmi3::OK);
                let (mut t3, mut returns) = (0.0, 0);
                for k in 0..20 {
                    assert_eq!(fmu2.step(c, f64::from(k) * 1e-4, 1e-4), fmi2::OK, "{name}");
                    let (_, y) = fmu2.get(c, &vrs(&["F_c", "T_b"]));
                    let target = f64::from(k + 1) * 1e-4;
                    while t3 < target && returns < 200 {
                        let s = fmu3.do_step(c3, t3, target - t3);
                        assert_eq!(s.status, fmi3::OK, "{name}");
                        assert!(
                            s.time > t3,
                            "{name}: an early return at {t3} without progress"
                        );
                        t3 = s.time;
                        returns += 1;
                        if s.event {
                            fmu3.handle_event(c3);
                        }
                    }
                    let (_, y3) = fmu3.get(c3, &["F_c", "T_b"]);
                    for f in y.iter().chain(&y3) {
                        assert!(
                            *f > 0.0 || f.to_bits() == 0,
                            "{name}, step {k}: F_c or T_b = {f:e} (bits {:x})",
                            f.to_bits()
                        );
                    }
                }
                fmu2.free(c);
                fmu3.free(c3);
            }
        }
    }
}

/// At rest in force mode (F_req 0, the motor held at its rest angle) V_drive is +0 V, and
/// lifted F_c is +0 N in every model, not -0.
#[test]
fn no_output_is_negative_zero() {
    for id in ModelId::ALL {
        let fmu = Fmu::load(id);
        let name = format!("zero-{id}");
        let c = fmu.instantiate(&name);
        assert_eq!(fmu.set_int(c, &[vr("control")], &[2]), fmi2::OK);
        fmu.initialize(c);
        assert_eq!(fmu.step(c, 0.0, 1e-3), fmi2::OK);
        let drive = fmu.get(c, &[vr("V_drive")]).1[0];
        assert_eq!(drive.to_bits(), 0, "{id}: V_drive = {drive:e} at rest");
        fmu.free(c);
        let c = fmu.instantiate(&name);
        fmu.initialize(c);
        // Release: the pads lift within 0.6 s of -12 V.
        for k in 0..600 {
            let u = if k < 100 { 12.0 } else { -12.0 };
            assert_eq!(fmu.set(c, &[vr("V_m")], &[u]), fmi2::OK);
            assert_eq!(fmu.step(c, f64::from(k) * 1e-3, 1e-3), fmi2::OK);
        }
        let (_, y) = fmu.get(c, &vrs(&["F_c", "T_b", "X_w"]));
        assert!(y[2] < 0.0, "{id}: not lifted");
        assert_eq!((y[0].to_bits(), y[1].to_bits()), (0, 0), "{id}: {y:?}");
        fmu.free(c);
    }
}

/// The caller's numbers in a few digits, and the caller's step: a supply-limit note for
/// V_m = 1e300 V, a step of 5e-324 s (the refusal named an internal halving, 0 s), a NaN
/// seed (Discard, blaming states too large for double precision).
#[test]
fn messages_name_the_callers_numbers_briefly() {
    let fmu = Fmu::load(ModelId::Rom5);
    let name = "huge-voltage";
    let c = fmu.instantiate(name);
    fmu.initialize(c);
    assert!(fmu.set(c, &[vr("V_m")], &[1e300]) <= fmi2::WARNING);
    assert!(
        logged(
            name,
            "V_m = 1e300 V exceeds the supply limit V_max = 12.0 V"
        ),
        "{:?}",
        messages(name)
    );
    assert!(
        messages(name).iter().all(|m| m.len() < 400),
        "{:?}",
        messages(name)
    );
    fmu.free(c);
    let fmu3 = Fmu3::load(ModelId::Rom5);
    let key = 300;
    let c = fmu3.cs(key, false, None);
    assert_eq!(fmu3.enter_init(c, 0.0), fmi3::OK);
    assert_eq!(fmu3.one(c, "fmi3ExitInitializationMode"), fmi3::OK);
    let s = fmu3.do_step(c, 0.0, 5e-324);
    if s.status != fmi3::OK {
        assert!(logged3(key, "5e-324"), "{:?}", fmi3::messages(key));
    }
    assert!(
        fmi3::messages(key).iter().all(|m| !m.contains("h = 0e0")),
        "{:?}",
        fmi3::messages(key)
    );
    fmu3.free(c);
    let key = 301;
    let c = fmu3.cs(key, false, None);
    assert_eq!(fmu3.enter_init(c, 0.0), fmi3::OK);
    assert_eq!(fmu3.one(c, "fmi3ExitInitializationMode"), fmi3::OK);
    let (unknown, known, seed) = (fmu3.vr("F_c"), fmu3.vr("V_m"), [f64::NAN]);
    let mut out = [0.0];
    // SAFETY: arrays of one.
    let s = unsafe {
        fmu3.sym::<fmi3::Derivative>("fmi3GetDirectionalDerivative")(
            c,
            &unknown,
            1,
            &known,
            1,
            seed.as_ptr(),
            1,
            out.as_mut_ptr(),
            1,
        )
    };
    assert_eq!(s, fmi3::ERROR);
    assert!(
        logged3(key, "seed[0] = NaN is not allowed"),
        "{:?}",
        fmi3::messages(key)
    );
    fmu3.free(c);
}

/// Refused with a message: a Model Exchange time before the last event or the start; an
/// FMI 2.0 ramp handed to FMI 3.0, which has no input derivatives (V_m moved by itself after
/// one step); control = voltage with force_control = true in one call. Warned: an event
/// handled after the importer's time passed ECU instants (nine were skipped in silence).
#[test]
fn nonsense_is_refused_with_a_message() {
    let id = ModelId::Rom5;
    let fmu3 = Fmu3::load(id);
    let key = 400;
    let c = me3_running(&fmu3, key);
    let set_time: fmi3::SetTime = fmu3.sym("fmi3SetTime");
    // SAFETY: a live instance.
    unsafe {
        assert_eq!(set_time(c, 1e-3), fmi3::OK);
        assert_eq!(set_time(c, -1e300), fmi3::ERROR);
    }
    assert!(
        logged3(
            key,
            "time = -1e300 s is before the last event or the start, at 0.0 s"
        ),
        "{:?}",
        fmi3::messages(key)
    );
    fmu3.free(c);
    // Force mode: a jump past nine instants, then the event.
    let key = 401;
    let c = fmu3.me(key);
    let control = fmu3.vr("control");
    // SAFETY: arrays of one.
    let s = unsafe { fmu3.sym::<fmi3::SetI64>("fmi3SetInt64")(c, &control, 1, &2, 1) };
    assert_eq!(s, fmi3::OK);
    assert_eq!(fmu3.enter_init(c, 0.0), fmi3::OK);
    assert_eq!(fmu3.one(c, "fmi3ExitInitializationMode"), fmi3::OK);
    assert_eq!(fmu3.update(c).0, fmi3::OK);
    assert_eq!(fmu3.one(c, "fmi3EnterContinuousTimeMode"), fmi3::OK);
    // SAFETY: a live instance.
    assert_eq!(unsafe { set_time(c, 0.0105) }, fmi3::OK);
    assert_eq!(fmu3.one(c, "fmi3EnterEventMode"), fmi3::OK);
    let (status, next) = fmu3.update(c);
    assert_eq!(status, 1, "fmi3Warning");
    assert!(
        logged3(key, "9 later instants of T_ctrl were passed and skipped"),
        "{:?}",
        fmi3::messages(key)
    );
    assert!(next.is_some_and(|t| t > 0.0105), "{next:?}");
    fmu3.free(c);
    // An FMI 2.0 state taken while V_m ramps.
    let fmu2 = Fmu::load(id);
    let name = "ramp-handover";
    let c2 = fmu2.instantiate(name);
    fmu2.initialize(c2);
    let set_rates: SetRates = fmu2.sym("fmi2SetRealInputDerivatives");
    let (v_m, order, rate) = (vr("V_m"), 1, 50.0);
    // SAFETY: arrays of one.
    assert_eq!(unsafe { set_rates(c2, &v_m, 1, &order, &rate) }, fmi2::OK);
    let state = fmu2.new_state(c2);
    let blob = fmu2.serialize(c2, state).unwrap();
    fmu2.free(c2);
    let key = 402;
    let c = fmu3.cs(key, false, None);
    assert_eq!(fmu3.restore(c, &blob), fmi3::ERROR);
    assert!(
        logged3(key, "FMI 3 has no input derivatives"),
        "{:?}",
        fmi3::messages(key)
    );
    fmu3.free(c);
    // One setting, two views.
    let name = "control-views";
    let c2 = fmu2.instantiate(name);
    let (control, flag) = (vr("control"), vr("force_control"));
    type SetB = SetI;
    let set_bool: SetB = fmu2.sym("fmi2SetBoolean");
    // SAFETY: arrays of one.
    assert_eq!(unsafe { set_bool(c2, &flag, 1, &1) }, fmi2::OK);
    assert_eq!(fmu2.setup(c2), fmi2::OK);
    assert_eq!(fmu2.one("fmi2EnterInitializationMode", c2), fmi2::OK);
    let (_, read) = {
        let get: GetI = fmu2.sym("fmi2GetInteger");
        let mut v = [0];
        // SAFETY: arrays of one.
        (unsafe { get(c2, &control, 1, v.as_mut_ptr()) }, v[0])
    };
    assert_eq!(
        read,
        2,
        "force_control = true reads control = force: {:?}",
        messages(name)
    );
    type SetIB = SetI;
    let set_int: SetIB = fmu2.sym("fmi2SetInteger");
    // SAFETY: arrays of one.
    assert_eq!(unsafe { set_int(c2, &control, 1, &1) }, fmi2::OK);
    let mut on = [7];
    type GetB = GetI;
    let get_bool: GetB = fmu2.sym("fmi2GetBoolean");
    // SAFETY: arrays of one.
    assert_eq!(unsafe { get_bool(c2, &flag, 1, on.as_mut_ptr()) }, fmi2::OK);
    assert_eq!(on[0], 0, "control = voltage reads force_control = false");
    fmu2.free(c2);
}
