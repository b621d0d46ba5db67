//! The mock model the layer's own tests of both FMI versions share: it declares no optional
//! capability and no log category, has a variable of each base type, discards a step with the
//! input 7 and panics when asked to step with the input 13.

use crate::model::{Model, ModelError, ModelExchange, ModelExchangeCalls, ModelResult};
use crate::values::{BooleanVariable, InputRates, RealVariable, StringVariable, Values};
use crate::variables::{Capabilities, FmuInfo, Kind, Value, ValueReference, Variable};

/// A model that panics when asked to step with the input 13. Its output is the input while
/// `enabled`, else 0; its `label` must not be empty.
#[derive(Clone)]
pub(crate) struct Panicky {
    u: RealVariable,
    enabled: BooleanVariable,
}

fn label(info: &FmuInfo) -> ModelResult<StringVariable> {
    info.string("label")
}

impl Model for Panicky {
    const MODEL_EXCHANGE: Option<ModelExchangeCalls<Self>> = Some(ModelExchangeCalls::of());
    fn info() -> FmuInfo {
        let real = Kind::Real {
            unit: "1",
            display_unit: None,
            min: None,
            max: None,
        };
        FmuInfo::builder("Panicky", "0", *b"PANICKY\0")
            .guid("{panicky}")
            .capabilities(Capabilities {
                can_handle_variable_communication_step_size: true,
                ..Capabilities::default()
            })
            .generation_tool("test")
            .variables(vec![
                Variable::input("u", real, Value::Real(0.0)),
                Variable::output("y", real),
                Variable::parameter("enabled", Kind::Boolean, Value::Boolean(true)),
                Variable::parameter("label", Kind::String, Value::String("lamp".into())),
            ])
            .default_experiment(0.0, 1.0, 0.1)
            .build()
    }
    fn check(info: &FmuInfo, values: &Values) -> ModelResult<Vec<String>> {
        match values.string(label(info)?) {
            "" => Err("label = \"\" is not allowed: it must not be empty".into()),
            _ => Ok(vec![]),
        }
    }
    fn new(info: &FmuInfo, _: &Values) -> ModelResult<Self> {
        Ok(Panicky {
            u: info.real("u")?,
            enabled: info.boolean("enabled")?,
        })
    }
    fn do_step(&mut self, values: &Values, _: &InputRates, _: f64, _: f64) -> ModelResult<()> {
        assert!(values.real(self.u) != 13.0, "unlucky input");
        if values.real(self.u) == 7.0 {
            return Err(ModelError::Discard(
                "u = 7 needs a shorter step".to_string(),
            ));
        }
        Ok(())
    }
    fn output_derivative(&self, _: ValueReference, _: &Values, _: &InputRates) -> f64 {
        0.0
    }
    fn partial_derivative(&self, _: ValueReference, _: ValueReference, _: &Values) -> f64 {
        1.0
    }
    fn retune(&mut self, _: &FmuInfo, _: &Values) -> ModelResult<()> {
        Ok(())
    }
    fn save(&self) -> Vec<f64> {
        vec![]
    }
    fn restore(
        info: &FmuInfo,
        values: &Values,
        _: &[f64],
        _: crate::state::Interface,
        _: f64,
    ) -> ModelResult<Self> {
        Self::new(info, values)
    }
    fn output(&self, _: ValueReference, values: &Values) -> f64 {
        if values.boolean(self.enabled) {
            values.real(self.u)
        } else {
            0.0
        }
    }
}

impl ModelExchange for Panicky {
    fn continuous(&self, vr: ValueReference, values: &Values) -> f64 {
        self.output(vr, values)
    }
    fn continuous_partial(&self, _: ValueReference, _: ValueReference, _: &Values) -> f64 {
        1.0
    }
}

/// What the instances logged, by instance name: fmi-sys's C logger formats each message and
/// passes it to the `log` crate with the instance name as its target.
pub(crate) static LOGGED: std::sync::Mutex<Vec<(String, String)>> =
    std::sync::Mutex::new(Vec::new());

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

/// Sends the `log` crate's records (fmi-sys's C logger of FMI 2.0, and FMI 3.0's logger of
/// these tests) to [`LOGGED`].
pub(crate) fn capture_log() {
    static INIT: std::sync::Once = std::sync::Once::new();
    INIT.call_once(|| {
        log::set_logger(&Capture).unwrap();
        log::set_max_level(log::LevelFilter::Trace);
    });
}

/// The messages logged so far by instances named `name`.
pub(crate) fn messages(name: &std::ffi::CStr) -> Vec<String> {
    let name = name.to_str().unwrap();
    LOGGED
        .lock()
        .unwrap()
        .iter()
        .filter(|(n, _)| n == name)
        .map(|(_, m)| m.clone())
        .collect()
}

/// Asserts that an instance named `name` logged a message containing `text`.
pub(crate) fn assert_logged(name: &std::ffi::CStr, text: &str) {
    let logged = messages(name);
    assert!(
        logged.iter().any(|m| m.contains(text)),
        "{name:?} did not log {text:?}: {logged:?}"
    );
}
