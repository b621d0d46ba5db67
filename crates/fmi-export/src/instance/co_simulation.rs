//! The Co-Simulation calls of an instance: the step, input derivatives, output derivatives
//! and the directional derivatives of outputs with respect to inputs.

use super::{Instance, Model, directional};
use crate::fault::{Fault, Outcome};
use crate::model::ModelError;
use crate::state::{Call, Capability, Interface, State, Status};
use crate::time::{StopTime, time_tolerance};
use crate::values::Values;
use crate::variables::{Causality, ValueReference};

/// Where a step ended.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StepEnd {
    /// Whether it ended before its end time, at an event (FMI 3.0's earlyReturn).
    pub early: bool,
    /// The instance's time now (FMI 3.0's lastSuccessfulTime).
    pub time: f64,
}

impl<S: Model> Instance<S> {
    /// The latest time the instance may reach with a step of h; infinite without stopTime.
    pub(super) fn stop_limit(&self, h: f64) -> f64 {
        self.stop_time
            .map_or(f64::INFINITY, |s| s.limit(self.interface, h))
    }

    /// fmi2DoStep: the whole step, exact across the model's events.
    pub fn do_step(&mut self, t: f64, h: f64) -> Outcome {
        self.step(t, h, false).map(|_| Status::Ok)
    }

    /// fmi3DoStep: with Event Mode used and early return allowed, the step ends at its first
    /// event, which the importer then handles in Event Mode; otherwise as `do_step`.
    pub fn do_step_to_event(&mut self, t: f64, h: f64) -> Result<StepEnd, Fault> {
        self.step(t, h, self.events.returns_at_events())
    }

    /// Co-Simulation's Event Mode (FMI 3.0): what is due at the instance's time is run, and
    /// the next time event is returned.
    pub fn update_at_event(&mut self) -> Result<Option<f64>, Fault> {
        self.model()?;
        let time = self.time;
        let Instance { model, values, .. } = self;
        let mut next = None;
        if let Some(model) = model {
            next = model.update_at_event(values, time)?;
            for (vr, value) in model.discrete_outputs(values) {
                values.set(vr, value);
            }
        }
        self.debug(Call::NewDiscreteStates, || {
            format!(" at t = {time}: next time event {next:?}")
        });
        Ok(next)
    }

    /// Enters Co-Simulation's Event Mode (FMI 3.0), which the importer must have asked for.
    pub fn enter_co_simulation_event_mode(&mut self) -> Outcome {
        if !self.events.event_mode_used {
            return Err(Fault::error(
                "this instance does not use Event Mode (eventModeUsed = false at instantiation)",
            ));
        }
        self.transition(Call::EnterEventMode, State::EventMode)
    }

