//! The FMI 2.0 C layer on its own, with the mock model of [`crate::test_model`] (FMI 3.0's
//! counterpart: `fmi3/export/tests.rs`).

use super::*;
use crate::test_model::{Panicky, assert_logged, capture_log, messages};
use crate::variables::{BaseType, Value, ValueReference};
use std::ffi::CStr;

const NO_LOGGER: fmi2CallbackFunctions = fmi2CallbackFunctions {
    logger: None,
    allocateMemory: None,
    freeMemory: None,
    stepFinished: None,
    componentEnvironment: std::ptr::null_mut(),
};

/// A Panicky instance named `name` in Instantiated, logging to [`LOGGED`].
///
/// # Safety
/// The caller frees it.
unsafe fn instantiated(name: &std::ffi::CStr) -> fmi2Component {
    capture_log();
    let callbacks = fmi2CallbackFunctions {
        logger: Some(fmi_sys::fmi2::logger::callback_logger_handler),
        ..NO_LOGGER
    };
    // SAFETY: valid strings and callbacks (copied by the FMU).
    let c = unsafe {
        instantiate::<Panicky>(
            name.as_ptr(),
            fmi2Type_fmi2CoSimulation,
            c"{panicky}".as_ptr(),
            std::ptr::null(),
            &callbacks,
            0,
            0,
        )
    };
    assert!(!c.is_null());
    c
}

/// Takes a Panicky instance from Instantiated into Initialization Mode, where parameters
/// can be both set and read.
///
/// # Safety
/// `c` is a live Panicky component in Instantiated.
unsafe fn initialise(c: fmi2Component) {
    // SAFETY: by this function's contract.
    unsafe {
        assert_eq!(
            setup_experiment::<Panicky>(c, 0, 0.0, 0.0, 0, 0.0),
            fmi2Status_fmi2OK
        );
        assert_eq!(enter_initialization_mode::<Panicky>(c), fmi2Status_fmi2OK);
    }
}

/// A Panicky instance named `name` in StepComplete, logging to [`LOGGED`].
///
/// # Safety
/// The caller frees it.
unsafe fn initialised(name: &std::ffi::CStr) -> fmi2Component {
    // SAFETY: a live component from `instantiated`.
    unsafe {
        let c = instantiated(name);
        initialise(c);
        assert_eq!(exit_initialization_mode::<Panicky>(c), fmi2Status_fmi2OK);
        c
    }
}

#[test]
fn undeclared_capabilities_are_refused_and_not_declared() {
    let xml = crate::fmi2::description::model_description(&crate::model::info_of::<Panicky>());
    for flag in [
        "canGetAndSetFMUstate=\"false\"",
        "canSerializeFMUstate=\"false\"",
        "providesDirectionalDerivative=\"false\"",
        "canInterpolateInputs=\"false\"",
        "maxOutputDerivativeOrder=\"0\"",
    ] {
        assert!(xml.contains(flag), "{flag}");
    }
    // SAFETY: valid pointers throughout; the component is freed at the end.
    unsafe {
        type Call = Box<dyn Fn(fmi2Component) -> fmi2Status>;
        let calls: [(&str, Call); 5] = [
            (
                "canGetAndSetFMUstate",
                Box::new(|c| {
                    let mut s: fmi2FMUstate = std::ptr::null_mut();
                    get_fmu_state::<Panicky>(c, &mut s)
                }),
            ),
            (
                "canSerializeFMUstate",
                Box::new(|c| {
                    let mut s: fmi2FMUstate = std::ptr::null_mut();
                    deserialize_fmu_state::<Panicky>(c, [0u8; 4].as_ptr().cast(), 4, &mut s)
                }),
            ),
            (
                "providesDirectionalDerivative",
                Box::new(|c| {
                    let mut out = [0.0];
                    directional_derivative::<Panicky>(
                        c,
                        [1].as_ptr(),
                        1,
                        [0].as_ptr(),
                        1,
                        [1.0].as_ptr(),
                        out.as_mut_ptr(),
                    )
                }),
            ),
            (
                "canInterpolateInputs",
                Box::new(|c| {
                    set_input_derivatives::<Panicky>(
                        c,
                        [0].as_ptr(),
                        1,
                        [1].as_ptr(),
                        [1.0].as_ptr(),
                    )
                }),
            ),
            (
                "maxOutputDerivativeOrder",
                Box::new(|c| {
                    let mut out = [0.0];
                    get_output_derivatives::<Panicky>(
                        c,
                        [1].as_ptr(),
                        1,
                        [1].as_ptr(),
                        out.as_mut_ptr(),
                    )
                }),
            ),
        ];
        for (flag, call) in calls {
            let name = std::ffi::CString::new(format!("capability-{flag}")).unwrap();
            let c = initialised(&name);
            assert_eq!(call(c), fmi2Status_fmi2Error, "{flag}");
            let logged = messages(&name);
            let expected = if flag == "maxOutputDerivativeOrder" {
                "derivative order 1 is not supported".to_string()
            } else {
                format!("not supported by this FMU ({flag} = false)")
            };
            assert!(
                logged.iter().any(|m| m.contains(&expected)),
                "{flag}: {logged:?}"
            );
            free_instance::<Panicky>(c);
        }
    }
}

