//! The states of an instance, the calls whose answer depends on them, named independently of
//! an FMI version, and what a version's front end tells the instance about them
//! ([`Standard`]: its function names and its state machine, e.g. `fmi2::state_machine`).

/// A call's status, as the FMI standards number it (fmi2Status).
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum Status {
    /// fmi2OK.
    Ok = 0,
    /// fmi2Warning: done, with a message.
    Warning = 1,
    /// fmi2Discard: not done; the importer may retry otherwise.
    Discard = 2,
    /// fmi2Error: the call failed; the instance is in the Error state.
    Error = 3,
    /// fmi2Fatal: the instance is unusable.
    Fatal = 4,
}

/// Which interface an instance serves.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Interface {
    /// Model Exchange: the importer integrates.
    ModelExchange,
    /// Co-Simulation: the FMU steps itself.
    CoSimulation,
}

/// The states of an instance after instantiation (FMI 2.0's, sections 3.2.3 and 4.2.4).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum State {
    /// After instantiation: parameters and start values may be set.
    Instantiated,
    /// Initialization Mode.
    InitializationMode,
    /// Model Exchange only.
    EventMode,
    /// Model Exchange only.
    ContinuousTimeMode,
    /// Co-Simulation: between steps.
    StepComplete,
    /// Co-Simulation: after a discarded step.
    StepFailed,
    /// After fmi2Terminate.
    Terminated,
    /// After an error: only getters, reset and free.
    Error,
    /// After a fatal error: only free.
    Fatal,
}

use crate::variables::BaseType;

impl State {
    /// The state's name, for messages.
    pub fn name(self) -> &'static str {
        match self {
            State::Instantiated => "Instantiated",
            State::InitializationMode => "InitializationMode",
            State::EventMode => "EventMode",
            State::ContinuousTimeMode => "ContinuousTimeMode",
            State::StepComplete => "StepComplete",
            State::StepFailed => "StepFailed",
            State::Terminated => "Terminated",
            State::Error => "Error",
            State::Fatal => "Fatal",
        }
    }
}

/// Which FMU state function a call is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum StateCall {
    /// Get an FMU state.
    Get,
    /// Set an FMU state.
    Set,
    /// Free an FMU state.
    Free,
    /// The size of a serialised FMU state.
    SerializedSize,
    /// Serialise an FMU state.
    Serialize,
    /// Deserialise an FMU state.
    Deserialize,
}

/// The calls of an instance, by what they do (a front end names their C functions).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Call {
    /// Instantiate an instance.
    Instantiate,
    /// Switch logging and its categories.
    SetDebugLogging,
    /// Free the instance.
    FreeInstance,
    /// Set the start time, tolerance and stop time.
    SetupExperiment,
    /// Enter Initialization Mode.
    EnterInitializationMode,
    /// Leave Initialization Mode.
    ExitInitializationMode,
    /// Terminate the simulation.
    Terminate,
    /// Reset to the start values.
    Reset,
    /// Get values of one base type.
    GetValues(BaseType),
    /// Set values of one base type.
    SetValues(BaseType),
    /// An FMU state function.
    FmuState(StateCall),
    /// Partial derivatives times a seed.
    GetDirectionalDerivative,
    /// Co-Simulation: set the inputs' rates over the next step.
    SetRealInputDerivatives,
    /// Co-Simulation: the outputs' time derivatives.
    GetRealOutputDerivatives,
    /// Co-Simulation: one communication step.
    DoStep,
    /// Co-Simulation: cancel an asynchronous step.
    CancelStep,
    /// fmi2GetStatus (`None`) or the status of one base type.
    GetStatus(Option<BaseType>),
    /// Model Exchange: enter Event Mode.
    EnterEventMode,
    /// Model Exchange: update the discrete states at an event.
    NewDiscreteStates,
    /// Model Exchange: enter Continuous-Time Mode.
    EnterContinuousTimeMode,
    /// Model Exchange: an integrator step is completed.
    CompletedIntegratorStep,
    /// Model Exchange: set the time.
    SetTime,
    /// Model Exchange: set the continuous states.
    SetContinuousStates,
    /// Model Exchange: the event indicators.
    GetEventIndicators,
    /// Model Exchange: the continuous states.
    GetContinuousStates,
    /// Model Exchange: the state derivatives.
    GetDerivatives,
    /// Model Exchange: the states' nominal values.
    GetNominalsOfContinuousStates,
    /// FMI 3.0: the number of event indicators.
    GetNumberOfEventIndicators,
    /// FMI 3.0: the number of continuous states.
    GetNumberOfContinuousStates,
    /// FMI 3.0: enter Configuration Mode (structural parameters).
    EnterConfigurationMode,
    /// FMI 3.0: leave Configuration Mode.
    ExitConfigurationMode,
    /// FMI 3.0 Co-Simulation: leave Event Mode (or Initialization Mode) for Step Mode.
    EnterStepMode,
    /// FMI 3.0: the transposed partial derivatives times a seed.
    GetAdjointDerivative,
    /// FMI 3.0: get values of a type beyond the core's four: Int64 for enumerations, and the
    /// types no variable of this layer has.
    GetOther(OtherType),
    /// FMI 3.0: set values likewise.
    SetOther(OtherType),
    /// FMI 3.0: a function of a feature this layer does not serve: always refused.
    Unserved(Unserved),
}

