//! Reading and writing variables: fmi2Get/Set of Real, Integer, Boolean and String, each
//! checked whole before any value is taken.

use super::{Instance, Model};
use crate::fault::{Fault, Outcome};
use crate::snapshot::value_error;
use crate::state::{Call, Interface, State, Status};
use crate::values::Values;
use crate::variables::{BaseType, Causality, Initial, Value, ValueReference, Variability};
use std::ffi::CStr;

impl<S: Model> Instance<S> {
    /// Checks value references against the table and the base type of the call.
    pub(super) fn lookup(&self, vrs: &[ValueReference], base: BaseType) -> Outcome {
        // The common case, checked on the shared table's compact array of base types (one
        // byte per variable, not the table's variables): every value reference known and of
        // `base`.
        if self.info.table().all_of(vrs, base) {
            return Ok(Status::Ok);
        }
        for &vr in vrs {
            match self.info.variable(vr) {
                None => {
                    let n = self.info.variables.len();
                    return Err(Fault::Error(format!(
                        "unknown value reference {vr}: this FMU has 0 ... {}",
                        n - 1
                    )));
                }
                Some(v) if v.kind.base_type() != base => {
                    return Err(Fault::Error(format!(
                        "value reference {vr} ({}) is of type {}, not {}",
                        v.name,
                        v.kind.base_type().name(),
                        base.name()
                    )));
                }
                Some(_) => {}
            }
        }
        Ok(Status::Ok)
    }

    /// fmi2OK if every computed value is finite. One that is not (states beyond what double
    /// precision can carry through the model) is fmi2Discard in Model Exchange, where the
    /// solver may retry with other states, and fmi2Error in Co-Simulation.
    pub(super) fn all_finite(&self, vrs: &[ValueReference], values: &[f64], what: &str) -> Outcome {
        let Some((vr, value)) = vrs.iter().zip(values).find(|(_, v)| !v.is_finite()) else {
            return Ok(Status::Ok);
        };
        let name = self.info.variables[vr.index()].name;
        let message = format!(
            "{what}{name} = {value:?} is not a finite number: the states are too large for \
             double precision (the model is linear, so every value scales with them)"
        );
        Err(match self.interface {
            Interface::ModelExchange => Fault::Discard(message),
            Interface::CoSimulation => Fault::Error(message),
        })
    }

    /// fmi2GetReal: parameters and inputs as set, outputs and derivatives computed.
    pub fn get_reals(&mut self, vrs: &[ValueReference], out: &mut [f64]) -> Outcome {
        // The per-step call of Co-Simulation: outputs of a built model, each the model's
        // answer (what the general path below decides for them, decided from the table).
        if self.interface == Interface::CoSimulation
            && let Some(model) = &self.model
            && self.info.table().all_real_outputs(vrs)
        {
            for (o, &vr) in out.iter_mut().zip(vrs) {
                *o = model.output(vr, &self.values);
            }
            return self.all_finite(vrs, out, "");
        }
        self.lookup(vrs, BaseType::Real)?;
        let computed = |c| matches!(c, Causality::Output | Causality::Local);
        if vrs
            .iter()
            .any(|&vr| computed(self.info.variables[vr.index()].causality))
        {
            self.model()?;
        }
        let me = match self.interface {
            Interface::ModelExchange => Some(self.exchange()?),
            Interface::CoSimulation => None,
        };
        for (o, &vr) in out.iter_mut().zip(vrs) {
            let variable = &self.info.variables[vr.index()];
            let own = self.values.real_at(vr).unwrap_or(f64::NAN);
            *o = match (&self.model, variable.causality, me) {
                (_, Causality::Independent, _) => self.time,
                (Some(model), Causality::Output | Causality::Local, Some(calls)) => {
                    (calls.continuous)(model, vr, &self.values)
                }
                (Some(model), Causality::Output, _) => model.output(vr, &self.values),
                // In Co-Simulation a state derivative is the rate of its state output.
                (Some(model), Causality::Local, _) => match variable.derivative {
                    Some(state) => model.output_derivative(state, &self.values, &self.rates),
                    None => model.output(vr, &self.values),
                },
                _ => own,
            };
        }
        self.all_finite(vrs, out, "")
    }