    /// A step: all of it, or (`until_event`) up to its first event (inlined into both).
    #[inline]
    fn step(&mut self, t: f64, h: f64, until_event: bool) -> Result<StepEnd, Fault> {
        if !(h.is_finite() && h > 0.0) {
            return Err(Fault::Error(format!(
                "communicationStepSize = {h:?} is not allowed: it must be finite and > 0"
            )));
        }
        let tolerance = time_tolerance(t.abs().max(self.time.abs()), h);
        if !t.is_finite() || (t - self.time).abs() > tolerance {
            return Err(Fault::Error(format!(
                "currentCommunicationPoint = {t:?} is not this FMU's time {:?} (it can neither \
                 skip nor repeat time)",
                self.time
            )));
        }
        if let Some(StopTime { stop, .. }) = self.stop_time
            && t + h > self.stop_limit(h)
        {
            return Err(Fault::Error(format!(
                "the step from {t:?} over {h:?} s ends at {:?} s, past stopTime = {stop:?} s ({})",
                t + h,
                self.function(Call::SetupExperiment)
            )));
        }
        if self.ramping
            && let Some((vr, x, r)) = self.values.ramp_overflow(&self.rates, h)
        {
            return Err(Fault::Error(format!(
                "the input {} = {x:?} ramping at {r:?} per second over {h:?} s would end at {:?}: \
                 an input must stay finite; set a smaller derivative ({}) or take a shorter step",
                self.info.variables[vr.index()].name,
                x + r * h,
                self.function(Call::SetRealInputDerivatives)
            )));
        }
        self.model()?;
        let Instance {
            model,
            values,
            rates,
            ..
        } = self;
        // A ramped input (FMI 2.0 only) is held to the step's end: its step is whole.
        let until_event = until_event && !self.ramping;
        let mut length = h;
        if let Some(model) = model {
            let stepped = if until_event {
                model.step_to_event(values, rates, t, h)
            } else {
                model.do_step(values, rates, t, h).map(|()| h)
            };
            match stepped {
                Ok(l) => length = l,
                Err(e) => {
                    // fmi2Discard: the step could not be completed; only the status, the
                    // outputs at the communication point and termination remain (StepFailed).
                    if matches!(e, ModelError::Discard(_)) {
                        self.state = State::StepFailed;
                    }
                    return Err(e.into());
                }
            }
            for (vr, value) in model.discrete_outputs(values) {
                values.set(vr, value);
            }
        }
        // A ramped input ends the step at its end value; its rate served this step.
        if self.ramping {
            self.values.ramp(&mut self.rates, h);
            self.ramping = false;
        }
        self.take_notes(Call::DoStep);
        // The master's clock is the reference: the new time is its point plus the step.
        let early = length < h;
        self.time = if early { t + length } else { t + h };
        self.debug(Call::DoStep, || {
            if early {
                format!(
                    ": {t:?} + {h:?} s returned early at {:?} s (an event)",
                    t + length
                )
            } else {
                format!(": {t:?} + {h:?} s")
            }
        });
        Ok(StepEnd {
            early,
            time: self.time,
        })
    }

    /// Checks that every value reference names a Real variable of the given causality.
    fn expect_causality(&self, vrs: &[ValueReference], causality: Causality) -> Outcome {
        self.lookup(vrs, crate::variables::BaseType::Real)?;
        for &vr in vrs {
            let v = &self.info.variables[vr.index()];
            if v.causality != causality {
                return Err(Fault::Error(format!(
                    "{} (value reference {vr}) is not an {}",
                    v.name,
                    causality.name()
                )));
            }
        }
        Ok(Status::Ok)
    }

    /// Derivatives of the orders the description declares (maxOutputDerivativeOrder; this
    /// layer serves order 1 at most).
    fn expect_first_order(&self, orders: &[i32]) -> Outcome {
        let max = self.info.capabilities.max_output_derivative_order.min(1);
        match orders.iter().find(|&&o| !(1..=max as i32).contains(&o)) {
            None => Ok(Status::Ok),
            Some(o) => Err(Fault::Error(format!(
                "derivative order {o} is not supported: orders 1 ... {max} \
                 (maxOutputDerivativeOrder = {max})"
            ))),
        }
    }

    /// fmi2SetRealInputDerivatives: the inputs ramp at these rates over the next step.
    pub fn set_input_derivatives(
        &mut self,
        vrs: &[ValueReference],
        orders: &[i32],
        values: &[f64],
    ) -> Outcome {
        self.require(Capability::InterpolateInputs)?;
        self.expect_causality(vrs, Causality::Input)?;
        self.expect_first_order(orders)?;
        if let Some((vr, v)) = vrs.iter().zip(values).find(|(_, v)| !v.is_finite()) {
            let name = self.info.variables[vr.index()].name;
            return Err(Fault::Error(format!(
                "the derivative of {name} = {v:?} is not finite"
            )));
        }
        for (&vr, &v) in vrs.iter().zip(values) {
            if let Some(slot) = self.values.real_slot(vr) {
                self.rates.set_slot(slot, v);
            }
            self.ramping |= v != 0.0;
        }
        self.debug(Call::SetRealInputDerivatives, || {
            format!(": {} input(s) ramp over the next step", vrs.len())
        });
        Ok(Status::Ok)
    }