/// FMI 3.0's value types beyond the core's four, and the clocks' quantities, by the get and
/// set functions that carry them (a byte, so that `Call` stays small on every call's path).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum OtherType {
    /// fmi3Get/SetFloat32.
    Float32,
    /// fmi3Get/SetInt8.
    Int8,
    /// fmi3Get/SetUInt8.
    UInt8,
    /// fmi3Get/SetInt16.
    Int16,
    /// fmi3Get/SetUInt16.
    UInt16,
    /// fmi3Get/SetUInt32.
    UInt32,
    /// fmi3Get/SetInt64 (enumerations).
    Int64,
    /// fmi3Get/SetUInt64.
    UInt64,
    /// fmi3Get/SetBinary.
    Binary,
    /// fmi3Get/SetClock.
    Clock,
    /// fmi3Get/SetIntervalDecimal.
    IntervalDecimal,
    /// fmi3Get/SetIntervalFraction.
    IntervalFraction,
    /// fmi3Get/SetShiftDecimal.
    ShiftDecimal,
    /// fmi3Get/SetShiftFraction.
    ShiftFraction,
}

/// FMI 3.0's functions of features this layer does not serve.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Unserved {
    /// fmi3GetNumberOfVariableDependencies.
    NumberOfVariableDependencies,
    /// fmi3GetVariableDependencies.
    VariableDependencies,
    /// fmi3EvaluateDiscreteStates (clocks).
    EvaluateDiscreteStates,
    /// fmi3ActivateModelPartition (Scheduled Execution).
    ActivateModelPartition,
}

impl Call {
    /// The interface a function belongs to; `None` for the functions common to both.
    pub fn interface(self) -> Option<Interface> {
        match self {
            Call::SetRealInputDerivatives
            | Call::GetRealOutputDerivatives
            | Call::DoStep
            | Call::CancelStep
            | Call::GetStatus(_) => Some(Interface::CoSimulation),
            Call::EnterEventMode
            | Call::NewDiscreteStates
            | Call::EnterContinuousTimeMode
            | Call::CompletedIntegratorStep
            | Call::SetTime
            | Call::SetContinuousStates
            | Call::GetEventIndicators
            | Call::GetContinuousStates
            | Call::GetDerivatives
            | Call::GetNominalsOfContinuousStates => Some(Interface::ModelExchange),
            _ => None,
        }
    }
}