    /// fmi2GetInteger, fmi2GetBoolean: the values as set, or as the model's discrete outputs
    /// last set them.
    pub fn get_values<T>(
        &mut self,
        base: BaseType,
        vrs: &[ValueReference],
        out: &mut [T],
        convert: impl Fn(Value) -> T,
    ) -> Outcome {
        self.lookup(vrs, base)?;
        for (o, &vr) in out.iter_mut().zip(vrs) {
            if let Some(v) = self.values.get(vr) {
                *o = convert(v);
            }
        }
        Ok(Status::Ok)
    }

    /// fmi2GetString: each value as the instance holds it, valid until the next call that
    /// changes it.
    pub fn get_strings<'a>(
        &'a mut self,
        vrs: &[ValueReference],
        mut put: impl FnMut(usize, &'a CStr),
    ) -> Outcome {
        self.lookup(vrs, BaseType::String)?;
        let values: &'a Values = &self.values;
        for (k, &vr) in vrs.iter().enumerate() {
            put(k, values.string_at(vr).unwrap_or_default());
        }
        Ok(Status::Ok)
    }

    /// Takes values that change nothing but themselves (inputs, and FMI 3.0's states in
    /// Continuous-Time Mode), checked already: the model's notes on them follow.
    fn take_inputs(&mut self, vrs: &[ValueReference], value: &impl Fn(usize) -> Value, call: Call) {
        for (k, &vr) in vrs.iter().enumerate() {
            self.values.set(vr, value(k));
        }
        self.take_notes(call);
        self.debug(call, || format!(": {} value(s) set", vrs.len()));
    }

