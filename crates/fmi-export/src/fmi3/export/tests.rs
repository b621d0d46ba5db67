//! The FMI 3.0 C layer on its own, with the mock model of [`crate::test_model`]: what the FMI
//! 2.0 layer's tests (`fmi2/export/tests.rs`) show, through FMI 3.0's functions.

use super::*;
use crate::fmi3::export::access::Scalar;
use crate::test_model::{Panicky, assert_logged, capture_log, messages};
use crate::variables::Value;
use std::ffi::CStr;

/// FMI 3.0's logger for these tests: the instance environment is the instance's name, under
/// which the message is recorded.
unsafe extern "C" fn record(
    environment: *mut c_void,
    _status: fmi3Status,
    category: *const c_char,
    message: *const c_char,
) {
    // SAFETY: the environment is a NUL-terminated name the test passed; the FMU passes
    // NUL-terminated strings that live during the call.
    let (name, category, message) = unsafe {
        (
            CStr::from_ptr(environment.cast::<c_char>()).to_string_lossy(),
            CStr::from_ptr(category).to_string_lossy(),
            CStr::from_ptr(message).to_string_lossy(),
        )
    };
    log::info!(target: &name, "[{category}] {message}");
}

/// A Panicky Co-Simulation instance named `name`, in Initialization Mode (where parameters
/// can be both set and read).
///
/// # Safety
/// The caller frees it; `name` outlives it.
unsafe fn initialising(name: &'static CStr) -> Handle {
    capture_log();
    // SAFETY: valid strings; the logger and its environment live as long as the instance.
    unsafe {
        let c = instantiate::<Panicky>(
            name.as_ptr(),
            c"{panicky}".as_ptr(),
            Interface::CoSimulation,
            EventUse::default(),
            false,
            name.as_ptr().cast_mut().cast(),
            Some(record),
        );
        assert!(!c.is_null());
        assert_eq!(
            enter_initialization_mode::<Panicky>(c, 0.0, false, 0.0),
            fmi3Status_fmi3OK
        );
        c
    }
}

/// A Panicky Co-Simulation instance named `name`, in Step Mode.
///
/// # Safety
/// The caller frees it; `name` outlives it.
unsafe fn stepping(name: &'static CStr) -> Handle {
    // SAFETY: by this function's contract.
    unsafe {
        let c = initialising(name);
        assert_eq!(
            simple::<Panicky>(
                c,
                Call::ExitInitializationMode,
                Instance::exit_initialization_mode
            ),
            fmi3Status_fmi3OK
        );
        c
    }
}

/// fmi3DoStep of 0.1 s from `t`: the status.
///
/// # Safety
/// `c` is a live Panicky instance.
unsafe fn step(c: Handle, t: f64) -> fmi3Status {
    let (mut event, mut terminate, mut early, mut last) = (false, false, false, 0.0);
    // SAFETY: four valid output pointers.
    unsafe { do_step::<Panicky>(c, t, 0.1, &mut event, &mut terminate, &mut early, &mut last) }
}

/// fmi3SetFloat64 of the input u.
///
/// # Safety
/// `c` is a live Panicky instance.
unsafe fn set_u(c: Handle, u: f64) -> fmi3Status {
    // SAFETY: arrays of one.
    unsafe { set_float64::<Panicky>(c, [0].as_ptr(), 1, [u].as_ptr(), 1) }
}

