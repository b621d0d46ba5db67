//! The FMI 2.0 state machines: the states, the functions whose calls depend on them, and
//! which call the standard allows in which state of which interface.

/// fmi2Status, as this layer returns it.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum Status {
    Ok = 0,
    Warning = 1,
    Discard = 2,
    Error = 3,
    Fatal = 4,
}

/// Which interface an instance serves (the fmuType of fmi2Instantiate).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Interface {
    ModelExchange,
    CoSimulation,
}

/// The states of the FMI 2.0 state machines (sections 3.2.3 and 4.2.4) after instantiation.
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

/// The FMI functions whose calls depend on the state.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Call {
    SetDebugLogging,
    FreeInstance,
    SetupExperiment,
    EnterInitializationMode,
    ExitInitializationMode,
    Terminate,
    Reset,
    GetValues(&'static str),
    SetValues(&'static str),
    FmuState(&'static str),
    GetDirectionalDerivative,
    SetRealInputDerivatives,
    GetRealOutputDerivatives,
    DoStep,
    CancelStep,
    GetStatus(&'static str),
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
    pub fn name(self) -> &'static str {
        match self {
            Call::SetDebugLogging => "fmi2SetDebugLogging",
            Call::FreeInstance => "fmi2FreeInstance",
            Call::SetupExperiment => "fmi2SetupExperiment",
            Call::EnterInitializationMode => "fmi2EnterInitializationMode",
            Call::ExitInitializationMode => "fmi2ExitInitializationMode",
            Call::Terminate => "fmi2Terminate",
            Call::Reset => "fmi2Reset",
            Call::GetValues(f) | Call::SetValues(f) | Call::FmuState(f) | Call::GetStatus(f) => f,
            Call::GetDirectionalDerivative => "fmi2GetDirectionalDerivative",
            Call::SetRealInputDerivatives => "fmi2SetRealInputDerivatives",
            Call::GetRealOutputDerivatives => "fmi2GetRealOutputDerivatives",
            Call::DoStep => "fmi2DoStep",
            Call::CancelStep => "fmi2CancelStep",
            Call::EnterEventMode => "fmi2EnterEventMode",
            Call::NewDiscreteStates => "fmi2NewDiscreteStates",
            Call::EnterContinuousTimeMode => "fmi2EnterContinuousTimeMode",
            Call::CompletedIntegratorStep => "fmi2CompletedIntegratorStep",
            Call::SetTime => "fmi2SetTime",
            Call::SetContinuousStates => "fmi2SetContinuousStates",
            Call::GetEventIndicators => "fmi2GetEventIndicators",
            Call::GetContinuousStates => "fmi2GetContinuousStates",
            Call::GetDerivatives => "fmi2GetDerivatives",
            Call::GetNominalsOfContinuousStates => "fmi2GetNominalsOfContinuousStates",
        }
    }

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

    /// Whether the standard allows the call in `state` of an instance of `interface` (the
    /// tables of sections 3.2.3 and 4.2.4, as the Reference FMUs encode them; a function of
    /// the other interface is never allowed).
    pub fn allowed_in(self, state: State, interface: Interface) -> bool {
        use State::*;
        if self.interface().is_some_and(|i| i != interface) {
            return false;
        }
        let any_but_fatal = state != Fatal;
        match self {
            Call::FreeInstance => true,
            Call::SetDebugLogging | Call::Reset | Call::FmuState(_) => any_but_fatal,
            Call::SetupExperiment | Call::EnterInitializationMode => state == Instantiated,
            Call::ExitInitializationMode => state == InitializationMode,
            Call::Terminate => matches!(
                state,
                EventMode | ContinuousTimeMode | StepComplete | StepFailed
            ),
            Call::GetValues(_) | Call::GetDirectionalDerivative => matches!(
                state,
                InitializationMode
                    | EventMode
                    | ContinuousTimeMode
                    | StepComplete
                    | StepFailed
                    | Terminated
                    | Error
            ),
            // In Continuous-Time Mode only fmi2SetReal, of continuous inputs (the variable
            // rule is the instance's): Integer, Boolean and String change at events only.
            Call::SetValues(f) => {
                matches!(
                    state,
                    Instantiated | InitializationMode | EventMode | StepComplete
                ) || (state == ContinuousTimeMode && f == "fmi2SetReal")
            }
            Call::SetRealInputDerivatives => {
                matches!(state, Instantiated | InitializationMode | StepComplete)
            }
            Call::GetRealOutputDerivatives => {
                matches!(state, StepComplete | StepFailed | Terminated | Error)
            }
            Call::DoStep => state == StepComplete,
            Call::CancelStep => false,
            Call::GetStatus(_) => matches!(state, StepComplete | StepFailed | Terminated),
            Call::EnterEventMode | Call::SetTime => matches!(state, EventMode | ContinuousTimeMode),
            Call::NewDiscreteStates | Call::EnterContinuousTimeMode => state == EventMode,
            Call::CompletedIntegratorStep | Call::SetContinuousStates => {
                state == ContinuousTimeMode
            }
            Call::GetEventIndicators | Call::GetContinuousStates => {
                matches!(
                    state,
                    InitializationMode | EventMode | ContinuousTimeMode | Terminated | Error
                )
            }
            Call::GetDerivatives => {
                matches!(state, EventMode | ContinuousTimeMode | Terminated | Error)
            }
            Call::GetNominalsOfContinuousStates => {
                matches!(
                    state,
                    Instantiated | EventMode | ContinuousTimeMode | Terminated | Error
                )
            }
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
