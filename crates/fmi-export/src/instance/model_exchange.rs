//! The Model Exchange functions of an instance: the ME state machine's moves, time, the
//! continuous states, their derivatives and the directional derivatives of A, B, C, D.

use super::{Instance, Slave, built, directional};
use crate::state::{Call, State, Status};
use crate::time::{ME_STOP_MARGIN, StopTime};
use crate::variables::Causality;

impl<S: Slave> Instance<S> {
    /// A call without arguments that moves the ME state machine.
    pub fn transition(&mut self, call: Call, to: State) -> Status {
        if let Err(s) = self.enter(call) {
            return s;
        }
        self.state = to;
        self.debug(|| call.name().to_string());
        Status::Ok
    }

    /// fmi2SetTime.
    pub fn set_time(&mut self, t: f64) -> Status {
        if let Err(s) = self.enter(Call::SetTime) {
            return s;
        }
        if !t.is_finite() {
            return self.fail(Call::SetTime, format!("time = {t} is not finite"));
        }
        if let Some(StopTime { stop, .. }) = self.stop_time
            && t > self.stop_limit(0.0)
        {
            let margin = ME_STOP_MARGIN * 100.0;
            return self.fail(
                Call::SetTime,
                format!(
                    "time = {t} s is past stopTime = {stop} s (fmi2SetupExperiment), beyond the \
                     {margin} % of the experiment an integrator may step past it"
                ),
            );
        }
        self.time = t;
        Status::Ok
    }

    fn expect_states(&mut self, call: Call, n: usize) -> Result<(), Status> {
        self.enter(call)?;
        let nx = self.info.states.len();
        if n != nx {
            return Err(self.fail(
                call,
                format!("nx = {n}: this model has {nx} continuous states"),
            ));
        }
        Ok(())
    }

    /// fmi2SetContinuousStates: all or nothing.
    pub fn set_continuous_states(&mut self, x: &[f64]) -> Status {
        let call = Call::SetContinuousStates;
        if let Err(s) = self.expect_states(call, x.len()) {
            return s;
        }
        if let Some(k) = x.iter().position(|v| !v.is_finite()) {
            let name = self.info.variables[self.info.states[k]].name;
            return self.fail(
                call,
                format!(
                    "x[{k}] ({name}) = {} is not allowed: it must be finite",
                    x[k]
                ),
            );
        }
        for (&vr, &v) in self.info.states.iter().zip(x) {
            self.values[vr] = v;
        }
        Status::Ok
    }

    /// fmi2GetContinuousStates.
    pub fn get_continuous_states(&mut self, out: &mut [f64]) -> Status {
        if let Err(s) = self.expect_states(Call::GetContinuousStates, out.len()) {
            return s;
        }
        for (o, &vr) in out.iter_mut().zip(&self.info.states) {
            *o = self.values[vr];
        }
        Status::Ok
    }

    /// fmi2GetDerivatives.
    pub fn get_derivatives(&mut self, out: &mut [f64]) -> Status {
        let call = Call::GetDerivatives;
        if let Err(s) = self.expect_states(call, out.len()) {
            return s;
        }
        let slave = match built(&mut self.slave, &self.values) {
            Ok(slave) => slave,
            Err(e) => return self.fail(call, e),
        };
        for (o, &vr) in out.iter_mut().zip(&self.derivative_vrs) {
            *o = slave.continuous(vr, &self.values);
        }
        match out.iter().position(|v| !v.is_finite()) {
            Some(k) => {
                let name = self.info.variables[self.derivative_vrs[k]].name;
                self.not_finite(call, name, out[k])
            }
            None => Status::Ok,
        }
    }

    /// fmi2GetNominalsOfContinuousStates.
    pub fn get_nominals(&mut self, out: &mut [f64]) -> Status {
        let call = Call::GetNominalsOfContinuousStates;
        if let Err(s) = self.expect_states(call, out.len()) {
            return s;
        }
        out.iter_mut().for_each(|o| *o = 1.0);
        Status::Ok
    }

    /// fmi2GetEventIndicators: this model has none.
    pub fn get_event_indicators(&mut self, n: usize) -> Status {
        let call = Call::GetEventIndicators;
        if let Err(s) = self.enter(call) {
            return s;
        }
        if n != 0 {
            return self.fail(
                call,
                format!("ni = {n}: this model has no event indicators"),
            );
        }
        Status::Ok
    }

    /// Model Exchange directional derivatives: outputs and derivatives with respect to
    /// states and inputs (the call and its capability checked by `directional_derivative`).
    pub(super) fn me_directional_derivative(
        &mut self,
        unknowns: &[u32],
        knowns: &[u32],
        seed: &[f64],
        out: &mut [f64],
    ) -> Status {
        let call = Call::GetDirectionalDerivative;
        let states = &self.info.states;
        let vars = &self.info.variables;
        let bad_unknown = unknowns.iter().find(|&&u| {
            !matches!(
                vars.get(u as usize).map(|v| v.causality),
                Some(Causality::Output | Causality::Local)
            )
        });
        let bad_known = knowns.iter().find(|&&k| {
            !(vars.get(k as usize).map(|v| v.causality) == Some(Causality::Input)
                || states.contains(&(k as usize)))
        });
        if let Some(u) = bad_unknown {
            return self.fail(
                call,
                format!("value reference {u} is neither an output nor a state derivative"),
            );
        }
        if let Some(k) = bad_known {
            return self.fail(
                call,
                format!("value reference {k} is neither an input nor a continuous state"),
            );
        }
        let slave = match built(&mut self.slave, &self.values) {
            Ok(slave) => slave,
            Err(e) => return self.fail(call, e),
        };
        directional(out, unknowns, knowns, seed, |y, x| {
            slave.continuous_partial(y, x)
        });
        self.finite_directional(call, unknowns, out)
    }
}
