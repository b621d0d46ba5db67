//! One FMU instance: the FMI 2.0 state machines, the variable values and the log, in safe
//! Rust. The C functions in `export` only translate pointers to and from it. The Model
//! Exchange functions are in `model_exchange`.

mod model_exchange;
mod values;

pub use crate::snapshot::Snapshot;
pub use crate::state::{Call, Interface, State, Status};
pub use crate::time::{ME_STOP_MARGIN, StopTime, TIME_ULPS};

use crate::time::time_tolerance;
use crate::variables::{BaseType, Capabilities, Causality, FmuInfo};

/// What a model must provide to be served as an FMI 2.0 Co-Simulation slave. The model sees
/// plain values indexed by value reference, never FMI calls or pointers.
pub trait Slave: Sized + Clone {
    /// The FMU's fixed facts and table of variables.
    fn info() -> FmuInfo;
    /// Checks a complete set of values (parameters and inputs) as a whole. Returns warnings
    /// for a usable set, or an error that names the offending variable.
    fn check(values: &[f64]) -> Result<Vec<String>, String>;
    /// The model at the start time, for a set of values that passed `check`.
    fn new(values: &[f64]) -> Result<Self, String>;
    /// Advances the model over h with the inputs in `values`, each changing at the rate in
    /// `derivatives` (by value reference; 0 holds the input). On error nothing changes.
    fn do_step(&mut self, values: &[f64], derivatives: &[f64], h: f64) -> Result<(), String>;
    /// The output with value reference `vr` for the current state and the inputs in
    /// `values` (computed on request, so that a master pays only for what it reads).
    fn output(&self, vr: usize, values: &[f64]) -> f64;
    /// The time derivative of output `vr` for inputs changing at `derivatives`.
    fn output_derivative(&self, vr: usize, values: &[f64], derivatives: &[f64]) -> f64;
    /// The partial derivative of output `output` with respect to input `input` (its direct
    /// feed-through) at the current point.
    fn partial_derivative(&self, output: usize, input: usize, values: &[f64]) -> f64;
    /// Continues with changed tunable parameters (checked by `check`) from the current state.
    fn retune(&mut self, values: &[f64]) -> Result<(), String>;
    /// Model Exchange: the output or state derivative `vr` for the continuous states and
    /// inputs in `values`.
    fn continuous(&self, vr: usize, values: &[f64]) -> f64;
    /// Model Exchange: the partial derivative of an output or state derivative with respect
    /// to a continuous state or an input.
    fn continuous_partial(&self, unknown: usize, known: usize) -> f64;
    /// The model's exact state as numbers, for serialised FMU states.
    fn save(&self) -> Vec<f64>;
    /// The model for `values` in a state from `save`.
    fn restore(values: &[f64], saved: &[f64]) -> Result<Self, String>;
}

/// A message for the importer's logger.
#[derive(Clone, Debug, PartialEq)]
pub struct LogRecord {
    pub status: Status,
    pub category: &'static str,
    pub message: String,
}

/// A directional derivative: out[k] = sum_j partial(unknowns[k], knowns[j]) seed[j].
fn directional(
    out: &mut [f64],
    unknowns: &[u32],
    knowns: &[u32],
    seed: &[f64],
    partial: impl Fn(usize, usize) -> f64,
) {
    for (o, &y) in out.iter_mut().zip(unknowns) {
        *o = knowns
            .iter()
            .zip(seed)
            .map(|(&x, &d)| partial(y as usize, x as usize) * d)
            .sum();
    }
}

/// The model, built from `values` where it is not yet (a function of the two fields, so that
/// the model and the values can be borrowed together).
fn built<'a, S: Slave>(slave: &'a mut Option<S>, values: &[f64]) -> Result<&'a mut S, String> {
    if slave.is_none() {
        *slave = Some(S::new(values)?);
    }
    slave
        .as_mut()
        .ok_or_else(|| "the model could not be built".to_string())
}

/// The log categories every FMU of this layer declares.
pub const LOG_CATEGORIES: [(&str, &str); 5] = [
    (
        "logStatusWarning",
        "Warnings: the call succeeded, but the user should know why",
    ),
    (
        "logStatusDiscard",
        "Discards: the call could not answer, the instance is unchanged",
    ),
    (
        "logStatusError",
        "Errors: the call failed; the message says why",
    ),
    (
        "logStatusFatal",
        "Fatal errors: the instance cannot be used any more",
    ),
    ("logAll", "Every call and what it changed"),
];

