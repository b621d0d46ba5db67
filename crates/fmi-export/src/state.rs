//! The states of an instance, the calls whose answer depends on them, named independently of
//! an FMI version, and what a version's front end tells the instance about them
//! ([`Standard`]: its function names and its state machine, e.g. `fmi2::state_machine`).

/// A call's status, as the FMI standards number it (fmi2Status).
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum Status {
    Ok = 0,
    Warning = 1,
    Discard = 2,
    Error = 3,
    Fatal = 4,
}

/// Which interface an instance serves.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Interface {
    ModelExchange,
    CoSimulation,
}

/// The states of an instance after instantiation (FMI 2.0's, sections 3.2.3 and 4.2.4).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum State {
    Instantiated,
    InitializationMode,
    /// Model Exchange only.
    EventMode,
    /// Model Exchange only.
    ContinuousTimeMode,
    StepComplete,
    StepFailed,
    Terminated,
    Error,
    Fatal,
}

use crate::variables::BaseType;

impl State {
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
    Get,
    Set,
    Free,
    SerializedSize,
    Serialize,
    Deserialize,
}

/// The calls of an instance, by what they do (a front end names their C functions).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Call {
    Instantiate,
    SetDebugLogging,
    FreeInstance,
    SetupExperiment,
    EnterInitializationMode,
    ExitInitializationMode,
    Terminate,
    Reset,
    GetValues(BaseType),
    SetValues(BaseType),
    FmuState(StateCall),
    GetDirectionalDerivative,
    SetRealInputDerivatives,
    GetRealOutputDerivatives,
    DoStep,
    CancelStep,
    /// fmi2GetStatus (`None`) or the status of one base type.
    GetStatus(Option<BaseType>),
    EnterEventMode,
    NewDiscreteStates,
    EnterContinuousTimeMode,
    CompletedIntegratorStep,
    SetTime,
    SetContinuousStates,
    GetEventIndicators,
    GetContinuousStates,
    GetDerivatives,
    GetNominalsOfContinuousStates,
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
/// functions (for messages) and its state machine.
#[derive(Clone, Copy)]
pub struct Standard {
    /// The C function that makes a call, e.g. "fmi2DoStep".
    pub function: fn(Call) -> &'static str,
    /// Whether the version's state machine allows a call in a state of an interface.
    pub allows: fn(Call, State, Interface) -> bool,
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

    /// Whether an instance of `interface` can be in this state with an FMU state taken
    /// (fmi2GetFMUstate is refused in Fatal), and whether it then has a model.
    pub(crate) fn reachable(self, interface: Interface) -> Option<ModelPresence> {
        use ModelPresence::*;
        match (self, interface) {
            (State::Instantiated | State::InitializationMode | State::Error, _) => Some(Either),
            (State::Terminated, _) => Some(Built),
            (State::StepComplete | State::StepFailed, Interface::CoSimulation) => Some(Built),
            (State::EventMode | State::ContinuousTimeMode, Interface::ModelExchange) => Some(Built),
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
    pub fn name(self) -> &'static str {
        match self {
            Interface::ModelExchange => "Model Exchange",
            Interface::CoSimulation => "Co-Simulation",
        }
    }
}
