//! The Dahlquist test equation x' = -k x, x(0) = 1: the Reference-FMUs' `Dahlquist`.

use super::{facts, real, saved_value, time};
use crate::model::{Model, ModelExchange, ModelExchangeCalls, ModelResult};
use crate::state::Interface;
use crate::values::{InputRates, RealVariable, Values};
use crate::variables::{FmuInfo, Unit, Value, ValueReference, Variable};

/// x' = -k x. Co-Simulation steps it exactly: x(t) = x(t_0) e^(-k (t - t_0)) from the start
/// t_0, so that no rounding adds up over the steps; Model Exchange gives x' to the
/// importer's integrator.
#[derive(Clone, Debug)]
pub struct Dahlquist {
    x: RealVariable,
    k: RealVariable,
    /// The start: x(t_0) = x_0.
    t_0: f64,
    x_0: f64,
    /// The end of the last step.
    now: f64,
}

impl Dahlquist {
    fn state_at(&self, k: f64, t: f64) -> f64 {
        self.x_0 * (-k * (t - self.t_0)).exp()
    }
}

impl Model for Dahlquist {
    const MODEL_EXCHANGE: Option<ModelExchangeCalls<Self>> = Some(ModelExchangeCalls::of());

    fn info() -> FmuInfo {
        let x = ValueReference(1);
        facts(
            "Dahlquist",
            *b"DAHLQST\0",
            "This model implements the Dahlquist test equation",
        )
        .variables(vec![
            time(),
            Variable::state("x", real("1"), 1.0).described("the only state"),
            Variable::derivative_of("der(x)", real("1"), x),
            Variable::parameter("k", real("1"), Value::Real(1.0)),
        ])
        .units(vec![
            Unit {
                name: "1",
                base: [0; 8],
                display: vec![],
            },
            Unit {
                name: "s",
                base: [0, 0, 1, 0, 0, 0, 0, 0],
                display: vec![],
            },
        ])
        .default_experiment(0.0, 10.0, 0.1)
        .states(vec![x])
        .output_dependencies(vec![(x, vec![])])
        .derivative_dependencies(vec![(ValueReference(2), vec![x])])
        .initial_dependencies(vec![(ValueReference(2), Some(vec![x, ValueReference(3)]))])
        .build()
    }

    fn check(info: &FmuInfo, values: &Values) -> ModelResult<Vec<String>> {
        for name in ["x", "k"] {
            let v = values.real(info.real(name)?);
            if !v.is_finite() {
                return Err(format!("{name} = {v} is not allowed: it must be finite").into());
            }
        }
        Ok(vec![])
    }

    fn new(info: &FmuInfo, values: &Values) -> ModelResult<Self> {
        let x = info.real("x")?;
        Ok(Dahlquist {
            x,
            k: info.real("k")?,
            t_0: 0.0,
            x_0: values.real(x),
            now: 0.0,
        })
    }

    fn start(&mut self, _: &Values, time: f64) -> ModelResult<()> {
        self.t_0 = time;
        self.now = time;
        Ok(())
    }

    fn do_step(&mut self, _: &Values, _: &InputRates, t: f64, h: f64) -> ModelResult<()> {
        self.now = t + h;
        Ok(())
    }

    fn output(&self, vr: ValueReference, values: &Values) -> f64 {
        let k = values.real(self.k);
        match vr.0 {
            1 => self.state_at(k, self.now),
            _ => -k * self.state_at(k, self.now),
        }
    }

    fn output_derivative(&self, vr: ValueReference, values: &Values, _: &InputRates) -> f64 {
        let k = values.real(self.k);
        match vr.0 {
            1 => -k * self.state_at(k, self.now),
            _ => f64::NAN,
        }
    }

    fn save(&self) -> Vec<f64> {
        vec![self.t_0, self.x_0, self.now]
    }

    fn restore(
        info: &FmuInfo,
        values: &Values,
        saved: &[f64],
        _: Interface,
        _: f64,
    ) -> ModelResult<Self> {
        let mut model = Self::new(info, values)?;
        model.t_0 = saved_value(saved, 0, "start time")?;
        model.x_0 = saved_value(saved, 1, "start value x_0")?;
        model.now = saved_value(saved, 2, "time")?;
        Ok(model)
    }

    fn initial_values(&self, _: &Values) -> Vec<(ValueReference, Value)> {
        vec![(self.x.vr(), Value::Real(self.x_0))]
    }
}

impl ModelExchange for Dahlquist {
    fn continuous(&self, vr: ValueReference, values: &Values) -> f64 {
        let x = values.real(self.x);
        match vr.0 {
            1 => x,
            _ => -values.real(self.k) * x,
        }
    }

    fn continuous_partial(
        &self,
        unknown: ValueReference,
        _: ValueReference,
        values: &Values,
    ) -> f64 {
        match unknown.0 {
            1 => 1.0,
            _ => -values.real(self.k),
        }
    }
}