pub struct Instance<S: Slave> {
    pub name: String,
    interface: Interface,
    info: FmuInfo,
    state: State,
    values: Vec<f64>,
    /// du/dt of each input for the next step (fmi2SetRealInputDerivatives), by vr.
    derivatives: Vec<f64>,
    /// Whether any of `derivatives` is non-zero (the per-step fast path skips them).
    ramping: bool,
    slave: Option<S>,
    time: f64,
    /// The stopTime of fmi2SetupExperiment, if defined: no step or time may pass it.
    stop_time: Option<StopTime>,
    logging_on: bool,
    /// Which of the description's log categories are enabled, in its order.
    categories: Vec<bool>,
    log: Vec<LogRecord>,
    /// The state derivatives' value references, in the order of the states (from the table
    /// once: fmi2GetDerivatives runs at every right-hand-side evaluation of a solver).
    derivative_vrs: Vec<usize>,
}

impl<S: Slave> Instance<S> {
    pub fn new(name: &str, interface: Interface, logging_on: bool) -> Self {
        let info = S::info();
        let values = info.start_values();
        let categories = vec![true; info.log_categories.len()];
        let derivative_vrs = info.derivatives();
        let mut instance = Instance {
            name: name.to_string(),
            interface,
            state: State::Instantiated,
            derivatives: vec![0.0; values.len()],
            ramping: false,
            values,
            info,
            slave: None,
            time: 0.0,
            stop_time: None,
            logging_on,
            categories,
            log: Vec::new(),
            derivative_vrs,
        };
        instance.debug(|| "fmi2Instantiate: instantiated".to_string());
        instance
    }

    pub fn info(&self) -> &FmuInfo {
        &self.info
    }

    pub fn state(&self) -> State {
        self.state
    }

    pub fn interface(&self) -> Interface {
        self.interface
    }

    /// The latest time the instance may reach with a step of h; infinite without stopTime.
    fn stop_limit(&self, h: f64) -> f64 {
        self.stop_time
            .map_or(f64::INFINITY, |s| s.limit(self.interface, h))
    }

    pub fn time(&self) -> f64 {
        self.time
    }

    /// Takes the messages queued since the last call.
    pub fn take_log(&mut self) -> Vec<LogRecord> {
        std::mem::take(&mut self.log)
    }

    fn debug(&mut self, message: impl FnOnce() -> String) {
        if self.logging_on && self.category_enabled("logAll") {
            self.log.push(LogRecord {
                status: Status::Ok,
                category: "logAll",
                message: message(),
            });
        }
    }

    fn warn(&mut self, message: String) {
        self.log.push(LogRecord {
            status: Status::Warning,
            category: "logStatusWarning",
            message,
        });
    }

    /// Logs an error, puts the instance into the Error state and returns fmi2Error.
    pub fn fail(&mut self, call: Call, message: impl std::fmt::Display) -> Status {
        self.log.push(LogRecord {
            status: Status::Error,
            category: "logStatusError",
            message: format!("{}: {message}", call.name()),
        });
        if self.state != State::Fatal {
            self.state = State::Error;
        }
        Status::Error
    }

    /// Logs why a call could not answer, without an error state, and returns fmi2Discard.
    pub fn discard(&mut self, call: Call, message: impl std::fmt::Display) -> Status {
        self.log.push(LogRecord {
            status: Status::Discard,
            category: "logStatusDiscard",
            message: format!("{}: {message}", call.name()),
        });
        Status::Discard
    }

    /// Marks the instance unusable after a panic inside a call.
    pub fn fatal(&mut self, call: &str, message: &str) {
        self.state = State::Fatal;
        self.log.push(LogRecord {
            status: Status::Fatal,
            category: "logStatusFatal",
            message: format!("{call}: internal error: {message}"),
        });
    }

    /// Checks that `call` is allowed now; logs and fails otherwise.
    pub fn enter(&mut self, call: Call) -> Result<(), Status> {
        if call.allowed_in(self.state, self.interface) {
            Ok(())
        } else if self.state == State::Fatal {
            // No state change out of Fatal, and no new error state.
            self.log.push(LogRecord {
                status: Status::Error,
                category: "logStatusError",
                message: format!("{}: illegal call in state Fatal", call.name()),
            });
            Err(Status::Error)
        } else {
            let state = self.state.name();
            let why = match call.interface() {
                Some(other) if other != self.interface => format!(
                    " of a {} instance (a {} function)",
                    self.interface.name(),
                    other.name()
                ),
                _ => String::new(),
            };
            Err(self.fail(call, format!("illegal call in state {state}{why}")))
        }
    }