#[test]
fn log_categories_are_the_descriptions() {
    // SAFETY: valid pointers; the component is freed at the end.
    unsafe {
        let c = initialised(c"categories");
        let categories = [c"logAll".as_ptr()];
        // The mock declares none: logAll is unknown to it.
        assert_eq!(
            set_debug_logging::<Panicky>(c, 1, 1, categories.as_ptr()),
            fmi2Status_fmi2Error
        );
        assert_logged(c"categories", "unknown log category \"logAll\"");
        free_instance::<Panicky>(c);
    }
}

/// A model's Discard of a step is fmi2Discard, and the instance is in StepFailed: it answers
/// getters and fmi2GetStatus, refuses a further step and may terminate.
#[test]
fn a_discarded_step_is_fmi2discard_and_step_failed() {
    // SAFETY: valid pointers; the component is used until it is freed.
    unsafe {
        let c = initialised(c"discards");
        let set_u = |u: f64| {
            set_values::<Panicky, f64>(
                c,
                Call::SetValues(BaseType::Real),
                BaseType::Real,
                [0].as_ptr(),
                1,
                [u].as_ptr(),
                Value::Real,
            )
        };
        assert_eq!(set_u(7.0), fmi2Status_fmi2OK);
        assert_eq!(do_step::<Panicky>(c, 0.0, 0.1, 1), fmi2Status_fmi2Discard);
        assert!(
            messages(c"discards")
                .iter()
                .any(|m| m == "fmi2DoStep: u = 7 needs a shorter step")
        );
        let component = &*(c as *const Component<Panicky>);
        assert_eq!(
            component.instance.state(),
            crate::instance::State::StepFailed
        );
        let mut y = f64::NAN;
        assert_eq!(
            get_reals::<Panicky>(c, [1].as_ptr(), 1, &mut y),
            fmi2Status_fmi2OK
        );
        assert_eq!(y, 7.0);
        assert_eq!(do_step::<Panicky>(c, 0.0, 0.1, 1), fmi2Status_fmi2Error);
        free_instance::<Panicky>(c);
    }
}

#[test]
fn a_panic_is_answered_with_fatal_and_freezes_the_instance() {
    // SAFETY: valid pointers; the component is used until it is freed.
    unsafe {
        let c = initialised(c"panics");
        assert_eq!(
            set_values::<Panicky, f64>(
                c,
                Call::SetValues(BaseType::Real),
                BaseType::Real,
                [0].as_ptr(),
                1,
                [13.0].as_ptr(),
                Value::Real
            ),
            fmi2Status_fmi2OK
        );
        assert_eq!(do_step::<Panicky>(c, 0.0, 0.1, 1), fmi2Status_fmi2Fatal);
        assert_logged(c"panics", "internal error: unlucky input");
        let component = &*(c as *const Component<Panicky>);
        assert_eq!(component.instance.state(), crate::instance::State::Fatal);
        // After fmi2Fatal only fmi2FreeInstance is allowed.
        assert_eq!(reset::<Panicky>(c), fmi2Status_fmi2Error);
        free_instance::<Panicky>(c);
    }
}

#[test]
fn boolean_and_string_variables_are_described_with_their_start_values() {
    let xml = crate::fmi2::description::model_description(&crate::model::info_of::<Panicky>());
    assert!(xml.contains("<Boolean start=\"true\"/>"), "{xml}");
    assert!(xml.contains("<String start=\"lamp\"/>"), "{xml}");
}

/// The value reference of a variable of the mock, by name.
fn vr(name: &str) -> u32 {
    Panicky::info().value_reference(name).unwrap().0
}

/// fmi2GetBoolean of the variable `name`: the status and the value.
///
/// # Safety
/// `c` is a live Panicky component.
unsafe fn get_boolean(c: fmi2Component, name: &str) -> (fmi2Status, fmi2Boolean) {
    let mut flag: fmi2Boolean = 7;
    // SAFETY: valid arrays of one element each.
    let status = unsafe {
        get_values::<Panicky, fmi2Boolean>(
            c,
            Call::GetValues(BaseType::Boolean),
            BaseType::Boolean,
            &vr(name),
            1,
            &mut flag,
            |v| fmi2Boolean::from(v == Value::Boolean(true)),
        )
    };
    (status, flag)
}

