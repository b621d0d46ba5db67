//! The raw C ABI of the FMU libraries, through libloading: call orders, NULL pointers,
//! bad values, logging, threads. Each misuse must be answered with an error and a message,
//! and must leave the values as they were.
#![allow(clippy::missing_safety_doc)]

use ewb::brake_fmu::info;
use ewb::fmi::sys::*;
use ewb::{ModelId, Parameters};
use ewb_test_support::fmi2::*;
use std::ffi::c_void;

#[test]
fn only_fmi2_functions_are_exported() {
    let fmu = Fmu::load(ModelId::Rom3);
    // SAFETY: looking symbols up, not calling them.
    unsafe {
        assert!(fmu.lib.get::<*const c_void>(b"callback_log").is_err());
        assert!(fmu.lib.get::<*const c_void>(b"fmi2DoStep").is_ok());
    }
    let v: Version = fmu.sym("fmi2GetVersion");
    // SAFETY: returns a static string.
    assert_eq!(
        unsafe { std::ffi::CStr::from_ptr(v()) }.to_str().unwrap(),
        "2.0"
    );
}

#[test]
fn instantiate_checks_its_arguments() {
    let fmu = Fmu::load(ModelId::Rom1);
    let guid = info(ModelId::Rom1).guid;
    let cb = callbacks();
    let wrong_guid = info(ModelId::Rom2).guid;
    assert!(
        fmu.instantiate_with(
            Some("bad-guid"),
            fmi2Type_fmi2CoSimulation,
            &wrong_guid,
            Some(&cb)
        )
        .is_null()
    );
    assert!(logged("bad-guid", "fmuGUID"));
    assert!(
        fmu.instantiate_with(Some("type7"), 7, &guid, Some(&cb))
            .is_null()
    );
    assert!(logged("type7", "fmuType = 7 is not allowed"));
    assert!(
        fmu.instantiate_with(Some(""), fmi2Type_fmi2CoSimulation, &guid, Some(&cb))
            .is_null()
    );
    assert!(
        fmu.instantiate_with(None, fmi2Type_fmi2CoSimulation, &guid, Some(&cb))
            .is_null()
    );
    assert!(
        fmu.instantiate_with(Some("no-callbacks"), fmi2Type_fmi2CoSimulation, &guid, None)
            .is_null()
    );
    let c = fmu.instantiate("fine");
    fmu.free(c);
}

#[test]
fn illegal_call_orders_are_refused_until_reset() {
    let fmu = Fmu::load(ModelId::Benchmark);
    let name = "order";
    let c = fmu.instantiate(name);
    assert_eq!(fmu.step(c, 0.0, 1e-3), ERROR);
    assert!(logged(
        name,
        "fmi2DoStep: illegal call in state Instantiated"
    ));
    // After an error only what the standard allows: Get, Reset, FreeInstance...
    assert_eq!(fmu.set(c, &[vr("V_m")], &[1.0]), ERROR);
    assert!(logged(name, "fmi2SetReal: illegal call in state Error"));
    assert_eq!(fmu.get(c, &[vr("V_m")]).0, OK);
    assert_eq!(fmu.one("fmi2Reset", c), OK);
    fmu.initialize(c);
    assert_eq!(fmu.one("fmi2EnterInitializationMode", c), ERROR);
    assert!(logged(
        name,
        "fmi2EnterInitializationMode: illegal call in state StepComplete"
    ));
    fmu.free(c);

    // A clean run after fmi2Reset equals a fresh instance's, bit for bit.
    let c = fmu.instantiate("fresh");
    fmu.initialize(c);
    let fresh = fmu.run(c, 300);
    assert_eq!(fmu.one("fmi2Terminate", c), OK);
    assert_eq!(fmu.one("fmi2Reset", c), OK);
    fmu.initialize(c);
    assert_eq!(fmu.run(c, 300), fresh);
    fmu.free(c);
}

