//! The Model Exchange calls of an instance: time, the continuous states, their derivatives
//! and the directional derivatives of A, B, C, D.

use super::{Instance, Model};
use crate::fault::{Fault, Outcome};
use crate::model::ModelExchangeCalls;
use crate::state::{Call, State, Status};
use crate::time::{ME_STOP_MARGIN, StopTime, time_tolerance};
use crate::variables::{Causality, Value, ValueReference};

impl<S: Model> Instance<S> {
    /// fmi2SetTime.
    pub fn set_time(&mut self, t: f64) -> Outcome {
        if !t.is_finite() {
            return Err(Fault::Error(format!("time = {t:?} is not finite")));
        }
        if let Some(StopTime { stop, .. }) = self.stop_time
            && t > self.stop_limit(0.0)
        {
            let margin = ME_STOP_MARGIN * 100.0;
            return Err(Fault::Error(format!(
                "time = {t:?} s is past stopTime = {stop:?} s ({}), beyond the {margin} % of the \
                 experiment an integrator may step past it",
                self.function(Call::SetupExperiment)
            )));
        }
        let last = self.event_time;
        if t < last - time_tolerance(last, 0.0) {
            return Err(Fault::Error(format!(
                "time = {t:?} s is before the last event or the start, at {last:?} s: an \
                 integrator's time never goes back past an event (an FMU state can take the \
                 instance back)"
            )));
        }
        self.time = t;
        Ok(Status::Ok)
    }

    /// The model's Model Exchange calls: a Model Exchange instance exists only of a model that
    /// has them (its instantiation refuses the others), so this refusal is a second line.
    pub(super) fn exchange(&self) -> Result<ModelExchangeCalls<S>, Fault> {
        S::MODEL_EXCHANGE.ok_or_else(|| {
            Fault::Error(format!(
                "{} offers Co-Simulation only",
                self.info.model_identifier
            ))
        })
    }

    /// Checks the length of a state vector argument.
    fn expect_states(&self, n: usize) -> Outcome {
        let nx = self.info.states.len();
        if n != nx {
            return Err(Fault::Error(format!(
                "nx = {n}: this model has {nx} continuous states"
            )));
        }
        Ok(Status::Ok)
    }

    /// fmi2SetContinuousStates: all or nothing.
    pub fn set_continuous_states(&mut self, x: &[f64]) -> Outcome {
        self.expect_states(x.len())?;
        if let Some(k) = x.iter().position(|v| !v.is_finite()) {
            let name = self.info.variables[self.info.states[k].index()].name;
            return Err(Fault::Error(format!(
                "x[{k}] ({name}) = {} is not allowed: it must be finite",
                x[k]
            )));
        }
        for (&vr, &v) in self.info.states.iter().zip(x) {
            self.values.set(vr, Value::Real(v));
        }
        Ok(Status::Ok)
    }

    /// fmi2GetContinuousStates.
    pub fn get_continuous_states(&mut self, out: &mut [f64]) -> Outcome {
        self.expect_states(out.len())?;
        for (o, &vr) in out.iter_mut().zip(&self.info.states) {
            *o = self.values.real_at(vr).unwrap_or(f64::NAN);
        }
        Ok(Status::Ok)
    }

    /// fmi2GetDerivatives.
    pub fn get_derivatives(&mut self, out: &mut [f64]) -> Outcome {
        self.expect_states(out.len())?;
        let calls = self.exchange()?;
        self.model()?;
        if let Some(model) = &self.model {
            for (o, &vr) in out.iter_mut().zip(&self.derivative_vrs) {
                *o = (calls.continuous)(model, vr, &self.values);
            }
        }
        self.all_finite(&self.derivative_vrs, out, "")
    }

    /// fmi2GetNominalsOfContinuousStates: the states' declared nominals where the version's
    /// description declares them (FMI 3.0), 1 otherwise.
    pub fn get_nominals(&mut self, out: &mut [f64]) -> Outcome {
        self.expect_states(out.len())?;
        let declared = self.standard.nominals;
        for (o, &vr) in out.iter_mut().zip(&self.info.states) {
            let nominal = self.info.variables[vr.index()].nominal;
            *o = nominal.filter(|_| declared).unwrap_or(1.0);
        }
        Ok(Status::Ok)
    }