#[test]
fn undeclared_capabilities_are_refused_and_not_declared() {
    let xml = crate::fmi3::description::model_description(&crate::model::info_of::<Panicky>());
    for flag in [
        "canGetAndSetFMUState=\"false\"",
        "canSerializeFMUState=\"false\"",
        "providesDirectionalDerivatives=\"false\"",
    ] {
        assert!(xml.contains(flag), "{flag}: {xml}");
    }
    // SAFETY: valid pointers throughout; each instance is freed.
    unsafe {
        let c = stepping(c"fmi3-capabilities");
        let mut state: fmi3FMUState = std::ptr::null_mut();
        assert_eq!(
            get_fmu_state::<Panicky>(c, &mut state),
            fmi3Status_fmi3Error
        );
        let mut out = [0.0];
        let derivative = crate::fmi3::export::derivative::<Panicky>(
            c,
            false,
            [1].as_ptr(),
            1,
            [0].as_ptr(),
            1,
            [1.0].as_ptr(),
            1,
            out.as_mut_ptr(),
            1,
        );
        assert_eq!(derivative, fmi3Status_fmi3Error);
        let logged = messages(c"fmi3-capabilities");
        for flag in ["canGetAndSetFMUState", "providesDirectionalDerivatives"] {
            assert!(
                logged
                    .iter()
                    .any(|m| m.contains(&format!("({flag} = false)"))),
                "{flag}: {logged:?}"
            );
        }
        free_instance::<Panicky>(c);
    }
}

#[test]
fn log_categories_are_the_descriptions() {
    // SAFETY: valid pointers; the instance is freed at the end.
    unsafe {
        let c = stepping(c"fmi3-categories");
        let categories = [c"logAll".as_ptr()];
        assert_eq!(
            set_debug_logging::<Panicky>(c, true, 1, categories.as_ptr()),
            fmi3Status_fmi3Error
        );
        assert_logged(c"fmi3-categories", "unknown log category \"logAll\"");
        free_instance::<Panicky>(c);
    }
}

#[test]
fn a_discarded_step_is_fmi3discard_and_keeps_the_values() {
    // SAFETY: valid pointers; the instance is used until it is freed.
    unsafe {
        let c = stepping(c"fmi3-discards");
        assert_eq!(set_u(c, 7.0), fmi3Status_fmi3OK);
        assert_eq!(step(c, 0.0), fmi3Status_fmi3Discard);
        assert_logged(c"fmi3-discards", "fmi3DoStep: u = 7 needs a shorter step");
        let mut y = f64::NAN;
        assert_eq!(
            get_float64::<Panicky>(c, [1].as_ptr(), 1, &mut y, 1),
            fmi3Status_fmi3OK
        );
        assert_eq!(y, 7.0);
        free_instance::<Panicky>(c);
    }
}

#[test]
fn a_panic_is_answered_with_fatal_and_freezes_the_instance() {
    // SAFETY: valid pointers; the instance is used until it is freed.
    unsafe {
        let c = stepping(c"fmi3-panics");
        assert_eq!(set_u(c, 13.0), fmi3Status_fmi3OK);
        assert_eq!(step(c, 0.0), fmi3Status_fmi3Fatal);
        assert_logged(c"fmi3-panics", "internal error: unlucky input");
        // After fmi3Fatal only fmi3FreeInstance is allowed.
        assert_eq!(
            simple::<Panicky>(c, Call::Reset, Instance::reset),
            fmi3Status_fmi3Error
        );
        assert_eq!(step(c, 0.0), fmi3Status_fmi3Error);
        free_instance::<Panicky>(c);
    }
}

#[test]
fn booleans_round_trip_and_any_nonzero_byte_is_true() {
    let enabled = Panicky::info().value_reference("enabled").unwrap().0;
    // SAFETY: valid pointers; arrays of one; the instance is freed at the end.
    unsafe {
        let c = initialising(c"fmi3-booleans");
        let get = |c| {
            let mut v = true;
            let s = get_scalars::<Panicky, bool>(c, Scalar::Boolean, &enabled, 1, &mut v, 1, |v| {
                v == Value::Boolean(true)
            });
            (s, v)
        };
        // The stubs read fmi3SetBoolean's array as bytes: 2 is true, as C's non-zero is.
        for (byte, expected) in [(0u8, false), (2, true), (1, true)] {
            let s = set_scalars::<Panicky, u8>(c, Scalar::Boolean, &enabled, 1, &byte, 1, |b| {
                Ok(Value::Boolean(b != 0))
            });
            assert_eq!(s, fmi3Status_fmi3OK);
            assert_eq!(get(c), (fmi3Status_fmi3OK, expected), "byte {byte}");
        }
        free_instance::<Panicky>(c);
    }
}
