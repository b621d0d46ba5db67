//! What a model provides to be served as an FMU: [`Model`]. The model sees typed values and
//! value references, never FMI calls, states or pointers.

use crate::fault::Fault;
use crate::state::Interface;
use crate::values::{InputRates, Values};
use crate::variables::{FmuInfo, Value, ValueReference};
use std::fmt;

/// Why a model could not do what was asked; the message names the offending value and what
/// is allowed. Nothing of the model has changed.
#[derive(Clone, Debug, PartialEq)]
pub enum ModelError {
    /// The request cannot be met (a value, a state, a step the model refuses): fmi2Error.
    Refused(String),
    /// The model cannot answer now, and the importer may retry otherwise (a shorter step, other
    /// states): fmi2Discard where the standard allows it (fmi2DoStep, whose instance then
    /// enters StepFailed; Model Exchange's evaluations), fmi2Error elsewhere.
    Discard(String),
}

impl ModelError {
    /// The message, without the call's name.
    pub fn message(&self) -> &str {
        match self {
            ModelError::Refused(m) | ModelError::Discard(m) => m,
        }
    }
}

impl fmt::Display for ModelError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.message())
    }
}

impl std::error::Error for ModelError {}

/// A message (a `String`, or the `&str` of a fixed one) is a refusal.
impl<T: Into<String>> From<T> for ModelError {
    fn from(message: T) -> ModelError {
        ModelError::Refused(message.into())
    }
}

impl From<ModelError> for Fault {
    fn from(e: ModelError) -> Fault {
        match e {
            ModelError::Refused(m) => Fault::Error(m),
            ModelError::Discard(m) => Fault::Discard(m),
        }
    }
}

/// What a model's methods answer.
pub type ModelResult<T> = Result<T, ModelError>;

/// A model served as an FMU: Co-Simulation, and Model Exchange where it also implements
/// [`ModelExchange`] and says so in [`Model::MODEL_EXCHANGE`].
/// Its Real outputs are computed on request; its Integer, Boolean and String variables are
/// parameters, inputs or discrete outputs (`discrete_outputs`), which the layer keeps.
/// A model finds its variables in `info` by name, once, in `check` and `new`.
pub trait Model: Sized + Clone + 'static {
    /// The FMU's fixed facts and table of variables.
    fn info() -> FmuInfo;
    /// Checks a complete set of values (parameters and inputs) as a whole. Returns warnings
    /// for a usable set, or an error that names the offending variable.
    fn check(info: &FmuInfo, values: &Values) -> ModelResult<Vec<String>>;
    /// Checks the start values set before initialization ends together with the rest
    /// (e.g. start values that another parameter overrides). Not asked afterwards:
    /// initialization, and Model Exchange's continuous states, write state values that need
    /// not satisfy a rule for what the user may set. By default every set passes.
    fn check_start(_info: &FmuInfo, _values: &Values) -> ModelResult<()> {
        Ok(())
    }
    /// The value another variable takes when `vr` is set to `value`, where the two are
    /// views of one setting (an Enumeration and a Boolean for importers that cannot set
    /// Enumerations): the set changes both, and a call that sets both must agree. By
    /// default no variable implies another.
    fn implied(
        _info: &FmuInfo,
        _vr: ValueReference,
        _value: &Value,
    ) -> Option<(ValueReference, Value)> {
        None
    }
    /// The model at the start time, for a set of values that passed `check`.
    fn new(info: &FmuInfo, values: &Values) -> ModelResult<Self>;
    /// Advances the model over the communication step [t, t + h] with the inputs in `values`,
    /// each changing at its rate in `rates`. On error nothing changes.
    fn do_step(&mut self, values: &Values, rates: &InputRates, t: f64, h: f64) -> ModelResult<()>;
    /// Co-Simulation with early return (FMI 3.0, Event Mode used): advances over at most
    /// [t, t + h] as `do_step` does, but stops at the first event strictly inside it (a
    /// contact switch, a sampling instant), so that the importer handles it in Event Mode.
    /// Returns the length stepped: h when no event came. On error nothing changes. By
    /// default the whole step.
    fn step_to_event(
        &mut self,
        values: &Values,
        rates: &InputRates,
        t: f64,
        h: f64,
    ) -> ModelResult<f64> {
        self.do_step(values, rates, t, h)?;
        Ok(h)
    }
    /// Co-Simulation in Event Mode at `time` (FMI 3.0): runs what is due at `time` (a sampled
    /// controller's instant) with the inputs in `values`, and returns the time of the next
    /// time event, if any; by default nothing is due.
    fn update_at_event(&mut self, _values: &Values, _time: f64) -> ModelResult<Option<f64>> {
        Ok(None)
    }
    /// The Real output `vr` for the current state and the inputs in `values` (computed on
    /// request, so that a master pays only for what it reads).
    fn output(&self, vr: ValueReference, values: &Values) -> f64;
    /// The time derivative of output `vr` for inputs changing at `rates`. Asked only of a
    /// model whose capabilities declare maxOutputDerivativeOrder >= 1; by default NaN.
    fn output_derivative(&self, _vr: ValueReference, _values: &Values, _rates: &InputRates) -> f64 {
        f64::NAN
    }
    /// The partial derivative of output `output` with respect to input `input` (its direct
    /// feed-through) at the current point. Asked only of a model whose capabilities declare
    /// providesDirectionalDerivative; by default NaN.
    fn partial_derivative(
        &self,
        _output: ValueReference,
        _input: ValueReference,
        _values: &Values,
    ) -> f64 {
        f64::NAN
    }
    /// Continues with changed tunable parameters (checked by `check`) from the current state.
    /// Asked only of a model with tunable parameters; by default refused.
    fn retune(&mut self, _info: &FmuInfo, _values: &Values) -> ModelResult<()> {
        Err(ModelError::Refused(
            "this model has no tunable parameters".to_string(),
        ))
    }
    /// The model's exact state as numbers, for serialised FMU states.
    fn save(&self) -> Vec<f64>;
    /// The model for `values` in a state from `save`, for an instance of `interface` at
    /// `time` (a model with a clock of its own accepts only a clock that a run of that
    /// interface reaches by then).
    fn restore(
        info: &FmuInfo,
        values: &Values,
        saved: &[f64],
        interface: Interface,
        time: f64,
    ) -> ModelResult<Self>;

    /// Initialization ends at `time` with the inputs in `values`: the model's clock starts
    /// (a sampled controller runs its first instant), or the model refuses a start it could
    /// not run from, changing nothing; by default nothing happens.
    fn start(&mut self, _values: &Values, _time: f64) -> ModelResult<()> {
        Ok(())
    }

    /// Values the model sets when initialization ends (its continuous states, where they
    /// start elsewhere than at their start values); by default none.
    fn initial_values(&self, _values: &Values) -> Vec<(ValueReference, Value)> {
        Vec::new()
    }

    /// The model's Boolean and Integer outputs (flags, counts), which the layer keeps: asked
    /// when initialization ends and after each step; by default none.
    fn discrete_outputs(&self, _values: &Values) -> Vec<(ValueReference, Value)> {
        Vec::new()
    }

    /// A message for the user about the inputs in `values` (logged as a warning, while the
    /// call answers as it would without it), asked after every call that takes inputs: at
    /// most one per call, so that the call without one (nearly all) builds no list; by
    /// default none.
    fn note(&mut self, _values: &Values) -> Option<String> {
        None
    }

    /// Model Exchange, where the model offers it: `Some(ModelExchangeCalls::of())`, which
    /// compiles only for a model that implements [`ModelExchange`]. By default the FMU
    /// offers Co-Simulation only, and its modelDescription says so.
    const MODEL_EXCHANGE: Option<ModelExchangeCalls<Self>> = None;
}

