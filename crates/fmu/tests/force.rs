//! Force-request mode through the C ABI: the ECU's state in FMU states and blobs, the rules
//! for its parameters, the bound on the instants of one step, and Model Exchange's time
//! events. The accuracy of the sampled loop is tested against an independent 40-digit
//! reference in tests/python/test_force.py.

use ewb::ModelId;
use ewb::fmi::sys::*;
use ewb_test_support::fmi2::*;

/// An instance in force-request mode, initialised with the request `f_req`.
fn force_instance(fmu: &Fmu, name: &str, f_req: f64) -> fmi2Component {
    let c = fmu.instantiate(name);
    assert_eq!(fmu.set_int(c, &[vr("control")], &[2]), OK);
    assert_eq!(fmu.setup(c), OK);
    assert_eq!(fmu.one("fmi2EnterInitializationMode", c), OK);
    assert_eq!(fmu.set(c, &[vr("F_req")], &[f_req]), OK);
    assert_eq!(fmu.one("fmi2ExitInitializationMode", c), OK);
    c
}

/// Steps of 1 ms with a request of 2 kN, then release; F_c, theta_m, V_drive after each.
fn run(fmu: &Fmu, c: fmi2Component, t0: f64, steps: usize) -> Vec<f64> {
    (0..steps)
        .flat_map(|k| {
            let f_req = if k < steps / 2 { 2000.0 } else { 0.0 };
            assert_eq!(fmu.set(c, &[vr("F_req")], &[f_req]), OK);
            assert_eq!(fmu.step(c, t0 + k as f64 * 1e-3, 1e-3), OK);
            fmu.get(c, &vrs(&["F_c", "theta_m", "V_drive"])).1
        })
        .collect()
}

#[test]
fn the_ecu_holds_its_voltage_from_the_first_instant() {
    let fmu = Fmu::load(ModelId::Rom6);
    let c = force_instance(&fmu, "first-instant", 5000.0);
    // Instant 0 ran at fmi2ExitInitializationMode: Kp e = 100 V, clamped to V_max.
    assert_eq!(fmu.get(c, &[vr("V_drive")]).1[0], 12.0);
    // V_m is ignored in force mode.
    assert_eq!(fmu.set(c, &[vr("V_m")], &[-12.0]), OK);
    assert_eq!(fmu.step(c, 0.0, 1e-3), OK);
    assert_eq!(fmu.get(c, &[vr("V_drive")]).1[0], 12.0);
    fmu.free(c);
}

#[test]
fn a_state_saved_in_force_mode_continues_bit_for_bit() {
    for id in ModelId::ALL {
        let fmu = Fmu::load(id);
        let c = force_instance(&fmu, &format!("ecu-state-{id}"), 0.0);
        run(&fmu, c, 0.0, 200);
        let state = fmu.new_state(c);
        let blob = fmu.serialize(c, state).unwrap();
        let first = run(&fmu, c, 0.2, 200);
        assert_eq!(fmu.set_state(c, state), OK);
        assert_eq!(run(&fmu, c, 0.2, 200), first, "{id}: rollback");
        let d = force_instance(&fmu, &format!("ecu-copy-{id}"), 0.0);
        let mut copy = std::ptr::null_mut();
        assert_eq!(fmu.deserialize(d, &blob, &mut copy), OK);
        assert_eq!(fmu.set_state(d, copy), OK);
        assert_eq!(run(&fmu, d, 0.2, 200), first, "{id}: deserialised");
        fmu.free(d);
        fmu.free(c);
    }
}

/// The ECU's numbers in a blob are found by the held voltage, 12 V, stored once after the
/// values; z lies before it and the next instant's index two numbers after it.
#[test]
fn a_blob_with_an_ecu_state_out_of_reach_is_refused() {
    let fmu = Fmu::load(ModelId::Benchmark);
    let c = force_instance(&fmu, "ecu-blob", 3000.0);
    assert_eq!(fmu.step(c, 0.0, 1e-3), OK);
    let state = fmu.new_state(c);
    let blob = fmu.serialize(c, state).unwrap();
    // The held voltage, 12 V, is stored once; find it after the values (the model's
    // numbers end the blob: mode, z, held, t_start, next, then the stepper).
    let held = 12.0f64.to_le_bytes();
    let at = (0..blob.len() - 8)
        .rev()
        .find(|&i| blob[i..i + 8] == held)
        .expect("the held voltage in the blob");
    let edit = |offset: usize, value: f64| {
        let mut b = blob.clone();
        b[offset..offset + 8].copy_from_slice(&value.to_le_bytes());
        reseal(b)
    };
    for (bytes, message) in [
        (
            edit(at, 12.5),
            "the controller's saved voltage 12.5 V is outside",
        ),
        (
            edit(at - 8, f64::NAN),
            "the controller's saved integrator z = NaN",
        ),
        (
            edit(at + 16, 2.5),
            "the controller's saved instant index 2.5",
        ),
        // Clocks no run reaches at the state's time (1 ms): not yet started, started long
        // ago with its next instant far behind, the next instant far ahead; and z beyond
        // V_max/Ki.
        (edit(at + 8, 1e300), "does not fit the FMU state's time"),
        (edit(at + 8, -1e300), "does not fit the FMU state's time"),
        (
            edit(at + 16, 2f64.powi(53)),
            "does not fit the FMU state's time",
        ),
        (edit(at - 8, 1e300), "is beyond V_max/Ki"),
    ] {
        let name = format!("ecu-victim-{message}");
        let victim = force_instance(&fmu, &name, 0.0);
        let mut out = std::ptr::null_mut();
        assert_eq!(
            fmu.deserialize(victim, &bytes, &mut out),
            ERROR,
            "{message}"
        );
        assert!(out.is_null());
        assert!(logged(&name, message), "{:?}", messages(&name));
        fmu.free(victim);
    }
    // The editing itself is sound: the unedited blob, resealed, is accepted.
    let mut out = std::ptr::null_mut();
    assert_eq!(fmu.deserialize(c, &reseal(blob.clone()), &mut out), OK);
    fmu.free(c);
}

