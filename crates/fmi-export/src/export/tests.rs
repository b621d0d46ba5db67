//! The C layer with a model that panics: a panic is answered with fmi2Fatal.

use super::*;
use crate::variables::{Causality, FmuInfo, Kind, Variability, Variable};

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

#[test]
fn a_panic_is_answered_with_fatal_and_freezes_the_instance() {
    let callbacks = fmi2CallbackFunctions {
        logger: None,
        allocateMemory: None,
        freeMemory: None,
        stepFinished: None,
        componentEnvironment: std::ptr::null_mut(),
    };
    // SAFETY: valid strings and callbacks; the component is used until it is freed.
    unsafe {
        let c = instantiate::<Panicky>(
            c"p".as_ptr(),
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
        let component = &*(c as *const Component<Panicky>);
        assert_eq!(
            component.instance.state(),
            super::super::instance::State::Fatal
        );
        // After fmi2Fatal only fmi2FreeInstance is allowed.
        assert_eq!(reset::<Panicky>(c), fmi2Status_fmi2Error);
        free_instance::<Panicky>(c);
    }
}
