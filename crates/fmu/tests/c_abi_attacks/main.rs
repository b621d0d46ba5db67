//! Defects that independent FMI tools and attacks on the C ABI found (each reproduced before
//! it was mended): huge step sizes, FMU states in Model Exchange and across interfaces,
//! stopTime, edited state blobs, output-only pointers, states of other libraries, instance
//! names, non-finite results. Memory of FMU states left unfreed: crates/fmu/tests/state_memory.rs.

use ewb::brake::OUTPUTS;
use ewb::brake_fmu::info;
use ewb::fmi::sys::*;
use ewb::{ModelId, Parameters};
use ewb_test_support::fmi2::*;
use std::sync::mpsc;
use std::time::Duration;

mod blobs;

/// Every output of the table: F_c, T_b and the model outputs X_w ... I_m.
fn outputs(id: ModelId) -> Vec<u32> {
    ["F_c", "T_b"]
        .iter()
        .chain(&OUTPUTS[1..])
        .map(|n| vr_of(id, n))
        .collect()
}

#[test]
fn any_finite_step_size_returns_promptly() {
    // Before: the scaling-and-squaring loop ran i32::MAX times for h >= 1e303.
    for id in ModelId::ALL {
        let p = Parameters::default();
        let ss = id.state_space(&p);
        // The exact state after a very long 12 V step is the steady state: F_c = 12 * DC gain.
        let lu = ss.a.clone().lu();
        let x_inf = -lu.solve(&(&ss.b * 12.0)).unwrap();
        let fc_inf = (ss.c.row(0) * &x_inf)[0] + ss.d[0] * 12.0;
        for h in [1e300, 1e303, 1e306, f64::MAX] {
            let (tx, rx) = mpsc::channel();
            std::thread::spawn(move || {
                let fmu = Fmu::load(id);
                let name = format!("huge-step-{id}-{h:e}");
                let c = fmu.instantiate(&name);
                fmu.initialize(c);
                assert_eq!(fmu.set(c, &[vr("V_m")], &[12.0]), OK);
                let status = fmu.step(c, 0.0, h);
                let read = fmu.get(c, &outputs(id));
                let explained = messages(&name).iter().any(|m| m.contains("fmi2DoStep"));
                fmu.free(c);
                tx.send((status, read, explained)).unwrap();
            });
            let (status, (read_status, values), explained) = rx
                .recv_timeout(Duration::from_secs(60))
                .unwrap_or_else(|_| panic!("{id}: fmi2DoStep(h = {h:e}) did not return"));
            match status {
                OK => {
                    assert_eq!(read_status, OK, "{id}, h = {h:e}");
                    assert!(values.iter().all(|v| v.is_finite()), "{id}: {values:?}");
                    let fc = values[0];
                    assert!(
                        (fc - fc_inf).abs() <= 1e-9 * fc_inf.abs(),
                        "{id}, h = {h:e}: F_c = {fc}, the steady state is {fc_inf}"
                    );
                }
                ERROR => assert!(explained, "{id}, h = {h:e}: an error without a message"),
                other => panic!("{id}, h = {h:e}: status {other}"),
            }
        }
    }
}

/// Event Mode, then Continuous-Time Mode at t = 0.5 with some state and input.
fn into_continuous_time(fmu: &Fmu, c: fmi2Component) {
    let nds: NewDiscrete = fmu.sym("fmi2NewDiscreteStates");
    let mut event = fmi2EventInfo::default();
    // SAFETY: a valid pointer.
    assert_eq!(unsafe { nds(c, &mut event) }, OK);
    assert_eq!(fmu.one("fmi2EnterContinuousTimeMode", c), OK);
    assert_eq!(fmu.set_time(c, 0.5), OK);
    let x: Vec<f64> = (0..fmu.id.order())
        .map(|k| 1e-4 * (k as f64 + 1.0))
        .collect();
    assert_eq!(fmu.set_states(c, &x), OK);
    assert_eq!(fmu.set(c, &[vr("V_m")], &[5.0]), OK);
}