    /// fmi2GetRealOutputDerivatives: the exact dy/dt at the communication point.
    pub fn get_output_derivatives(
        &mut self,
        vrs: &[ValueReference],
        orders: &[i32],
        out: &mut [f64],
    ) -> Outcome {
        self.expect_causality(vrs, Causality::Output)?;
        self.expect_first_order(orders)?;
        self.model()?;
        if let Some(model) = &self.model {
            for (o, &vr) in out.iter_mut().zip(vrs) {
                *o = model.output_derivative(vr, &self.values, &self.rates);
            }
        }
        self.all_finite(vrs, out, "the derivative of ")
    }

    /// fmi2GetDirectionalDerivative: d(unknowns) = (d unknowns / d knowns) d(knowns), with
    /// outputs as unknowns and inputs as knowns (Co-Simulation; Model Exchange has its own).
    pub fn directional_derivative(
        &mut self,
        unknowns: &[ValueReference],
        knowns: &[ValueReference],
        seed: &[f64],
        out: &mut [f64],
    ) -> Outcome {
        self.require(Capability::DirectionalDerivative)?;
        finite_seed(seed)?;
        if self.interface == Interface::ModelExchange {
            return self.me_directional_derivative(unknowns, knowns, seed, out);
        }
        self.expect_causality(unknowns, Causality::Output)?;
        self.expect_causality(knowns, Causality::Input)?;
        self.directional_by(unknowns, knowns, seed, out, S::partial_derivative)
    }

    /// The end of both interfaces' directional derivatives: the model's partials applied to
    /// the seed; fmi2OK only for finite results.
    pub(super) fn directional_by(
        &mut self,
        unknowns: &[ValueReference],
        knowns: &[ValueReference],
        seed: &[f64],
        out: &mut [f64],
        partial: impl Fn(&S, ValueReference, ValueReference, &Values) -> f64,
    ) -> Outcome {
        self.model()?;
        if let Some(model) = &self.model {
            let values = &self.values;
            directional(out, unknowns, knowns, seed, |y, x| {
                partial(model, y, x, values)
            });
        }
        self.all_finite(unknowns, out, "the directional derivative of ")
    }
}

impl<S: Model> Instance<S> {
    /// fmi3GetAdjointDerivative: out_j = sum_i seed_i d(unknowns_i)/d(knowns_j), the
    /// transposed partials times the seed, from the same partials as the directional
    /// derivative (one column per known).
    pub fn adjoint_derivative(
        &mut self,
        unknowns: &[ValueReference],
        knowns: &[ValueReference],
        seed: &[f64],
        out: &mut [f64],
    ) -> Outcome {
        finite_seed(seed)?;
        let mut unit = vec![0.0; knowns.len()];
        let mut column = vec![0.0; unknowns.len()];
        let mut result = vec![0.0; knowns.len()];
        for (j, r) in result.iter_mut().enumerate() {
            unit.fill(0.0);
            unit[j] = 1.0;
            self.directional_derivative(unknowns, knowns, &unit, &mut column)?;
            *r = column.iter().zip(seed).map(|(c, s)| c * s).sum();
        }
        out.copy_from_slice(&result);
        self.all_finite(knowns, out, "the adjoint derivative for ")
    }
}

/// A seed of the directional or adjoint derivative must be finite: a NaN or infinite one
/// is the caller's, refused with Error, not a result too large for double precision.
fn finite_seed(seed: &[f64]) -> Outcome {
    match seed.iter().position(|s| !s.is_finite()) {
        Some(k) => Err(Fault::Error(format!(
            "seed[{k}] = {:?} is not allowed: a seed must be finite",
            seed[k]
        ))),
        None => Ok(Status::Ok),
    }
}