#[test]
fn null_pointers_are_errors() {
    let fmu = Fmu::load(ModelId::Rom4);
    let name = "nulls";
    let c = fmu.instantiate(name);
    assert_eq!(fmu.one("fmi2Reset", std::ptr::null_mut()), ERROR);
    fmu.free(std::ptr::null_mut());
    fmu.initialize(c);
    let mut v = [0.0];
    // SAFETY: deliberately NULL arrays with n > 0.
    unsafe {
        assert_eq!(
            fmu.sym::<Get>("fmi2GetReal")(c, std::ptr::null(), 1, v.as_mut_ptr()),
            ERROR
        );
    }
    assert!(logged(name, "fmi2GetReal: vr[] is NULL"));
    assert_eq!(fmu.one("fmi2Reset", c), OK);
    fmu.initialize(c);
    // SAFETY: as above.
    unsafe {
        assert_eq!(
            fmu.sym::<Get>("fmi2GetReal")(c, [1u32].as_ptr(), 1, std::ptr::null_mut()),
            ERROR
        );
    }
    assert!(logged(name, "fmi2GetReal: value[] is NULL"));
    assert_eq!(fmu.one("fmi2Reset", c), OK);
    // n = 0 with NULL arrays is a valid empty call.
    // SAFETY: as above.
    unsafe {
        assert_eq!(
            fmu.sym::<Set>("fmi2SetReal")(c, std::ptr::null(), 0, std::ptr::null()),
            OK
        );
    }
    fmu.free(c);
}

#[test]
fn bad_values_are_refused_and_change_nothing() {
    let fmu = Fmu::load(ModelId::Rom3);
    let k_a = Parameters::default().k_a;
    type Misuse<'a> = Box<dyn Fn(fmi2Component) -> fmi2Status + 'a>;
    let cases: Vec<(&str, Misuse, &str)> = vec![
        (
            "unknown-vr",
            Box::new(|c| fmu.set(c, &[vr("V_m"), 99], &[5.0, 1.0])),
            "unknown value reference 99",
        ),
        (
            "wrong-type",
            Box::new(|c| fmu.set(c, &[vr("V_m"), vr("n_faces")], &[5.0, 1.0])),
            "is of type Integer, not Real",
        ),
        (
            "nan-input",
            Box::new(|c| fmu.set(c, &[vr("V_m")], &[f64::NAN])),
            "V_m = NaN is not allowed",
        ),
        (
            "negative-k-a",
            Box::new(|c| fmu.set(c, &[vr("V_m"), vr("K_a")], &[5.0, -1.0])),
            "parameter K_a = -1.0 is not allowed: it must be a finite number > 0",
        ),
        (
            "zero-k-a",
            Box::new(|c| fmu.set(c, &[vr("K_a")], &[0.0])),
            "parameter K_a = 0.0 is not allowed",
        ),
        (
            "zero-d-a",
            Box::new(|c| fmu.set(c, &[vr("D_a")], &[0.0])),
            "D_a = 0.0 is not allowed: it must be > 0 for EwbRom3",
        ),
        (
            "eta",
            Box::new(|c| fmu.set(c, &[vr("eta")], &[1.5])),
            "eta = 1.5 is not allowed",
        ),
        (
            "set-output",
            Box::new(|c| fmu.set(c, &[vr("F_c")], &[1.0])),
            "cannot set F_c",
        ),
        (
            "actuation",
            Box::new(|c| fmu.set_int(c, &[vr("actuation")], &[3])),
            "actuation = 3 is not allowed: it must be one of 1 (tangential), 2 (optimised)",
        ),
        (
            "n-faces",
            Box::new(|c| fmu.set_int(c, &[vr("n_faces")], &[0])),
            "n_faces = 0 is not allowed",
        ),
    ];
    for (name, call, message) in cases {
        let c = fmu.instantiate(name);
        assert_eq!(call(c), ERROR, "{name}");
        assert!(logged(name, message), "{name}: {:?}", messages(name));
        // Nothing of the refused call was taken.
        assert_eq!(fmu.get(c, &[vr("V_m"), vr("K_a")]).1, [0.0, k_a], "{name}");
        fmu.free(c);
    }
}

#[test]
fn bad_steps_are_refused() {
    let fmu = Fmu::load(ModelId::Rom5);
    for (name, t, h, message) in [
        (
            "h-zero",
            0.0,
            0.0,
            "communicationStepSize = 0.0 is not allowed",
        ),
        (
            "h-negative",
            0.0,
            -1e-3,
            "communicationStepSize = -0.001 is not allowed",
        ),
        ("h-nan", 0.0, f64::NAN, "communicationStepSize = NaN"),
        (
            "t-wrong",
            1e-6,
            1e-3,
            "currentCommunicationPoint = 1e-6 is not this FMU's time 0.0",
        ),
        ("t-nan", f64::NAN, 1e-3, "currentCommunicationPoint = NaN"),
    ] {
        let c = fmu.instantiate(name);
        fmu.initialize(c);
        assert_eq!(fmu.step(c, t, h), ERROR, "{name}");
        assert!(logged(name, message), "{name}: {:?}", messages(name));
        fmu.free(c);
    }
    // The master's time may differ from the FMU's in its last bits.
    let c = fmu.instantiate("t-jitter");
    fmu.initialize(c);
    assert_eq!(fmu.step(c, 0.0, 0.1), OK);
    assert_eq!(fmu.step(c, 0.1 + 2.0 * f64::EPSILON * 0.1, 0.1), OK);
    fmu.free(c);
}