#[test]
fn model_exchange_states_serialise_in_event_and_continuous_time_mode() {
    // Before: fmi2SerializedFMUstateSize panicked ("a listed state") and the instance was dead.
    for id in ModelId::ALL {
        let fmu = Fmu::load(id);
        let name = format!("me-serialise-{id}");
        let c = fmu.instantiate_me(&name);
        fmu.initialize(c);
        let in_event_mode = fmu.new_state(c);
        let event_blob = fmu
            .serialize(c, in_event_mode)
            .expect("Event Mode serialises");
        into_continuous_time(&fmu, c);
        let in_ct_mode = fmu.new_state(c);
        let ct_blob = fmu
            .serialize(c, in_ct_mode)
            .expect("Continuous-Time Mode serialises");
        let (status, dx) = fmu.derivatives(c);
        assert_eq!(status, OK);

        let other = fmu.instantiate_me(&format!("{name}-other"));
        let mut restored = std::ptr::null_mut();
        assert_eq!(fmu.deserialize(other, &ct_blob, &mut restored), OK);
        assert_eq!(fmu.set_state(other, restored), OK);
        assert_eq!(fmu.derivatives(other), (OK, dx.clone()), "{id}");
        assert_eq!(
            fmu.set_time(other, 0.6),
            OK,
            "restored into Continuous-Time Mode"
        );
        let mut from_event_mode = std::ptr::null_mut();
        assert_eq!(
            fmu.deserialize(other, &event_blob, &mut from_event_mode),
            OK
        );
        assert_eq!(fmu.set_state(other, from_event_mode), OK);
        assert_eq!(
            fmu.one("fmi2EnterContinuousTimeMode", other),
            OK,
            "restored into Event Mode"
        );
        fmu.free(other);
        fmu.free(c);
    }
}

#[test]
fn a_state_of_the_other_interface_is_refused() {
    // Before: a CS state turned an ME instance into a CS one in StepComplete, and back.
    let id = ModelId::Rom5;
    let fmu = Fmu::load(id);
    let cs = fmu.instantiate("interfaces-cs");
    fmu.initialize(cs);
    let cs_state = fmu.new_state(cs);
    let cs_blob = fmu.serialize(cs, cs_state).unwrap();
    let me = fmu.instantiate_me("interfaces-me");
    fmu.initialize(me);
    let me_state = fmu.new_state(me);
    let me_blob = fmu.serialize(me, me_state).unwrap();

    assert_eq!(fmu.set_state(me, cs_state), ERROR);
    assert!(logged(
        "interfaces-me",
        "is of a Co-Simulation instance; this instance is Model Exchange"
    ));
    assert_eq!(
        fmu.step(me, 0.0, 1e-3),
        ERROR,
        "still no Co-Simulation instance"
    );
    assert!(logged(
        "interfaces-me",
        "fmi2DoStep: illegal call in state Error"
    ));
    assert_eq!(fmu.set_state(cs, me_state), ERROR);
    assert!(logged(
        "interfaces-cs",
        "is of a Model Exchange instance; this instance is Co-Simulation"
    ));

    for (c, name, blob, theirs) in [
        (me, "interfaces-me", &cs_blob, "Co-Simulation"),
        (cs, "interfaces-cs", &me_blob, "Model Exchange"),
    ] {
        assert_eq!(fmu.one("fmi2Reset", c), OK);
        fmu.initialize(c);
        let mut out = std::ptr::null_mut();
        assert_eq!(fmu.deserialize(c, blob, &mut out), ERROR);
        assert!(out.is_null());
        assert!(logged(
            name,
            &format!("the FMU state is of a {theirs} instance")
        ));
    }
    fmu.free(me);
    fmu.free(cs);
}

#[test]
fn stop_time_is_enforced() {
    let fmu = Fmu::load(ModelId::Benchmark);
    let c = fmu.instantiate("stop-cs");
    assert_eq!(fmu.setup_with(c, 0.0, Some(0.01)), OK);
    assert_eq!(fmu.one("fmi2EnterInitializationMode", c), OK);
    assert_eq!(fmu.one("fmi2ExitInitializationMode", c), OK);
    assert_eq!(fmu.step(c, 0.0, 0.5), ERROR);
    assert!(logged("stop-cs", "ends at 0.5 s, past stopTime = 0.01 s"));
    // Up to the stop time, rounding of the master's clock included, every step is taken.
    assert_eq!(fmu.one("fmi2Reset", c), OK);
    assert_eq!(fmu.setup_with(c, 0.0, Some(0.01)), OK);
    assert_eq!(fmu.one("fmi2EnterInitializationMode", c), OK);
    assert_eq!(fmu.one("fmi2ExitInitializationMode", c), OK);
    let mut t = 0.0;
    for _ in 0..10 {
        assert_eq!(fmu.step(c, t, 1e-3), OK, "t = {t}");
        t += 1e-3;
    }
    assert_ne!(t, 0.01, "the clock has rounded");
    assert_eq!(fmu.step(c, t, 1e-3), ERROR);
    fmu.free(c);

    let me = fmu.instantiate_me("stop-me");
    assert_eq!(fmu.setup_with(me, 0.0, Some(0.01)), OK);
    assert_eq!(fmu.one("fmi2EnterInitializationMode", me), OK);
    assert_eq!(fmu.one("fmi2ExitInitializationMode", me), OK);
    // An integrator may evaluate a little past its last output point (CVODE, as fmpy calls
    // it, steps past it and interpolates back): up to 5 % of the experiment.
    assert_eq!(fmu.set_time(me, 0.01), OK);
    assert_eq!(fmu.set_time(me, 0.0105), OK);
    assert_eq!(fmu.set_time(me, 0.0106), ERROR);
    assert!(logged(
        "stop-me",
        "time = 0.0106 s is past stopTime = 0.01 s"
    ));
    assert_eq!(fmu.one("fmi2Reset", me), OK);
    assert_eq!(fmu.setup_with(me, 0.0, Some(0.01)), OK);
    assert_eq!(fmu.one("fmi2EnterInitializationMode", me), OK);
    assert_eq!(fmu.one("fmi2ExitInitializationMode", me), OK);
    assert_eq!(fmu.set_time(me, 5.0), ERROR);
    fmu.free(me);

    // Without a stop time, any step.
    let free_run = fmu.instantiate("stop-none");
    fmu.initialize(free_run);
    assert_eq!(fmu.step(free_run, 0.0, 0.5), OK);
    fmu.free(free_run);
}

