//! One FMU instance: its state (checked against its FMI version's state machine, which the
//! front end gives as a `Standard`), the variable values and the log, in safe Rust. The C
//! functions of `fmi2::export` and `fmi3::export` only translate pointers to and from it.
//!
//! Every call goes through [`Instance::run`]: the state check once, then the call's body,
//! which returns `Result<Status, Fault>`; a fault becomes an fmi2Status and one log message
//! there. Reading and writing variables is in `access`, the Co-Simulation calls in
//! `co_simulation`, the Model Exchange calls in `model_exchange`.

mod access;
mod co_simulation;
pub use co_simulation::StepEnd;
mod model_exchange;

pub use crate::fault::{Fault, Outcome};
pub use crate::model::Model;
pub use crate::snapshot::Snapshot;
pub use crate::state::{Call, Interface, Standard, State, Status};
pub use crate::time::{ME_STOP_MARGIN, StopTime, TIME_ULPS};

use crate::state::Capability;
use crate::values::{InputRates, Values};
use crate::variables::{FmuInfo, ValueReference};

/// A message for the importer's logger.
#[derive(Clone, Debug, PartialEq)]
pub struct LogRecord {
    /// Its status: a warning, an error and so on.
    pub status: Status,
    /// Its log category (one of the description's).
    pub category: &'static str,
    /// The message, the call's name in front.
    pub message: String,
}

/// The log categories that an FMU of this layer declares unless it has its own reasons: the
/// layer logs into the first four (by status) and "logAll" (every call).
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

/// A directional derivative: out[k] = sum_j partial(unknowns[k], knowns[j]) seed[j].
fn directional(
    out: &mut [f64],
    unknowns: &[ValueReference],
    knowns: &[ValueReference],
    seed: &[f64],
    partial: impl Fn(ValueReference, ValueReference) -> f64,
) {
    for (o, &y) in out.iter_mut().zip(unknowns) {
        *o = knowns
            .iter()
            .zip(seed)
            .map(|(&x, &d)| partial(y, x) * d)
            .sum();
    }
}

/// Value references from the C array of a call.
pub fn value_references(vrs: &[u32]) -> Vec<ValueReference> {
    vrs.iter().map(|&v| ValueReference(v)).collect()
}

/// One instance of a model: its values, state, model and log, in safe Rust.
pub struct Instance<S: Model> {
    /// The instance name the importer gave.
    pub name: String,
    interface: Interface,
    /// The FMI version's function names and state machine.
    standard: Standard,
    /// Shared by every instance of this model and FMI version in the library.
    info: crate::shared::SharedInfo,
    state: State,
    values: Values,
    /// The rates of the inputs over the next step (fmi2SetRealInputDerivatives).
    rates: InputRates,
    /// Whether any rate is non-zero (the per-step fast path skips them).
    ramping: bool,
    model: Option<S>,
    time: f64,
    /// Model Exchange: the time of the last event (the start time after initialization), before
    /// which an importer's time never goes back (only an FMU state takes it back).
    event_time: f64,
    /// The stopTime of fmi2SetupExperiment, if defined: no step or time may pass it.
    stop_time: Option<StopTime>,
    logging_on: bool,
    /// Which of the description's log categories are enabled, in its order.
    categories: Vec<bool>,
    log: Vec<LogRecord>,
    /// The state derivatives, in the order of the states (from the table once:
    /// fmi2GetDerivatives runs at every right-hand-side evaluation of a solver).
    derivative_vrs: Vec<ValueReference>,
    /// FMI 3.0 Co-Simulation: what the importer asked for at instantiation.
    events: EventUse,
}

/// FMI 3.0 Co-Simulation: whether the importer uses Event Mode, and lets a step return early
/// at an event (both false in FMI 2.0, and in Model Exchange, whose events are the importer's).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct EventUse {
    /// eventModeUsed: the importer handles the FMU's events in Event Mode.
    pub event_mode_used: bool,
    /// earlyReturnAllowed: a step may end before its end time.
    pub early_return_allowed: bool,
}

impl EventUse {
    /// Whether a step stops at its first event for the importer's Event Mode: only with both.
    pub fn returns_at_events(self) -> bool {
        self.event_mode_used && self.early_return_allowed
    }
}

impl<S: Model> Instance<S> {
    /// An instance of `S` in state Instantiated, with the start values, for the version's `standard`.
    pub fn new(name: &str, interface: Interface, logging_on: bool, standard: Standard) -> Self {
        let info = crate::shared::SharedInfo::of::<S>(standard.version);
        let values = Values::start(&info);
        let rates = InputRates::hold(&info);
        let categories = vec![true; info.log_categories.len()];
        let derivative_vrs = info.derivatives();
        let mut instance = Instance {
            name: name.to_string(),
            interface,
            standard,
            state: State::Instantiated,
            rates,
            ramping: false,
            values,
            info,
            model: None,
            time: 0.0,
            event_time: f64::NEG_INFINITY,
            stop_time: None,
            logging_on,
            categories,
            log: Vec::new(),
            derivative_vrs,
            events: EventUse::default(),
        };
        instance.debug(Call::Instantiate, || ": instantiated".to_string());
        instance
    }