    /// fmi2SetReal, fmi2SetInteger, fmi2SetBoolean and fmi2SetString: all values are checked
    /// before any is taken, so that a refused call changes nothing. `value(k)` is the new
    /// value of `vrs[k]`, of the call's base type.
    pub fn set(
        &mut self,
        base: BaseType,
        vrs: &[ValueReference],
        value: impl Fn(usize) -> Value,
        call: Call,
    ) -> Outcome {
        // The per-step call: finite values of continuous Real inputs without bounds, which
        // the state (checked by `run`) allows to set and which change nothing but themselves.
        if base == BaseType::Real
            && self.info.table().all_free_inputs(vrs)
            && (0..vrs.len()).all(|k| matches!(value(k), Value::Real(x) if x.is_finite()))
        {
            self.take_inputs(vrs, &value, call);
            return Ok(Status::Ok);
        }
        self.lookup(vrs, base)?;
        let new = || vrs.iter().enumerate().map(|(k, &vr)| (vr, value(k)));
        // First every value on its own; nothing is taken yet.
        let mut parameters_changed = false;
        let before_end = matches!(self.state, State::Instantiated | State::InitializationMode);
        let continuous_time = self.state == State::ContinuousTimeMode;
        // FMI 3.0 lets a Model Exchange importer set a continuous-time state by its variable
        // in Continuous-Time Mode, as fmi3SetContinuousStates does (FMI 3.0.2, 3.2.1).
        let state_settable = continuous_time
            && self.interface == Interface::ModelExchange
            && self.standard.version >= 3;
        let mut states_set = false;
        for (vr, value) in new() {
            let v = &self.info.variables[vr.index()];
            // Asked only where it matters: fmi2SetReal of an input is per step.
            let is_state = state_settable && self.info.states.contains(&vr);
            let settable = match (v.causality, v.variability) {
                _ if is_state => {
                    if !matches!(value, Value::Real(x) if x.is_finite()) {
                        return Err(Fault::Error(format!(
                            "cannot set the state {} (value reference {vr}) to {}: it must be \
                             finite",
                            v.name,
                            value.shown()
                        )));
                    }
                    states_set = true;
                    continue;
                }
                // A state's start value, until initialization ends.
                (Causality::Output, _) if v.initial == Some(Initial::Exact) && before_end => Ok(()),
                (Causality::Output, _) => Err("it is an output"),
                (Causality::CalculatedParameter, _) => Err("it is a calculated parameter"),
                (Causality::Independent, _) => Err("it is the independent variable, time"),
                (Causality::Local, _) if v.derivative.is_some() => Err("it is a state derivative"),
                (Causality::Local, _) => Err("it is a local variable"),
                (Causality::Input, Variability::Continuous) => Ok(()),
                (Causality::Input, _) if continuous_time => Err(
                    "it is a discrete input, which changes only at events, not in Continuous-Time Mode",
                ),
                (Causality::Input, _) => Ok(()),
                (Causality::Parameter, Variability::Tunable) if continuous_time => Err(
                    "it is a tunable parameter, which changes only in Event Mode, not in Continuous-Time Mode",
                ),
                (Causality::Parameter, Variability::Tunable) => Ok(()),
                (Causality::Parameter, _) if !before_end => {
                    Err("it is a fixed parameter, which can only be set before initialization ends")
                }
                (Causality::Parameter, _) => Ok(()),
            };
            if let Err(why) = settable {
                return Err(Fault::Error(format!(
                    "cannot set {} (value reference {vr}): {why}",
                    v.name
                )));
            }
            if let Some(message) = value_error::<S>(&self.info, &self.values, vr, &value) {
                return Err(Fault::Error(message));
            }
            // A state's start value, too, is part of what the model is built from.
            parameters_changed |= v.causality != Causality::Input;
        }
        if states_set && parameters_changed {
            return Err(Fault::Error(
                "a continuous-time state and a parameter or start value cannot be set in one \
                 call in Continuous-Time Mode"
                    .into(),
            ));
        }
        if !parameters_changed {
            // Inputs alone cannot make the design invalid: the per-step fmi2SetReal of an
            // input costs no check of the design.
            self.take_inputs(vrs, &value, call);
            return Ok(Status::Ok);
        }
        // Then the design as a whole, on a copy.
        let mut tentative = self.values.clone();
        for (vr, value) in new() {
            tentative.set(vr, value);
        }
        // Two views of one setting: the other view follows, and a call that sets both must
        // agree.
        for (vr, value) in new() {
            let Some((other, implied)) = S::implied(&self.info, vr, &value) else {
                continue;
            };
            match new().find(|&(v, _)| v == other) {
                Some((_, given)) if given != implied => {
                    let (a, b) = (
                        &self.info.variables[vr.index()],
                        &self.info.variables[other.index()],
                    );
                    return Err(Fault::Error(format!(
                        "{} = {} and {} = {} disagree: they are one setting, and {0} = {1} \
                         is {2} = {}",
                        a.name,
                        value.shown(),
                        b.name,
                        given.shown(),
                        implied.shown()
                    )));
                }
                Some(_) => {}
                None => {
                    tentative.set(other, implied);
                }
            }
        }
        let warnings = S::check(&self.info, &tentative)?;
        if before_end {
            S::check_start(&self.info, &tentative)?;
        }
        match self.model.as_mut() {
            // Between steps only tunable parameters get here: the model continues from its
            // state with the new design.
            Some(model) if !before_end => {
                model.retune(&self.info, &tentative)?;
                let t = self.time;
                for (vr, value) in new() {
                    let variable = self.info.variables[vr.index()].name;
                    let old = self.values.get(vr).map(|v| v.shown()).unwrap_or_default();
                    self.debug(call, || {
                        format!(
                            ": {variable} changed from {old} to {} at t = {t:?}",
                            value.shown()
                        )
                    });
                }
            }
            _ => self.model = None,
        }
        self.values = tentative;
        self.debug(call, || format!(": {} value(s) set", vrs.len()));
        if warnings.is_empty() {
            return Ok(Status::Ok);
        }
        for w in warnings {
            self.warn(format!("{}: {w}", self.function(call)));
        }
        Ok(Status::Warning)
    }
}
