//! What a model provides to be served as an FMU: [`Slave`]. The model sees typed values and
//! value references, never FMI calls, states or pointers.

use crate::state::Interface;
use crate::values::{InputRates, Values};
use crate::variables::{FmuInfo, Value, ValueReference};

/// A model served as an FMI 2.0 FMU (Co-Simulation, and Model Exchange if its info says so).
/// Its Real outputs are computed on request; its Integer, Boolean and String variables are
/// parameters, inputs or discrete outputs (`discrete_outputs`), which the layer keeps.
/// A model finds its variables in `info` by name, once, in `check` and `new`.
pub trait Slave: Sized + Clone {
    /// The FMU's fixed facts and table of variables.
    fn info() -> FmuInfo;
    /// Checks a complete set of values (parameters and inputs) as a whole. Returns warnings
    /// for a usable set, or an error that names the offending variable.
    fn check(info: &FmuInfo, values: &Values) -> Result<Vec<String>, String>;
    /// Checks the start values set before initialization ends together with the rest
    /// (e.g. start values that another parameter overrides). Not asked afterwards:
    /// initialization, and Model Exchange's continuous states, write state values that need
    /// not satisfy a rule for what the user may set. By default every set passes.
    fn check_start(_info: &FmuInfo, _values: &Values) -> Result<(), String> {
        Ok(())
    }
    /// The model at the start time, for a set of values that passed `check`.
    fn new(info: &FmuInfo, values: &Values) -> Result<Self, String>;
    /// Advances the model over the communication step [t, t + h] with the inputs in `values`,
    /// each changing at its rate in `rates`. On error nothing changes.
    fn do_step(
        &mut self,
        values: &Values,
        rates: &InputRates,
        t: f64,
        h: f64,
    ) -> Result<(), String>;
    /// The Real output `vr` for the current state and the inputs in `values` (computed on
    /// request, so that a master pays only for what it reads).
    fn output(&self, vr: ValueReference, values: &Values) -> f64;
    /// The time derivative of output `vr` for inputs changing at `rates`.
    fn output_derivative(&self, vr: ValueReference, values: &Values, rates: &InputRates) -> f64;
    /// The partial derivative of output `output` with respect to input `input` (its direct
    /// feed-through) at the current point.
    fn partial_derivative(
        &self,
        output: ValueReference,
        input: ValueReference,
        values: &Values,
    ) -> f64;
    /// Continues with changed tunable parameters (checked by `check`) from the current state.
    fn retune(&mut self, info: &FmuInfo, values: &Values) -> Result<(), String>;
    /// Model Exchange: the output or state derivative `vr` for the continuous states and
    /// inputs in `values`.
    fn continuous(&self, vr: ValueReference, values: &Values) -> f64;
    /// Model Exchange: the partial derivative of an output or state derivative with respect
    /// to a continuous state or an input, at the point in `values`.
    fn continuous_partial(
        &self,
        unknown: ValueReference,
        known: ValueReference,
        values: &Values,
    ) -> f64;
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
    ) -> Result<Self, String>;

    /// Initialization ends at `time` with the inputs in `values`: the model's clock starts
    /// (a sampled controller runs its first instant), or the model refuses a start it could
    /// not run from, changing nothing; by default nothing happens.
    fn start(&mut self, _values: &Values, _time: f64) -> Result<(), String> {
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

    /// Messages for the user about the inputs in `values` (logged as warnings, while the
    /// call answers as it would without them); by default none.
    fn notes(&mut self, _values: &Values) -> Vec<String> {
        Vec::new()
    }

    /// Model Exchange: the event indicators (`FmuInfo::event_indicators` of them) for the
    /// continuous states and inputs in `values`; by default none.
    fn event_indicators(&self, _values: &Values, _out: &mut [f64]) {}

    /// Model Exchange, in Event Mode at `time`: updates the discrete state (a mode, a sampled
    /// controller's output) for the continuous states in `values`, and returns the time of
    /// the next time event, if any; by default there is no discrete state.
    fn update_discrete(&mut self, _values: &Values, _time: f64) -> Option<f64> {
        None
    }
}