#[test]
fn deserialize_never_reads_its_output_pointer() {
    // Before: *FMUstate was read to reuse a state: SIGSEGV for an uninitialised pointer.
    let fmu = Fmu::load(ModelId::Rom2);
    let c = fmu.instantiate("output-only");
    fmu.initialize(c);
    let state = fmu.new_state(c);
    let bytes = fmu.serialize(c, state).unwrap();
    let mut freed = fmu.new_state(c);
    let stale = freed;
    assert_eq!(fmu.free_state(c, &mut freed), OK);
    for garbage in [
        0x1usize as fmi2FMUstate,
        0xdead_beef_usize as fmi2FMUstate,
        stale,
    ] {
        let mut out = garbage;
        assert_eq!(fmu.deserialize(c, &bytes, &mut out), OK);
        assert!(!out.is_null());
        assert_eq!(fmu.set_state(c, out), OK);
    }
    fmu.free(c);
}

#[test]
fn a_state_of_another_library_or_instance_is_refused_by_every_state_call() {
    // Before: another model's state was accepted by the size, serialise and free calls.
    let (fmu, foreign) = (Fmu::load(ModelId::Rom4), Fmu::load(ModelId::Rom6));
    let c = fmu.instantiate("own");
    fmu.initialize(c);
    let f = foreign.instantiate("foreign");
    foreign.initialize(f);
    let theirs = foreign.new_state(f);
    let mut n = 0usize;
    let size: Size = fmu.sym("fmi2SerializedFMUstateSize");
    let serialize: Serialize = fmu.sym("fmi2SerializeFMUstate");
    let mut buffer = [0u8; 4096];
    let (n_out, buffer_out): (*mut usize, *mut fmi2Byte) = (&mut n, buffer.as_mut_ptr().cast());
    type Call<'a> = Box<dyn Fn() -> fmi2Status + 'a>;
    let calls: [(&str, Call); 4] = [
        ("set", Box::new(|| fmu.set_state(c, theirs))),
        // SAFETY: valid pointers; the state is foreign and must be refused unread.
        ("size", Box::new(|| unsafe { size(c, theirs, n_out) })),
        // SAFETY: as above, with a buffer of 4096 bytes.
        (
            "serialise",
            Box::new(|| unsafe { serialize(c, theirs, buffer_out, 4096) }),
        ),
        ("free", Box::new(|| fmu.free_state(c, &mut { theirs }))),
    ];
    for (what, call) in calls {
        assert_eq!(fmu.one("fmi2Reset", c), OK);
        fmu.initialize(c);
        let before = message_count("own");
        assert_eq!(call(), ERROR, "{what}");
        assert!(
            messages("own")[before..]
                .iter()
                .any(|m| m.contains("made by another FMU's library")),
            "{what}: {:?}",
            messages("own")
        );
    }
    // A state of another instance of the same library: set, sized, serialised; freed only by
    // the instance that made it.
    assert_eq!(fmu.one("fmi2Reset", c), OK);
    fmu.initialize(c);
    let sibling = fmu.instantiate("sibling");
    fmu.initialize(sibling);
    let mut shared = fmu.new_state(sibling);
    assert_eq!(fmu.set_state(c, shared), OK);
    assert!(fmu.serialize(c, shared).is_ok());
    assert_eq!(fmu.free_state(c, &mut shared), ERROR);
    assert!(logged(
        "own",
        "made by another instance: free it with that instance"
    ));
    assert_eq!(fmu.free_state(sibling, &mut shared), OK);
    foreign.free(f);
    fmu.free(sibling);
    fmu.free(c);
}

