//! Reading and writing variables: fmi2Get/SetReal and Integer, checked whole before any
//! value is taken, and the Boolean and String calls of a table without such variables.

use super::{Instance, Slave};
use crate::snapshot::value_error;
use crate::state::{Call, Interface, State, Status};
use crate::variables::{BaseType, Causality, Variability};

impl<S: Slave> Instance<S> {
    /// Checks value references against the table and the base type of the call.
    pub(super) fn lookup(&mut self, call: Call, vrs: &[u32], base: BaseType) -> Result<(), Status> {
        for &vr in vrs {
            match self.info.variables.get(vr as usize) {
                None => {
                    let n = self.info.variables.len();
                    return Err(self.fail(
                        call,
                        format!("unknown value reference {vr}: this FMU has 0 ... {}", n - 1),
                    ));
                }
                Some(v) if v.kind.base_type() != base => {
                    let msg = format!(
                        "value reference {vr} ({}) is of type {}, not {}",
                        v.name,
                        v.kind.base_type().name(),
                        base.name()
                    );
                    return Err(self.fail(call, msg));
                }
                Some(_) => {}
            }
        }
        Ok(())
    }

    /// Answers a computed value that is not finite (states beyond what double precision can
    /// carry through the model): fmi2Discard in Model Exchange, where the solver may retry
    /// with other states, fmi2Error in Co-Simulation. No call returns such a value with fmi2OK.
    pub(super) fn not_finite(&mut self, call: Call, what: &str, value: f64) -> Status {
        let message = format!(
            "{what} = {value} is not a finite number: the states are too large for double \
             precision (the model is linear, so every value scales with them)"
        );
        match self.interface {
            Interface::ModelExchange => self.discard(call, message),
            Interface::CoSimulation => self.fail(call, message),
        }
    }

    /// The first entry of `values` that is not finite, with the name of its variable.
    pub(super) fn first_non_finite(
        &self,
        vrs: &[u32],
        values: &[f64],
    ) -> Option<(&'static str, f64)> {
        vrs.iter()
            .zip(values)
            .find(|(_, v)| !v.is_finite())
            .map(|(&vr, &v)| (self.info.variables[vr as usize].name, v))
    }

    /// fmi2GetReal and fmi2GetInteger: `put(k, value)` receives the value of `vrs[k]`.
    pub fn get(
        &mut self,
        call: Call,
        base: BaseType,
        vrs: &[u32],
        mut put: impl FnMut(usize, f64),
    ) -> Status {
        if let Err(s) = self.enter(call) {
            return s;
        }
        if let Err(s) = self.lookup(call, vrs, base) {
            return s;
        }
        if !vrs.is_empty() {
            let needs_model = vrs.iter().any(|&vr| {
                matches!(
                    self.info.variables[vr as usize].causality,
                    Causality::Output | Causality::Local
                )
            });
            if needs_model && let Err(s) = self.ensure_slave(call) {
                return s;
            }
        }
        let me = self.interface == Interface::ModelExchange;
        for (k, &vr) in vrs.iter().enumerate() {
            let vr = vr as usize;
            let value = match (&self.slave, self.info.variables[vr].causality) {
                (Some(slave), Causality::Output | Causality::Local) if me => {
                    slave.continuous(vr, &self.values)
                }
                (Some(slave), Causality::Output) => slave.output(vr, &self.values),
                // In Co-Simulation a state derivative is the rate of its state output.
                (Some(slave), Causality::Local) => match self.info.variables[vr].derivative {
                    Some(state) => slave.output_derivative(state, &self.values, &self.derivatives),
                    None => self.values[vr],
                },
                _ => self.values[vr],
            };
            if !value.is_finite() {
                let name = self.info.variables[vr].name;
                return self.not_finite(call, name, value);
            }
            put(k, value);
        }
        Status::Ok
    }

    /// fmi2SetReal and fmi2SetInteger: all values are checked before any is taken, so that
    /// a refused call changes nothing.
    /// `value(k)` is the new value of `vrs[k]`.
    pub fn set(
        &mut self,
        call: Call,
        base: BaseType,
        vrs: &[u32],
        value: impl Fn(usize) -> f64,
    ) -> Status {
        let new = || vrs.iter().enumerate().map(|(k, &vr)| (vr, value(k)));
        if let Err(s) = self.enter(call) {
            return s;
        }
        if let Err(s) = self.lookup(call, vrs, base) {
            return s;
        }
        // First every value on its own; nothing is taken yet.
        let mut parameters_changed = false;
        for (vr, value) in new() {
            let v = &self.info.variables[vr as usize];
            let before_end = matches!(self.state, State::Instantiated | State::InitializationMode);
            let settable = match (v.causality, v.variability) {
                // A state's start value, until initialization ends.
                (Causality::Output, _) if v.start.is_some() && before_end => Ok(()),
                (Causality::Output, _) => Err("it is an output"),
                (Causality::Local, _) => Err("it is a state derivative"),
                (Causality::Input, _) => Ok(()),
                (Causality::Parameter, Variability::Tunable) => Ok(()),
                (Causality::Parameter, _) if !before_end => {
                    Err("it is a fixed parameter, which can only be set before initialization ends")
                }
                (Causality::Parameter, _) => Ok(()),
            };
            if let Err(why) = settable {
                let msg = format!("cannot set {} (value reference {vr}): {why}", v.name);
                return self.fail(call, msg);
            }
            if let Some(msg) = value_error::<S>(&self.info, &self.values, vr as usize, value) {
                return self.fail(call, msg);
            }
            // A state's start value, too, is part of what the model is built from.
            parameters_changed |= v.causality != Causality::Input;
        }
        // Then, where parameters change, the design as a whole (inputs alone cannot make it
        // invalid, so the per-step fmi2SetReal of an input costs no check of the design).
        let mut warnings = Vec::new();
        if parameters_changed {
            let mut tentative = self.values.clone();
            for (vr, value) in new() {
                tentative[vr as usize] = value;
            }
            match S::check(&tentative) {
                Ok(w) => warnings = w,
                Err(e) => return self.fail(call, e),
            }
            match self.slave.as_mut() {
                // Between steps only tunable parameters get here: the model continues from
                // its state with the new design.
                Some(slave)
                    if !matches!(self.state, State::Instantiated | State::InitializationMode) =>
                {
                    if let Err(e) = slave.retune(&tentative) {
                        return self.fail(call, e);
                    }
                    let t = self.time;
                    for (vr, value) in new() {
                        let (name, old) = (
                            self.info.variables[vr as usize].name,
                            self.values[vr as usize],
                        );
                        self.debug(|| {
                            format!(
                                "{}: {name} changed from {old} to {value} at t = {t}",
                                call.name()
                            )
                        });
                    }
                }
                _ => self.slave = None,
            }
            self.values = tentative;
        } else {
            for (vr, value) in new() {
                self.values[vr as usize] = value;
            }
        }
        self.debug(|| format!("{}: {} value(s) set", call.name(), vrs.len()));
        if warnings.is_empty() {
            Status::Ok
        } else {
            for w in warnings {
                self.warn(format!("{}: {w}", call.name()));
            }
            Status::Warning
        }
    }

    /// Boolean and String calls: this layer declares no such variables, so any value
    /// reference is unknown.
    pub fn no_variables_of_type(&mut self, call: Call, type_name: &str, vrs: &[u32]) -> Status {
        if let Err(s) = self.enter(call) {
            return s;
        }
        match vrs.first() {
            None => Status::Ok,
            Some(vr) => self.fail(
                call,
                format!("unknown value reference {vr}: this FMU has no {type_name} variables"),
            ),
        }
    }
}