#[test]
fn fixed_parameters_cannot_change_after_initialization() {
    let fmu = Fmu::load(ModelId::Rom2);
    let c = fmu.instantiate("fixed");
    fmu.initialize(c);
    assert_eq!(fmu.set(c, &[vr("K_a")], &[5e8]), ERROR);
    assert!(logged(
        "fixed",
        &format!(
            "cannot set K_a (value reference {}): it is a fixed parameter",
            vr("K_a")
        )
    ));
    fmu.free(c);
}

#[test]
fn self_locking_design_is_a_warning() {
    let fmu = Fmu::load(ModelId::Rom6);
    let c = fmu.instantiate("locking");
    assert_eq!(fmu.set(c, &[vr("mu")], &[0.6]), WARNING);
    assert!(logged("locking", "self-locking"));
    assert_eq!(fmu.setup(c), OK);
    assert_eq!(fmu.one("fmi2EnterInitializationMode", c), OK);
    assert_eq!(fmu.get(c, &[vr("mu")]).1, [0.6]);
    fmu.free(c);
}

#[test]
fn reset_restores_start_values() {
    let fmu = Fmu::load(ModelId::Rom1);
    let c = fmu.instantiate("reset");
    assert_eq!(fmu.set(c, &[vr("K_a"), vr("V_m")], &[5e8, 3.0]), OK);
    fmu.initialize(c);
    fmu.run(c, 10);
    assert_eq!(fmu.one("fmi2Reset", c), OK);
    assert_eq!(fmu.setup(c), OK);
    assert_eq!(fmu.one("fmi2EnterInitializationMode", c), OK);
    assert_eq!(
        fmu.get(c, &[vr("K_a"), vr("V_m"), vr("F_c")]).1,
        [Parameters::default().k_a, 0.0, 0.0]
    );
    fmu.free(c);
}

#[test]
fn logging_honours_set_debug_logging_and_never_formats_messages() {
    let fmu = Fmu::load(ModelId::Rom2);
    let f: DebugLogging = fmu.sym("fmi2SetDebugLogging");
    let name = "logging";
    let c = fmu.instantiate(name);
    // SAFETY: valid arrays.
    unsafe {
        assert_eq!(f(c, 1, 1, [c"logAll".as_ptr()].as_ptr()), OK);
    }
    assert_eq!(fmu.setup(c), OK);
    assert!(logged(name, "fmi2SetupExperiment: startTime = 0"));
    // SAFETY: valid arrays.
    unsafe {
        assert_eq!(f(c, 0, 0, std::ptr::null()), OK);
    }
    let before = messages(name).len();
    assert_eq!(fmu.one("fmi2EnterInitializationMode", c), OK);
    assert_eq!(
        messages(name).len(),
        before,
        "logging off: no debug messages"
    );
    // An unknown category with printf directives: refused, and logged verbatim.
    // SAFETY: valid arrays.
    unsafe {
        assert_eq!(f(c, 1, 1, [c"log%s%n%s".as_ptr()].as_ptr()), ERROR);
    }
    assert!(
        logged(name, "unknown log category \"log%s%n%s\""),
        "{:?}",
        messages(name)
    );
    fmu.free(c);
}

#[test]
fn unsupported_functions_say_so() {
    let fmu = Fmu::load(ModelId::Benchmark);
    let c = fmu.instantiate("cancel");
    fmu.initialize(c);
    assert_eq!(fmu.one("fmi2CancelStep", c), ERROR);
    assert!(logged(
        "cancel",
        "fmi2CancelStep: illegal call in state StepComplete"
    ));
    fmu.free(c);
}

#[test]
fn last_successful_time_is_the_fmu_time() {
    let fmu = Fmu::load(ModelId::Rom5);
    let c = fmu.instantiate("status");
    fmu.initialize(c);
    fmu.run(c, 7);
    let f: RealStatus = fmu.sym("fmi2GetRealStatus");
    let mut t = 0.0;
    // SAFETY: valid pointer.
    assert_eq!(
        unsafe { f(c, fmi2StatusKind_fmi2LastSuccessfulTime, &mut t) },
        OK
    );
    assert_eq!(t, 6.0 * 1e-3 + 1e-3);
    fmu.free(c);
}