    pub fn set_debug_logging(&mut self, on: bool, categories: &[&str]) -> Status {
        if let Err(s) = self.enter(Call::SetDebugLogging) {
            return s;
        }
        let declared = &self.info.log_categories;
        let mut enabled = vec![categories.is_empty(); declared.len()];
        for c in categories {
            match declared.iter().position(|(n, _)| n == c) {
                Some(i) => enabled[i] = true,
                None => {
                    let names: Vec<_> = declared.iter().map(|(n, _)| *n).collect();
                    return self.fail(
                        Call::SetDebugLogging,
                        format!(
                            "unknown log category {c:?}: the categories are {}",
                            names.join(", ")
                        ),
                    );
                }
            }
        }
        self.logging_on = on;
        self.categories = enabled;
        self.debug(|| {
            format!(
                "fmi2SetDebugLogging: logging {}",
                if on { "on" } else { "off" }
            )
        });
        Status::Ok
    }

    pub fn setup_experiment(&mut self, start: f64, stop: Option<f64>) -> Status {
        if let Err(s) = self.enter(Call::SetupExperiment) {
            return s;
        }
        if !start.is_finite() {
            return self.fail(
                Call::SetupExperiment,
                format!("startTime = {start} is not finite"),
            );
        }
        if let Some(stop) = stop.filter(|stop| stop.is_nan() || *stop < start) {
            return self.fail(
                Call::SetupExperiment,
                format!("stopTime = {stop} must be a number >= startTime = {start}"),
            );
        }
        self.time = start;
        self.stop_time = stop.map(|stop| StopTime { stop, start });
        self.debug(|| format!("fmi2SetupExperiment: startTime = {start}, stopTime = {stop:?}"));
        Status::Ok
    }

    pub fn enter_initialization_mode(&mut self) -> Status {
        self.transition(Call::EnterInitializationMode, State::InitializationMode)
    }

    /// Builds the model from the current values if they changed since it was built.
    fn ensure_slave(&mut self, call: Call) -> Result<(), Status> {
        let built = built(&mut self.slave, &self.values).map(|_| ());
        built.map_err(|e| self.fail(call, e))
    }

    pub fn exit_initialization_mode(&mut self) -> Status {
        if let Err(s) = self.enter(Call::ExitInitializationMode) {
            return s;
        }
        if let Err(s) = self.ensure_slave(Call::ExitInitializationMode) {
            return s;
        }
        self.state = match self.interface {
            Interface::CoSimulation => State::StepComplete,
            Interface::ModelExchange => State::EventMode,
        };
        self.debug(|| "fmi2ExitInitializationMode".to_string());
        Status::Ok
    }

    /// fmi2FreeInstance: allowed in every state.
    pub fn free(&mut self) -> Status {
        if let Err(s) = self.enter(Call::FreeInstance) {
            return s;
        }
        self.debug(|| "fmi2FreeInstance".to_string());
        Status::Ok
    }

    pub fn terminate(&mut self) -> Status {
        self.transition(Call::Terminate, State::Terminated)
    }

    pub fn reset(&mut self) -> Status {
        if let Err(s) = self.enter(Call::Reset) {
            return s;
        }
        self.values = self.info.start_values();
        self.derivatives.iter_mut().for_each(|d| *d = 0.0);
        self.ramping = false;
        self.slave = None;
        self.time = 0.0;
        self.stop_time = None;
        self.state = State::Instantiated;
        self.debug(|| "fmi2Reset: start values restored".to_string());
        Status::Ok
    }

    pub fn do_step(&mut self, t: f64, h: f64) -> Status {
        let call = Call::DoStep;
        if let Err(s) = self.enter(call) {
            return s;
        }
        if !(h.is_finite() && h > 0.0) {
            return self.fail(
                call,
                format!("communicationStepSize = {h} is not allowed: it must be finite and > 0"),
            );
        }
        let tolerance = time_tolerance(t.abs().max(self.time.abs()), h);
        if !t.is_finite() || (t - self.time).abs() > tolerance {
            let now = self.time;
            return self.fail(
                call,
                format!(
                    "currentCommunicationPoint = {t} is not this FMU's time {now} \
                     (it can neither skip nor repeat time)"
                ),
            );
        }
        if let Some(StopTime { stop, .. }) = self.stop_time
            && t + h > self.stop_limit(h)
        {
            return self.fail(
                call,
                format!(
                    "the step from {t} over {h} s ends at {} s, past stopTime = {stop} s \
                     (fmi2SetupExperiment)",
                    t + h
                ),
            );
        }
        let slave = match built(&mut self.slave, &self.values) {
            Ok(slave) => slave,
            Err(e) => return self.fail(call, e),
        };
        if let Err(e) = slave.do_step(&self.values, &self.derivatives, h) {
            return self.fail(call, e);
        }
        // A ramped input ends the step at its end value; its derivative served this step.
        if self.ramping {
            for (v, d) in self.values.iter_mut().zip(self.derivatives.iter_mut()) {
                *v += *d * h;
                *d = 0.0;
            }
            self.ramping = false;
        }
        // The master's clock is the reference: the new time is its point plus the step.
        self.time = t + h;
        self.debug(|| format!("fmi2DoStep: {t} + {h} s"));
        Status::Ok
    }