    /// FMI 3.0 Co-Simulation: takes the importer's eventModeUsed and earlyReturnAllowed.
    pub fn use_events(&mut self, events: EventUse) {
        self.events = events;
    }

    /// What the importer asked for at instantiation (FMI 3.0 Co-Simulation).
    pub fn events(&self) -> EventUse {
        self.events
    }

    /// The FMI version's function names and state machine.
    pub fn standard(&self) -> &Standard {
        &self.standard
    }

    /// The version's name of the current state, for messages.
    pub fn state_name(&self) -> &'static str {
        (self.standard.state_name)(self.state)
    }

    /// The FMU's facts.
    pub fn info(&self) -> &FmuInfo {
        &self.info
    }

    /// The state of the state machine.
    pub fn state(&self) -> State {
        self.state
    }

    /// The interface the instance serves.
    pub fn interface(&self) -> Interface {
        self.interface
    }

    /// The instance's time \[s\].
    pub fn time(&self) -> f64 {
        self.time
    }

    /// The C function of `call` in this instance's FMI version, for messages.
    pub fn function(&self, call: Call) -> &'static str {
        (self.standard.function)(call)
    }

    /// Takes the messages queued since the last call.
    pub fn take_log(&mut self) -> Vec<LogRecord> {
        std::mem::take(&mut self.log)
    }

    /// Whether the log holds messages (most calls log none).
    pub fn has_log(&self) -> bool {
        !self.log.is_empty()
    }

    /// Runs one call: checks once that the state allows it, then runs `body`. A fault is
    /// logged under the call's name and answered: fmi2Error (and the Error state) or
    /// fmi2Discard (nothing changed).
    pub fn run(&mut self, call: Call, body: impl FnOnce(&mut Self) -> Outcome) -> Status {
        if let Err(status) = self.enter(call) {
            return status;
        }
        match body(self) {
            Ok(status) => status,
            Err(Fault::Error(message)) => self.fail(call, message),
            Err(Fault::Discard(message)) => self.discard(call, message),
        }
    }

    /// Logs `call`'s C name followed by `detail` at logAll; neither is formed unless that
    /// category is on.
    fn debug(&mut self, call: Call, detail: impl FnOnce() -> String) {
        if self.logging_on && self.category_enabled("logAll") {
            let message = format!("{}{}", self.function(call), detail());
            self.log.push(LogRecord {
                status: Status::Ok,
                category: "logAll",
                message,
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
            message: format!("{}: {message}", self.function(call)),
        });
        if self.state != State::Fatal {
            self.state = State::Error;
        }
        Status::Error
    }

    /// Logs why a call could not answer, without an error state, and returns fmi2Discard.
    fn discard(&mut self, call: Call, message: impl std::fmt::Display) -> Status {
        self.log.push(LogRecord {
            status: Status::Discard,
            category: "logStatusDiscard",
            message: format!("{}: {message}", self.function(call)),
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
    fn enter(&mut self, call: Call) -> Result<(), Status> {
        if self.standard.allows(call, self.state, self.interface) {
            Ok(())
        } else if self.state == State::Fatal {
            // No state change out of Fatal, and no new error state.
            self.log.push(LogRecord {
                status: Status::Error,
                category: "logStatusError",
                message: format!("{}: illegal call in state Fatal", self.function(call)),
            });
            Err(Status::Error)
        } else {
            let state = self.state_name();
            let why = match (self.standard.interface_of)(call) {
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

    /// Refuses a call whose capability the description does not declare, naming the
    /// version's attribute.
    pub fn require(&self, capability: Capability) -> Outcome {
        if capability.declared(&self.info.capabilities) {
            Ok(Status::Ok)
        } else {
            Err(Fault::Error(format!(
                "not supported by this FMU ({} = false)",
                (self.standard.attribute)(capability)
            )))
        }
    }

    /// Logs the model's note on its inputs as a warning (the call's status is its own).
    fn take_notes(&mut self, call: Call) {
        if let Some(note) = self.model.as_mut().and_then(|m| m.note(&self.values)) {
            self.warn(format!("{}: {note}", self.function(call)));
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

    /// The model, built from the values if it is not yet (or not since they changed).
    fn model(&mut self) -> Result<&mut S, Fault> {
        if self.model.is_none() {
            self.model = Some(S::new(&self.info, &self.values)?);
        }
        self.model
            .as_mut()
            .ok_or_else(|| Fault::error("the model could not be built"))
    }

    /// fmi2SetDebugLogging.
    pub fn set_debug_logging(&mut self, on: bool, categories: &[&str]) -> Outcome {
        let declared = &self.info.log_categories;
        let mut enabled = vec![categories.is_empty(); declared.len()];
        for c in categories {
            match declared.iter().position(|(n, _)| n == c) {
                Some(i) => enabled[i] = true,
                None => {
                    let names: Vec<_> = declared.iter().map(|(n, _)| *n).collect();
                    return Err(Fault::Error(format!(
                        "unknown log category {c:?}: the categories are {}",
                        names.join(", ")
                    )));
                }
            }
        }
        self.logging_on = on;
        self.categories = enabled;
        self.debug(Call::SetDebugLogging, || {
            format!(": logging {}", if on { "on" } else { "off" })
        });
        Ok(Status::Ok)
    }

    /// fmi2SetupExperiment.
    pub fn setup_experiment(&mut self, start: f64, stop: Option<f64>) -> Outcome {
        if !start.is_finite() {
            return Err(Fault::Error(format!("startTime = {start:?} is not finite")));
        }
        if let Some(stop) = stop.filter(|stop| stop.is_nan() || *stop < start) {
            return Err(Fault::Error(format!(
                "stopTime = {stop:?} must be a number >= startTime = {start:?}"
            )));
        }
        self.time = start;
        self.event_time = start;
        self.stop_time = stop.map(|stop| StopTime { stop, start });
        self.debug(Call::SetupExperiment, || {
            format!(": startTime = {start:?}, stopTime = {stop:?}")
        });
        Ok(Status::Ok)
    }

    /// A call without arguments that only moves the state machine.
    pub fn transition(&mut self, call: Call, to: State) -> Outcome {
        self.state = to;
        self.debug(call, String::new);
        Ok(Status::Ok)
    }

    /// fmi2ExitInitializationMode: the model is built from the values set until now, and
    /// sets the values it starts from.
    pub fn exit_initialization_mode(&mut self) -> Outcome {
        self.model()?;
        if let Some(model) = &mut self.model {
            model.start(&self.values, self.time)?;
            for (vr, value) in model.initial_values(&self.values) {
                self.values.set(vr, value);
            }
            for (vr, value) in model.discrete_outputs(&self.values) {
                self.values.set(vr, value);
            }
        }
        self.take_notes(Call::ExitInitializationMode);
        self.state = match self.interface {
            Interface::CoSimulation if self.events.event_mode_used => State::EventMode,
            Interface::CoSimulation => State::StepComplete,
            Interface::ModelExchange => State::EventMode,
        };
        self.debug(Call::ExitInitializationMode, String::new);
        Ok(Status::Ok)
    }

    /// fmi2FreeInstance: allowed in every state.
    pub fn free(&mut self) -> Outcome {
        self.debug(Call::FreeInstance, String::new);
        Ok(Status::Ok)
    }

    /// fmi2Reset: back to the start values, as instantiated.
    pub fn reset(&mut self) -> Outcome {
        self.values = Values::start(&self.info);
        self.rates = InputRates::hold(&self.info);
        self.ramping = false;
        self.model = None;
        self.time = 0.0;
        self.event_time = f64::NEG_INFINITY;
        self.stop_time = None;
        self.state = State::Instantiated;
        self.debug(Call::Reset, || ": start values restored".to_string());
        Ok(Status::Ok)
    }

    /// fmi2GetFMUstate: everything that makes this instance what it is.
    pub fn snapshot(&self) -> Snapshot<S> {
        Snapshot {
            guid: self.info.guid.clone(),
            interface: self.interface,
            state: self.state,
            time: self.time,
            stop_time: self.stop_time,
            values: self.values.clone(),
            rates: self.rates.clone(),
            model: self.model.clone(),
        }
    }

    /// fmi2SetFMUstate: back to a snapshot, bit for bit. A snapshot of another model or
    /// interface is refused and changes nothing.
    pub fn restore(&mut self, snapshot: &Snapshot<S>) -> Outcome {
        if snapshot.guid != self.info.guid || snapshot.values.len() != self.values.len() {
            return Err(Fault::Error(format!(
                "the FMU state is of another model (GUID {})",
                snapshot.guid
            )));
        }
        if snapshot.interface != self.interface {
            let (theirs, ours) = (snapshot.interface.name(), self.interface.name());
            return Err(Fault::Error(format!(
                "the FMU state is of a {theirs} instance; this instance is {ours}"
            )));
        }
        if self.interface == Interface::CoSimulation
            && snapshot.state == State::EventMode
            && !self.events.event_mode_used
        {
            return Err(Fault::error(
                "the FMU state is in Event Mode, which this instance does not use \
                 (eventModeUsed = false at instantiation)",
            ));
        }
        self.state = snapshot.state;
        self.time = snapshot.time;
        // The snapshot does not hold its last event: its own time bounds the time from below.
        self.event_time = snapshot.time;
        self.stop_time = snapshot.stop_time;
        self.values.clone_from(&snapshot.values);
        self.rates.clone_from(&snapshot.rates);
        self.ramping = self.rates.any();
        self.model.clone_from(&snapshot.model);
        let (state, time) = (self.state_name(), self.time);
        self.debug(Call::FmuState(crate::state::StateCall::Set), || {
            format!(": restored to {state} at t = {time}")
        });
        Ok(Status::Ok)
    }

    /// An optional function this FMU does not provide (its capability flag is false).
    pub fn unsupported(&mut self, flag: &str) -> Outcome {
        Err(Fault::Error(format!("not supported by this FMU ({flag})")))
    }
}