/// What a model that offers Model Exchange provides besides [`Model`]: the importer
/// integrates its continuous states.
pub trait ModelExchange: Model {
    /// The output or state derivative `vr` for the continuous states and inputs in `values`.
    fn continuous(&self, vr: ValueReference, values: &Values) -> f64;
    /// The partial derivative of an output or state derivative `unknown` with respect to a
    /// continuous state or an input `known`, at the point in `values`. Asked only of a model
    /// whose capabilities declare providesDirectionalDerivative.
    fn continuous_partial(
        &self,
        unknown: ValueReference,
        known: ValueReference,
        values: &Values,
    ) -> f64;
    /// The event indicators (`FmuInfo::event_indicators` of them) for the continuous states
    /// and inputs in `values`; by default none.
    fn event_indicators(&self, _values: &Values, _out: &mut [f64]) {}
    /// In Event Mode at `time`: updates the discrete state (a mode, a sampled controller's
    /// output) for the continuous states in `values`, and says what changed: the time of the
    /// next time event, and new values of the continuous states where the event reinitialises
    /// them (a bounce). By default there is no discrete state and nothing changes.
    fn update_discrete(&mut self, _values: &Values, _time: f64) -> DiscreteUpdate {
        DiscreteUpdate::default()
    }
}

/// What an event changed ([`ModelExchange::update_discrete`]).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct DiscreteUpdate {
    /// The time of the next time event, if any.
    pub next_time_event: Option<f64>,
    /// The continuous states after the event, all of them in [`FmuInfo::states`]' order,
    /// where the event changed them (the importer then restarts its integrator); `None`
    /// where it did not.
    pub continuous_states: Option<Vec<f64>>,
}

/// A [`ModelExchange`] model's methods, as the layer calls them for a [`Model`]: made only by
/// [`ModelExchangeCalls::of`], so that a model declares Model Exchange only by implementing it.
pub struct ModelExchangeCalls<S> {
    pub(crate) continuous: fn(&S, ValueReference, &Values) -> f64,
    pub(crate) continuous_partial: fn(&S, ValueReference, ValueReference, &Values) -> f64,
    pub(crate) event_indicators: fn(&S, &Values, &mut [f64]),
    pub(crate) update_discrete: fn(&mut S, &Values, f64) -> DiscreteUpdate,
}

impl<S: ModelExchange> ModelExchangeCalls<S> {
    /// The calls of `S`'s [`ModelExchange`].
    pub const fn of() -> Self {
        ModelExchangeCalls {
            continuous: S::continuous,
            continuous_partial: S::continuous_partial,
            event_indicators: S::event_indicators,
            update_discrete: S::update_discrete,
        }
    }
}

impl<S> Clone for ModelExchangeCalls<S> {
    fn clone(&self) -> Self {
        *self
    }
}

impl<S> Copy for ModelExchangeCalls<S> {}

/// `S`'s facts as the layer serves them: [`Model::info`], with Model Exchange declared exactly
/// when `S` implements it ([`Model::MODEL_EXCHANGE`]). What the modelDescription is written from.
pub fn info_of<S: Model>() -> FmuInfo {
    let mut info = S::info();
    info.model_exchange = S::MODEL_EXCHANGE.is_some();
    info
}