    /// Checks that every value reference names a Real variable of the given causality.
    fn expect_causality(
        &mut self,
        call: Call,
        vrs: &[u32],
        causality: Causality,
    ) -> Result<(), Status> {
        self.lookup(call, vrs, BaseType::Real)?;
        for &vr in vrs {
            let v = &self.info.variables[vr as usize];
            if v.causality != causality {
                let msg = format!(
                    "{} (value reference {vr}) is not an {}",
                    v.name,
                    causality.name()
                );
                return Err(self.fail(call, msg));
            }
        }
        Ok(())
    }

    /// Only first derivatives are served (canInterpolateInputs, maxOutputDerivativeOrder = 1).
    /// Derivatives of the orders the description declares (maxOutputDerivativeOrder; this
    /// layer serves order 1 at most).
    fn expect_first_order(&mut self, call: Call, orders: &[i32]) -> Result<(), Status> {
        let max = self.info.capabilities.max_output_derivative_order.min(1);
        match orders.iter().find(|&&o| !(1..=max as i32).contains(&o)) {
            None => Ok(()),
            Some(o) => Err(self.fail(
                call,
                format!(
                    "derivative order {o} is not supported: orders 1 ... {max} \
                     (maxOutputDerivativeOrder = {max})"
                ),
            )),
        }
    }

    /// Refuses a call whose capability (`flag`, picked by `declared`) the description does
    /// not declare.
    pub fn require(
        &mut self,
        call: Call,
        flag: &str,
        declared: impl Fn(&Capabilities) -> bool,
    ) -> Result<(), Status> {
        if declared(&self.info.capabilities) {
            Ok(())
        } else {
            Err(self.fail(call, format!("not supported by this FMU ({flag} = false)")))
        }
    }

    /// Whether a log category of the description is enabled (false if it declares none such).
    fn category_enabled(&self, name: &str) -> bool {
        let declared = &self.info.log_categories;
        declared
            .iter()
            .position(|(n, _)| *n == name)
            .is_some_and(|k| self.categories[k])
    }

    /// fmi2SetRealInputDerivatives: the inputs ramp at these rates over the next step.
    pub fn set_input_derivatives(&mut self, vrs: &[u32], orders: &[i32], values: &[f64]) -> Status {
        let call = Call::SetRealInputDerivatives;
        if let Err(s) = self
            .enter(call)
            .and_then(|_| self.require(call, "canInterpolateInputs", |c| c.can_interpolate_inputs))
        {
            return s;
        }
        if let Err(s) = self
            .expect_causality(call, vrs, Causality::Input)
            .and_then(|_| self.expect_first_order(call, orders))
        {
            return s;
        }
        if let Some((vr, v)) = vrs.iter().zip(values).find(|(_, v)| !v.is_finite()) {
            let name = self.info.variables[*vr as usize].name;
            return self.fail(
                call,
                format!("the derivative of {name} = {v} is not finite"),
            );
        }
        for (&vr, &v) in vrs.iter().zip(values) {
            self.derivatives[vr as usize] = v;
            self.ramping |= v != 0.0;
        }
        self.debug(|| {
            format!(
                "fmi2SetRealInputDerivatives: {} input(s) ramp over the next step",
                vrs.len()
            )
        });
        Status::Ok
    }