/// fmi2GetBoolean and fmi2GetString of the variables `enabled` and `label`.
///
/// # Safety
/// `c` is a live Panicky component.
unsafe fn read_flag_and_label(c: fmi2Component) -> (fmi2Boolean, String) {
    let mut text: fmi2String = std::ptr::null();
    // SAFETY: valid arrays of one element each.
    unsafe {
        let (got, flag) = get_boolean(c, "enabled");
        assert_eq!(got, fmi2Status_fmi2OK);
        assert_eq!(
            get_strings::<Panicky>(c, &vr("label"), 1, &mut text),
            fmi2Status_fmi2OK
        );
        assert!(!text.is_null());
        (flag, CStr::from_ptr(text).to_str().unwrap().to_string())
    }
}

#[test]
fn boolean_and_string_values_round_trip_and_a_refused_set_changes_nothing() {
    // SAFETY: valid pointers; the component is freed at the end.
    unsafe {
        let c = instantiated(c"typed");
        initialise(c);
        assert_eq!(read_flag_and_label(c), (1, "lamp".to_string()));
        let set_flag = |c, b: fmi2Boolean| {
            set_values::<Panicky, fmi2Boolean>(
                c,
                Call::SetValues(BaseType::Boolean),
                BaseType::Boolean,
                &vr("enabled"),
                1,
                &b,
                |b| Value::Boolean(b != 0),
            )
        };
        // Any non-zero fmi2Boolean is true.
        assert_eq!(set_flag(c, 0), fmi2Status_fmi2OK);
        assert_eq!(read_flag_and_label(c).0, 0);
        assert_eq!(set_flag(c, 42), fmi2Status_fmi2OK);
        assert_eq!(read_flag_and_label(c).0, 1);
        let names = [c"desk lamp".as_ptr()];
        assert_eq!(
            set_strings::<Panicky>(c, &vr("label"), 1, names.as_ptr()),
            fmi2Status_fmi2OK
        );
        assert_eq!(read_flag_and_label(c).1, "desk lamp");
        // The model refuses an empty label: nothing changes and the message says why.
        let empty = [c"".as_ptr()];
        assert_eq!(
            set_strings::<Panicky>(c, &vr("label"), 1, empty.as_ptr()),
            fmi2Status_fmi2Error
        );
        assert_logged(c"typed", "fmi2SetString: label = \"\" is not allowed");
        // The Get functions still answer in the Error state.
        assert_eq!(read_flag_and_label(c), (1, "desk lamp".to_string()));
        assert_eq!(reset::<Panicky>(c), fmi2Status_fmi2OK);
        initialise(c);
        assert_eq!(read_flag_and_label(c), (1, "lamp".to_string()));
        free_instance::<Panicky>(c);
    }
}

#[test]
fn typed_calls_refuse_other_types_and_null_strings() {
    // SAFETY: valid pointers except the NULL string under test; freed at the end.
    unsafe {
        let c = instantiated(c"types");
        initialise(c);
        // label is a String, not a Boolean.
        assert_eq!(get_boolean(c, "label").0, fmi2Status_fmi2Error);
        assert_eq!(reset::<Panicky>(c), fmi2Status_fmi2OK);
        initialise(c);
        let null = [std::ptr::null()];
        assert_eq!(
            set_strings::<Panicky>(c, &vr("label"), 1, null.as_ptr()),
            fmi2Status_fmi2Error
        );
        let logged = messages(c"types");
        for expected in [
            "fmi2GetBoolean: value reference 3 (label) is of type String, not Boolean",
            "fmi2SetString: value[0] is NULL",
        ] {
            assert!(logged.iter().any(|m| m.contains(expected)), "{logged:?}");
        }
        assert_eq!(reset::<Panicky>(c), fmi2Status_fmi2OK);
        initialise(c);
        assert_eq!(read_flag_and_label(c), (1, "lamp".to_string()));
        free_instance::<Panicky>(c);
    }
}

#[test]
fn handles_name_the_variable_and_its_type() {
    let info = Panicky::info();
    assert_eq!(
        info.real("u").map(crate::values::RealVariable::vr),
        Ok(ValueReference(0))
    );
    assert_eq!(
        info.boolean("label"),
        Err("Panicky variable label is of type String, not Boolean".into())
    );
    assert_eq!(
        info.real("nope"),
        Err("Panicky has no variable \"nope\"".into())
    );
}