    /// fmi2GetEventIndicators.
    pub fn get_event_indicators(&mut self, out: &mut [f64]) -> Outcome {
        let ni = self.info.event_indicators;
        if out.len() != ni {
            return Err(Fault::Error(format!(
                "ni = {}: this model has {ni} event indicators",
                out.len()
            )));
        }
        if ni == 0 {
            return Ok(Status::Ok);
        }
        let calls = self.exchange()?;
        self.model()?;
        if let Some(model) = &self.model {
            (calls.event_indicators)(model, &self.values, out);
        }
        match out.iter().position(|z| !z.is_finite()) {
            None => Ok(Status::Ok),
            Some(k) => Err(Fault::Discard(format!(
                "event indicator {k} = {} is not a finite number: the states are too large \
                 for double precision",
                out[k]
            ))),
        }
    }

    /// fmi2NewDiscreteStates: the model updates its discrete state (its mode, a sampled
    /// controller) for the continuous states as they are, may reinitialise them, and says
    /// when its next time event is; this layer's models need no further event iteration.
    /// Returns the status, the next time event and whether the continuous states changed.
    pub fn new_discrete_states(&mut self) -> Result<(Status, Option<f64>, bool), Fault> {
        let calls = self.exchange()?;
        self.model()?;
        let time = self.time;
        let mut trial = self.model.clone();
        let update = trial
            .as_mut()
            .map(|model| (calls.update_discrete)(model, &self.values, time))
            .unwrap_or_default();
        if let Some(x) = &update.continuous_states {
            let nx = self.info.states.len();
            if x.len() != nx {
                return Err(Fault::Error(format!(
                    "the model's event update gave {} continuous states, not its {nx}",
                    x.len()
                )));
            }
            if let Some(k) = x.iter().position(|v| !v.is_finite()) {
                return Err(Fault::Discard(format!(
                    "the event update's state x[{k}] = {} is not a finite number",
                    x[k]
                )));
            }
            for (&vr, &v) in self.info.states.iter().zip(x) {
                self.values.set(vr, Value::Real(v));
            }
        }
        self.model = trial;
        let next = update.next_time_event;
        let changed = update.continuous_states.is_some();
        self.state = State::EventMode;
        self.event_time = time;
        self.debug(Call::NewDiscreteStates, || {
            format!(" at t = {time:?}: next time event {next:?}")
        });
        // What the model noticed at the event (time events the importer passed) is a warning.
        let warned = self.log.len();
        self.take_notes(Call::NewDiscreteStates);
        let status = if self.log.len() > warned {
            Status::Warning
        } else {
            Status::Ok
        };
        Ok((status, next, changed))
    }

    /// Model Exchange directional derivatives: outputs and derivatives with respect to
    /// states and inputs (the capability checked by `directional_derivative`).
    pub(super) fn me_directional_derivative(
        &mut self,
        unknowns: &[ValueReference],
        knowns: &[ValueReference],
        seed: &[f64],
        out: &mut [f64],
    ) -> Outcome {
        let causality = |vr: ValueReference| self.info.variable(vr).map(|v| v.causality);
        if let Some(u) = unknowns
            .iter()
            .find(|&&u| !matches!(causality(u), Some(Causality::Output | Causality::Local)))
        {
            return Err(Fault::Error(format!(
                "value reference {u} is neither an output nor a state derivative"
            )));
        }
        if let Some(k) = knowns
            .iter()
            .find(|&&k| !(causality(k) == Some(Causality::Input) || self.info.states.contains(&k)))
        {
            return Err(Fault::Error(format!(
                "value reference {k} is neither an input nor a continuous state"
            )));
        }
        let calls = self.exchange()?;
        self.directional_by(unknowns, knowns, seed, out, calls.continuous_partial)
    }
}
