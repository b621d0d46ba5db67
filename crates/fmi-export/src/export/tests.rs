//! The C layer on its own, with a small mock model that declares no optional capability
//! and no log category, and panics when asked to step with the input 13.

use super::*;
use crate::variables::{Capabilities, Causality, FmuInfo, Kind, Variability, Variable};

/// A slave that panics when asked to step with the input 13.
#[derive(Clone)]
struct Panicky;

impl Slave for Panicky {
    fn info() -> FmuInfo {
        let var = |name, causality, start| Variable {
            name,
            description: String::new(),
            causality,
            variability: Variability::Continuous,
            kind: Kind::Real {
                unit: "1",
                display_unit: None,
                min: None,
                max: None,
            },
            start,
            derivative: None,
        };
        FmuInfo {
            model_identifier: "Panicky",
            model_name: "Panicky".into(),
            description: String::new(),
            version: "0",
            guid: "{panicky}".into(),
            capabilities: Capabilities {
                can_get_and_set_fmu_state: false,
                can_serialize_fmu_state: false,
                provides_directional_derivative: false,
                can_interpolate_inputs: false,
                max_output_derivative_order: 0,
                can_handle_variable_communication_step_size: true,
            },
            generation_tool: "test".into(),
            state_magic: *b"PANICKY\0",
            variables: vec![
                var("u", Causality::Input, Some(0.0)),
                var("y", Causality::Output, None),
            ],
            units: vec![],
            enumerations: vec![],
            log_categories: vec![],
            default_experiment: (0.0, 1.0, 0.1),
            output_dependencies: vec![],
            initial_dependencies: vec![],
            states: vec![],
            derivative_dependencies: vec![],
        }
    }
    fn check(_: &[f64]) -> Result<Vec<String>, String> {
        Ok(vec![])
    }
    fn new(_: &[f64]) -> Result<Self, String> {
        Ok(Panicky)
    }
    fn do_step(&mut self, values: &[f64], _: &[f64], _: f64) -> Result<(), String> {
        assert!(values[0] != 13.0, "unlucky input");
        Ok(())
    }
    fn output_derivative(&self, _: usize, _: &[f64], _: &[f64]) -> f64 {
        0.0
    }
    fn partial_derivative(&self, _: usize, _: usize, _: &[f64]) -> f64 {
        1.0
    }
    fn retune(&mut self, _: &[f64]) -> Result<(), String> {
        Ok(())
    }
    fn continuous(&self, _: usize, values: &[f64]) -> f64 {
        values[0]
    }
    fn continuous_partial(&self, _: usize, _: usize) -> f64 {
        1.0
    }
    fn save(&self) -> Vec<f64> {
        vec![]
    }
    fn restore(_: &[f64], _: &[f64]) -> Result<Self, String> {
        Ok(Panicky)
    }
    fn output(&self, _: usize, values: &[f64]) -> f64 {
        values[0]
    }
}

const NO_LOGGER: fmi2CallbackFunctions = fmi2CallbackFunctions {
    logger: None,
    allocateMemory: None,
    freeMemory: None,
    stepFinished: None,
    componentEnvironment: std::ptr::null_mut(),
};

/// What the instances logged, by instance name: fmi-sys's C logger formats each message and
/// passes it to the `log` crate with the instance name as its target.
static LOGGED: std::sync::Mutex<Vec<(String, String)>> = std::sync::Mutex::new(Vec::new());

struct Capture;
impl log::Log for Capture {
    fn enabled(&self, _: &log::Metadata) -> bool {
        true
    }
    fn log(&self, r: &log::Record) {
        let entry = (r.target().to_string(), r.args().to_string());
        LOGGED.lock().unwrap().push(entry);
    }
    fn flush(&self) {}
}

/// A Panicky instance named `name` in StepComplete, logging to [`LOGGED`].
///
/// # Safety
/// The caller frees it.
unsafe fn initialised(name: &std::ffi::CStr) -> fmi2Component {
    static INIT: std::sync::Once = std::sync::Once::new();
    INIT.call_once(|| {
        log::set_logger(&Capture).unwrap();
        log::set_max_level(log::LevelFilter::Trace);
    });
    let callbacks = fmi2CallbackFunctions {
        logger: Some(fmi_sys::fmi2::logger::callback_logger_handler),
        ..NO_LOGGER
    };
    // SAFETY: valid strings and callbacks (copied by the FMU).
    unsafe {
        let c = instantiate::<Panicky>(
            name.as_ptr(),
            fmi2Type_fmi2CoSimulation,
            c"{panicky}".as_ptr(),
            std::ptr::null(),
            &callbacks,
            0,
            0,
        );
        assert!(!c.is_null());
        assert_eq!(
            setup_experiment::<Panicky>(c, 0, 0.0, 0.0, 0, 0.0),
            fmi2Status_fmi2OK
        );
        assert_eq!(enter_initialization_mode::<Panicky>(c), fmi2Status_fmi2OK);
        assert_eq!(exit_initialization_mode::<Panicky>(c), fmi2Status_fmi2OK);
        c
    }
}

/// The messages logged so far by instances named `name`.
fn messages(name: &std::ffi::CStr) -> Vec<String> {
    let name = name.to_str().unwrap();
    LOGGED
        .lock()
        .unwrap()
        .iter()
        .filter(|(n, _)| n == name)
        .map(|(_, m)| m.clone())
        .collect()
}

#[test]
fn undeclared_capabilities_are_refused_and_not_declared() {
    let xml = crate::description::model_description(&Panicky::info());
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
        assert!(
            messages(c"categories")
                .iter()
                .any(|m| m.contains("unknown log category \"logAll\""))
        );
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
                Call::SetValues("fmi2SetReal"),
                BaseType::Real,
                [0].as_ptr(),
                1,
                [13.0].as_ptr(),
                |v| v
            ),
            fmi2Status_fmi2OK
        );
        assert_eq!(do_step::<Panicky>(c, 0.0, 0.1, 1), fmi2Status_fmi2Fatal);
        assert!(
            messages(c"panics")
                .iter()
                .any(|m| m.contains("internal error: unlucky input"))
        );
        let component = &*(c as *const Component<Panicky>);
        assert_eq!(component.instance.state(), crate::instance::State::Fatal);
        // After fmi2Fatal only fmi2FreeInstance is allowed.
        assert_eq!(reset::<Panicky>(c), fmi2Status_fmi2Error);
        free_instance::<Panicky>(c);
    }
}