/// What an FMI version's front end gives the version-neutral instance: the names of its C
/// functions and states (for messages), its state machine, and what its version adds.
#[derive(Clone, Copy)]
pub struct Standard {
    /// The major version (2 or 3): variables declared only for a later one are not in this
    /// one's table.
    pub version: u32,
    /// The C function that makes a call, e.g. "fmi2DoStep".
    pub function: fn(Call) -> &'static str,
    /// The interface a call belongs to in this version; `None` for the common ones.
    pub interface_of: fn(Call) -> Option<Interface>,
    /// The version's name of a state, for messages (FMI 3.0's Step Mode is StepComplete).
    pub state_name: fn(State) -> &'static str,
    /// Whether Co-Simulation has an Event Mode (FMI 3.0, when the importer asks for it).
    pub co_simulation_events: bool,
    /// Whether the description declares the continuous states' nominals, which
    /// GetNominalsOfContinuousStates then answers (FMI 2.0's FMUs answer 1).
    pub nominals: bool,
    /// The version's attribute of a capability, for messages (FMI 3.0 writes
    /// canGetAndSetFMUState where FMI 2.0 writes canGetAndSetFMUstate).
    pub attribute: fn(Capability) -> &'static str,
}

impl Standard {
    /// Whether the version's state machine allows a call in a state of an interface: the
    /// check of every call, so a direct call of the version's table (which the compiler can
    /// inline), not one through a function pointer as the names for messages are.
    #[inline]
    pub fn allows(&self, call: Call, state: State, interface: Interface) -> bool {
        if self.version >= 3 {
            crate::fmi3::state_machine::allows(call, state, interface)
        } else {
            crate::fmi2::state_machine::allows(call, state, interface)
        }
    }
}

/// An optional capability a call needs, named by what it offers (each version's description
/// spells its attribute its own way: [`Standard::attribute`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Capability {
    /// Getting, setting and freeing FMU states.
    GetAndSetFmuState,
    /// Serialising FMU states.
    SerializeFmuState,
    /// Directional (and, in FMI 3.0, adjoint) derivatives.
    DirectionalDerivative,
    /// Input derivatives (FMI 2.0 Co-Simulation).
    InterpolateInputs,
}

impl Capability {
    /// Whether `capabilities` declares it.
    pub fn declared(self, capabilities: &crate::variables::Capabilities) -> bool {
        match self {
            Capability::GetAndSetFmuState => capabilities.can_get_and_set_fmu_state,
            Capability::SerializeFmuState => capabilities.can_serialize_fmu_state,
            Capability::DirectionalDerivative => capabilities.provides_directional_derivative,
            Capability::InterpolateInputs => capabilities.can_interpolate_inputs,
        }
    }
}

impl State {
    /// The state's code in the serialised form.
    pub(crate) fn code(self) -> u8 {
        match self {
            State::Instantiated => 0,
            State::InitializationMode => 1,
            State::StepComplete => 2,
            State::StepFailed => 3,
            State::Terminated => 4,
            State::Error => 5,
            State::Fatal => 6,
            State::EventMode => 7,
            State::ContinuousTimeMode => 8,
        }
    }

    pub(crate) fn from_code(code: u8) -> Option<State> {
        [
            State::Instantiated,
            State::InitializationMode,
            State::StepComplete,
            State::StepFailed,
            State::Terminated,
            State::Error,
            State::Fatal,
            State::EventMode,
            State::ContinuousTimeMode,
        ]
        .into_iter()
        .find(|s| s.code() == code)
    }

    /// Whether an instance of `interface` of `standard` can be in this state with an FMU
    /// state taken (getting one is refused in Fatal), and whether it then has a model.
    pub(crate) fn reachable(
        self,
        interface: Interface,
        standard: &Standard,
    ) -> Option<ModelPresence> {
        use ModelPresence::*;
        match (self, interface) {
            (State::Instantiated | State::InitializationMode | State::Error, _) => Some(Either),
            (State::Terminated, _) => Some(Built),
            (State::StepComplete | State::StepFailed, Interface::CoSimulation) => Some(Built),
            (State::EventMode | State::ContinuousTimeMode, Interface::ModelExchange) => Some(Built),
            (State::EventMode, Interface::CoSimulation) if standard.co_simulation_events => {
                Some(Built)
            }
            _ => None,
        }
    }
}

/// Whether an instance in a state must have built its model.
#[derive(Clone, Copy, PartialEq)]
pub(crate) enum ModelPresence {
    Built,
    Either,
}

impl Interface {
    /// The interface's name, for messages.
    pub fn name(self) -> &'static str {
        match self {
            Interface::ModelExchange => "Model Exchange",
            Interface::CoSimulation => "Co-Simulation",
        }
    }
}