#[test]
fn the_controller_parameters_are_checked() {
    let fmu = Fmu::load(ModelId::Rom4);
    for (name, value, message) in [
        (
            "T_ctrl",
            0.0,
            "parameter T_ctrl = 0.0 is not allowed: it must be a finite number >= 1e-6 (s)",
        ),
        ("Kp", -1.0, "Kp = -1"),
        ("K_theta", f64::INFINITY, "K_theta = inf"),
    ] {
        let instance = format!("gains-{name}");
        let c = fmu.instantiate(&instance);
        assert_eq!(fmu.set_int(c, &[vr("control")], &[2]), OK);
        let set = fmu.set(c, &[vr(name)], &[value]);
        let refused = set == ERROR || {
            assert_eq!(fmu.setup(c), OK);
            assert_eq!(fmu.one("fmi2EnterInitializationMode", c), OK);
            fmu.one("fmi2ExitInitializationMode", c) == ERROR
        };
        assert!(refused, "{name} = {value}");
        assert!(logged(&instance, message), "{:?}", messages(&instance));
        fmu.free(c);
    }
    let c = fmu.instantiate("control-9");
    assert_eq!(fmu.set_int(c, &[vr("control")], &[9]), ERROR);
    assert!(
        logged("control-9", "control = 9 is not allowed"),
        "{:?}",
        messages("control-9")
    );
    fmu.free(c);
}

#[test]
fn a_step_with_too_many_instants_is_refused_and_changes_nothing() {
    let fmu = Fmu::load(ModelId::Rom5);
    let c = fmu.instantiate("instants");
    assert_eq!(fmu.set_int(c, &[vr("control")], &[2]), OK);
    assert_eq!(fmu.set(c, &[vr("T_ctrl")], &[1e-6]), OK);
    fmu.initialize(c);
    let before = fmu.get(c, &vrs(&["F_c", "theta_m", "V_drive"])).1;
    // 1 s of 1 us instants: 1e6, beyond the bound of 20,000 per step (a second's work).
    assert_eq!(fmu.step(c, 0.0, 1.0), ERROR);
    assert!(
        logged("instants", "holds more than 20000 controller instants"),
        "{:?}",
        messages("instants")
    );
    assert_eq!(fmu.get(c, &vrs(&["F_c", "theta_m", "V_drive"])).1, before);
    fmu.free(c);
}

/// A sample period below 1 us is refused when set (1 ns made one step of 1 ms cost 37 s,
/// and 1e-17 s at startTime = 1 kept Model Exchange at one time forever).
#[test]
fn a_sample_period_below_a_microsecond_is_refused() {
    let fmu = Fmu::load(ModelId::Rom5);
    for (name, period) in [("period-1ns", 1e-9), ("period-1e-17", 1e-17)] {
        let c = fmu.instantiate_me(name);
        assert_eq!(fmu.set_int(c, &[vr("control")], &[2]), OK);
        assert_eq!(fmu.set(c, &[vr("T_ctrl")], &[period]), ERROR);
        assert!(
            logged(name, "it must be a finite number >= 1e-6 (s)"),
            "{:?}",
            messages(name)
        );
        fmu.free(c);
    }
}

/// Model Exchange from a start time where T_ctrl is below the resolution of time (1 us at
/// 1e11 s) is refused at fmi2ExitInitializationMode: every next event time would equal the
/// current time and the importer would hang. Co-Simulation refuses the same start.
#[test]
fn a_clock_that_cannot_advance_is_refused_at_initialization() {
    let fmu = Fmu::load(ModelId::Rom6);
    for me in [true, false] {
        let name = format!("late-start-{me}");
        let c = if me {
            fmu.instantiate_me(&name)
        } else {
            fmu.instantiate(&name)
        };
        assert_eq!(fmu.set_int(c, &[vr("control")], &[2]), OK);
        assert_eq!(fmu.set(c, &[vr("T_ctrl")], &[1e-6]), OK);
        assert_eq!(fmu.setup_with(c, 1e11, None), OK);
        assert_eq!(fmu.one("fmi2EnterInitializationMode", c), OK);
        assert_eq!(fmu.one("fmi2ExitInitializationMode", c), ERROR);
        assert!(
            logged(
                &name,
                "below the resolution of time at the start time 100000000000.0 s"
            ),
            "{:?}",
            messages(&name)
        );
        fmu.free(c);
    }
}