    /// fmi2GetRealOutputDerivatives: the exact dy/dt at the communication point.
    pub fn get_output_derivatives(
        &mut self,
        vrs: &[u32],
        orders: &[i32],
        out: &mut [f64],
    ) -> Status {
        let call = Call::GetRealOutputDerivatives;
        if let Err(s) = self.enter(call) {
            return s;
        }
        if let Err(s) = self
            .expect_causality(call, vrs, Causality::Output)
            .and_then(|_| self.expect_first_order(call, orders))
        {
            return s;
        }
        let slave = match built(&mut self.slave, &self.values) {
            Ok(slave) => slave,
            Err(e) => return self.fail(call, e),
        };
        for (o, &vr) in out.iter_mut().zip(vrs) {
            *o = slave.output_derivative(vr as usize, &self.values, &self.derivatives);
        }
        match self.first_non_finite(vrs, out) {
            Some((name, v)) => self.not_finite(call, &format!("the derivative of {name}"), v),
            None => Status::Ok,
        }
    }

    /// fmi2GetDirectionalDerivative: d(unknowns) = (d unknowns / d knowns) d(knowns), with
    /// outputs as unknowns and inputs as knowns (Co-Simulation).
    pub fn directional_derivative(
        &mut self,
        unknowns: &[u32],
        knowns: &[u32],
        seed: &[f64],
        out: &mut [f64],
    ) -> Status {
        let call = Call::GetDirectionalDerivative;
        if let Err(s) = self.enter(call).and_then(|_| {
            self.require(call, "providesDirectionalDerivative", |c| {
                c.provides_directional_derivative
            })
        }) {
            return s;
        }
        if self.interface == Interface::ModelExchange {
            return self.me_directional_derivative(unknowns, knowns, seed, out);
        }
        if let Err(s) = self
            .expect_causality(call, unknowns, Causality::Output)
            .and_then(|_| self.expect_causality(call, knowns, Causality::Input))
        {
            return s;
        }
        let slave = match built(&mut self.slave, &self.values) {
            Ok(slave) => slave,
            Err(e) => return self.fail(call, e),
        };
        let values = &self.values;
        directional(out, unknowns, knowns, seed, |y, u| {
            slave.partial_derivative(y, u, values)
        });
        self.finite_directional(call, unknowns, out)
    }

    /// The end of both interfaces' directional derivatives: fmi2OK only for finite results.
    fn finite_directional(&mut self, call: Call, unknowns: &[u32], out: &[f64]) -> Status {
        match self.first_non_finite(unknowns, out) {
            Some((name, v)) => {
                self.not_finite(call, &format!("the directional derivative of {name}"), v)
            }
            None => Status::Ok,
        }
    }

    /// fmi2GetFMUstate: everything that makes this instance what it is.
    pub fn snapshot(&mut self) -> Result<Snapshot<S>, Status> {
        self.enter(Call::FmuState("fmi2GetFMUstate"))?;
        Ok(Snapshot {
            guid: self.info.guid.clone(),
            interface: self.interface,
            state: self.state,
            time: self.time,
            stop_time: self.stop_time,
            values: self.values.clone(),
            derivatives: self.derivatives.clone(),
            slave: self.slave.clone(),
        })
    }

    /// fmi2SetFMUstate: back to a snapshot, bit for bit. A snapshot of another model is
    /// refused and changes nothing.
    pub fn restore(&mut self, snapshot: &Snapshot<S>) -> Status {
        let call = Call::FmuState("fmi2SetFMUstate");
        if let Err(s) = self.enter(call) {
            return s;
        }
        if snapshot.guid != self.info.guid || snapshot.values.len() != self.values.len() {
            return self.fail(
                call,
                format!("the FMU state is of another model (GUID {})", snapshot.guid),
            );
        }
        if snapshot.interface != self.interface {
            let (theirs, ours) = (snapshot.interface.name(), self.interface.name());
            return self.fail(
                call,
                format!("the FMU state is of a {theirs} instance; this instance is {ours}"),
            );
        }
        self.state = snapshot.state;
        self.time = snapshot.time;
        self.stop_time = snapshot.stop_time;
        self.values.clone_from(&snapshot.values);
        self.derivatives.clone_from(&snapshot.derivatives);
        self.ramping = self.derivatives.iter().any(|d| *d != 0.0);
        self.slave.clone_from(&snapshot.slave);
        let (state, time) = (self.state.name(), self.time);
        self.debug(|| format!("fmi2SetFMUstate: restored to {state} at t = {time}"));
        Status::Ok
    }

    /// An optional function this FMU does not provide (its capability flag is false).
    pub fn unsupported(&mut self, call: Call, flag: &str) -> Status {
        if let Err(s) = self.enter(call) {
            return s;
        }
        self.fail(call, format!("not supported by this FMU ({flag})"))
    }
}