#[test]
fn a_stale_state_is_refused_without_reading_freed_memory() {
    let fmu = Fmu::load(ModelId::Rom1);
    let c = fmu.instantiate("stale");
    fmu.initialize(c);
    let mut s = fmu.new_state(c);
    let stale = s;
    assert_eq!(fmu.free_state(c, &mut s), OK);
    assert!(s.is_null());
    assert_eq!(fmu.set_state(c, stale), ERROR);
    assert!(logged("stale", "FMUstate was freed by fmi2FreeFMUstate"));
    assert_eq!(fmu.one("fmi2Reset", c), OK);
    assert_eq!(fmu.free_state(c, &mut { stale }), ERROR);
    assert!(logged("stale", "*FMUstate was already freed"));
    fmu.free(c);
}

#[test]
fn an_instance_name_of_white_space_is_refused() {
    let fmu = Fmu::load(ModelId::Rom3);
    for name in ["   ", "\t", " \n "] {
        let c = fmu.instantiate_with(
            Some(name),
            fmi2Type_fmi2CoSimulation,
            &info(ModelId::Rom3).guid,
            Some(&callbacks()),
        );
        assert!(c.is_null(), "{name:?}");
        assert!(logged(
            name,
            "it must have at least one character that is not white space"
        ));
    }
}

#[test]
fn no_call_returns_a_non_finite_number_with_ok() {
    // Before: fmi2GetDerivatives returned -inf with fmi2OK for huge finite states.
    for id in ModelId::ALL {
        let fmu = Fmu::load(id);
        let name = format!("huge-states-{id}");
        let me = fmu.instantiate_me(&name);
        fmu.initialize(me);
        into_continuous_time(&fmu, me);
        let huge = vec![1e308; id.order()];
        assert_eq!(fmu.set_states(me, &huge), OK, "finite states are allowed");
        let before = message_count(&name);
        let (status, dx) = fmu.derivatives(me);
        let explained = || {
            messages(&name)[before..]
                .iter()
                .any(|m| m.contains("is not a finite number: the states are too large"))
        };
        match status {
            OK => assert!(dx.iter().all(|v| v.is_finite()), "{id}: {dx:?} with fmi2OK"),
            s => assert!(
                s == fmi2Status_fmi2Discard && explained(),
                "{id}: status {s}"
            ),
        }
        if id == ModelId::Benchmark {
            // K_a / M_w ~ 1e9 s^-2 in der(V_w): the exact derivative exceeds double precision.
            assert_eq!(status, fmi2Status_fmi2Discard);
        }
        let (status, fc) = fmu.get(me, &[vr("F_c")]);
        assert!(
            status != OK || fc[0].is_finite(),
            "{id}: F_c = {} with fmi2OK",
            fc[0]
        );
        // Discard leaves the instance usable: smaller states evaluate.
        assert_eq!(fmu.set_states(me, &vec![1e-3; id.order()]), OK);
        let (status, dx) = fmu.derivatives(me);
        assert_eq!(status, OK);
        assert!(dx.iter().all(|v| v.is_finite()));
        fmu.free(me);

        // Co-Simulation: an initial state whose clamping force (K_cal ~ 1e9 N/m times
        // X_w, or the equivalent through the screw) exceeds double precision.
        let cs_name = format!("huge-cs-{id}");
        let cs = fmu.instantiate(&cs_name);
        let huge = vec![1e308; id.order()];
        let states: Vec<u32> = id.states().iter().map(|s| vr_of(id, s)).collect();
        assert_eq!(fmu.set(cs, &states, &huge), OK);
        fmu.initialize(cs);
        let (status, values) = fmu.get(cs, &outputs(id));
        assert!(
            status != OK || values.iter().all(|v| v.is_finite()),
            "{id}: {values:?}"
        );
        if id == ModelId::Benchmark {
            assert_eq!(status, ERROR);
            assert!(
                logged(&cs_name, "F_c = inf is not a finite number"),
                "{:?}",
                messages(&cs_name)
            );
        }
        fmu.free(cs);
    }
}

#[test]
fn a_non_finite_state_is_named() {
    let fmu = Fmu::load(ModelId::Rom3);
    let me = fmu.instantiate_me("nan-state");
    fmu.initialize(me);
    into_continuous_time(&fmu, me);
    assert_eq!(fmu.set_states(me, &[0.0, 0.0, f64::NAN, 0.0]), ERROR);
    assert!(logged(
        "nan-state",
        "x[2] (omega_m) = NaN is not allowed: it must be finite"
    ));
    fmu.free(me);
}