/// Kp = Ki = 0 with F_req = 1.7e308 N (each allowed): the integrator stays finite and every
/// step succeeds (z overflowed after about 1058 instants and the step failed with advice to
/// take shorter steps).
#[test]
fn a_huge_request_keeps_the_integrator_finite() {
    let fmu = Fmu::load(ModelId::Rom6);
    let c = fmu.instantiate("huge-request");
    assert_eq!(fmu.set_int(c, &[vr("control")], &[2]), OK);
    assert_eq!(fmu.set(c, &vrs(&["Kp", "Ki"]), &[0.0, 0.0]), OK);
    fmu.initialize(c);
    for k in 0..2000 {
        assert_eq!(fmu.set(c, &[vr("F_req")], &[1.7e308]), OK);
        assert_eq!(
            fmu.step(c, f64::from(k) * 1e-3, 1e-3),
            OK,
            "step {k}: {:?}",
            messages("huge-request")
        );
    }
    let y = fmu.get(c, &vrs(&["F_c", "V_drive"]));
    assert_eq!(y.0, OK);
    assert!(y.1.iter().all(|x| x.is_finite()), "{:?}", y.1);
    let state = fmu.new_state(c);
    let blob = fmu.serialize(c, state).unwrap();
    let mut back = std::ptr::null_mut();
    assert_eq!(fmu.deserialize(c, &blob, &mut back), OK);
    fmu.free(c);
}

#[test]
fn model_exchange_reports_the_instants_as_time_events() {
    for id in [ModelId::Benchmark, ModelId::Rom6] {
        let fmu = Fmu::load(id);
        let c = fmu.instantiate_me(&format!("me-ecu-{id}"));
        assert_eq!(fmu.set_int(c, &[vr("control")], &[2]), OK);
        assert_eq!(fmu.set(c, &[vr("T_ctrl")], &[2e-3]), OK);
        fmu.initialize(c);
        let nds: NewDiscrete = fmu.sym("fmi2NewDiscreteStates");
        let mut info = fmi2EventInfo::default();
        // SAFETY: a valid instance and event info.
        assert_eq!(unsafe { nds(c, &mut info) }, OK);
        assert_eq!((info.nextEventTimeDefined, info.nextEventTime), (1, 2e-3));
        // At the event: the ECU samples (F_req = 1 kN now), the next one is 2 T_ctrl.
        assert_eq!(fmu.one("fmi2EnterContinuousTimeMode", c), OK);
        assert_eq!(fmu.set_time(c, 2e-3), OK);
        assert_eq!(fmu.set(c, &[vr("F_req")], &[1000.0]), OK);
        assert_eq!(fmu.one("fmi2EnterEventMode", c), OK);
        // SAFETY: as above.
        assert_eq!(unsafe { nds(c, &mut info) }, OK);
        assert_eq!((info.nextEventTimeDefined, info.nextEventTime), (1, 4e-3));
        assert_eq!(fmu.get(c, &[vr("V_drive")]).1[0], 12.0);
        fmu.free(c);
    }
}

/// A Model Exchange integrator that has passed instants it has not handled yet (the time
/// 5 ms, the next instant still at 1 ms) is a state the FMU wrote itself: it is accepted back.
/// Co-Simulation, which runs every instant before a step's end, refuses such a clock.
#[test]
fn a_model_exchange_state_past_its_time_event_is_accepted_back() {
    let fmu = Fmu::load(ModelId::Rom6);
    let c = fmu.instantiate_me("me-past-event");
    assert_eq!(fmu.set_int(c, &[vr("control")], &[2]), OK);
    fmu.initialize(c);
    let nds: NewDiscrete = fmu.sym("fmi2NewDiscreteStates");
    let mut info = fmi2EventInfo::default();
    // SAFETY: a valid instance and event info.
    assert_eq!(unsafe { nds(c, &mut info) }, OK);
    assert_eq!((info.nextEventTimeDefined, info.nextEventTime), (1, 1e-3));
    assert_eq!(fmu.one("fmi2EnterContinuousTimeMode", c), OK);
    assert_eq!(fmu.set_time(c, 5e-3), OK);
    let state = fmu.new_state(c);
    let blob = fmu.serialize(c, state).unwrap();
    let mut back = std::ptr::null_mut();
    assert_eq!(
        fmu.deserialize(c, &blob, &mut back),
        OK,
        "{:?}",
        messages("me-past-event")
    );
    assert_eq!(fmu.set_state(c, back), OK);
    fmu.free(c);
}
