//! The FMI 2.0 state machines as one table: which call the standard allows in which state of
//! which interface, and the C function of each call.

use crate::state::{Call, Capability, Interface, Standard, State, StateCall};
use crate::variables::BaseType;

/// What the FMI 2.0 front end tells an instance.
pub const FMI2: Standard = Standard {
    version: 2,
    function,
    interface_of: Call::interface,
    state_name: State::name,
    co_simulation_events: false,
    nominals: false,
    attribute,
};

/// FMI 2.0's attribute of a capability.
pub fn attribute(capability: Capability) -> &'static str {
    match capability {
        Capability::GetAndSetFmuState => "canGetAndSetFMUstate",
        Capability::SerializeFmuState => "canSerializeFMUstate",
        Capability::DirectionalDerivative => "providesDirectionalDerivative",
        Capability::InterpolateInputs => "canInterpolateInputs",
    }
}

/// The FMI 2.0 C function that makes `call`.
pub fn function(call: Call) -> &'static str {
    match call {
        Call::Instantiate => "fmi2Instantiate",
        Call::SetDebugLogging => "fmi2SetDebugLogging",
        Call::FreeInstance => "fmi2FreeInstance",
        Call::SetupExperiment => "fmi2SetupExperiment",
        Call::EnterInitializationMode => "fmi2EnterInitializationMode",
        Call::ExitInitializationMode => "fmi2ExitInitializationMode",
        Call::Terminate => "fmi2Terminate",
        Call::Reset => "fmi2Reset",
        Call::GetValues(t) => match t {
            BaseType::Real => "fmi2GetReal",
            BaseType::Integer => "fmi2GetInteger",
            BaseType::Boolean => "fmi2GetBoolean",
            BaseType::String => "fmi2GetString",
        },
        Call::SetValues(t) => match t {
            BaseType::Real => "fmi2SetReal",
            BaseType::Integer => "fmi2SetInteger",
            BaseType::Boolean => "fmi2SetBoolean",
            BaseType::String => "fmi2SetString",
        },
        Call::FmuState(f) => match f {
            StateCall::Get => "fmi2GetFMUstate",
            StateCall::Set => "fmi2SetFMUstate",
            StateCall::Free => "fmi2FreeFMUstate",
            StateCall::SerializedSize => "fmi2SerializedFMUstateSize",
            StateCall::Serialize => "fmi2SerializeFMUstate",
            StateCall::Deserialize => "fmi2DeSerializeFMUstate",
        },
        Call::GetStatus(t) => match t {
            None => "fmi2GetStatus",
            Some(BaseType::Real) => "fmi2GetRealStatus",
            Some(BaseType::Integer) => "fmi2GetIntegerStatus",
            Some(BaseType::Boolean) => "fmi2GetBooleanStatus",
            Some(BaseType::String) => "fmi2GetStringStatus",
        },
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
        // FMI 3.0's own calls: never allowed here, and so only named in a refusal.
        Call::GetNumberOfEventIndicators
        | Call::GetNumberOfContinuousStates
        | Call::EnterConfigurationMode
        | Call::ExitConfigurationMode
        | Call::EnterStepMode
        | Call::GetAdjointDerivative
        | Call::GetOther(_)
        | Call::SetOther(_)
        | Call::Unserved(_) => "(an FMI 3.0 function)",
    }
}

/// Whether the standard allows the call in `state` of an instance of `interface` (the
/// tables of sections 3.2.3 and 4.2.4, as the Reference FMUs encode them; a function of
/// the other interface is never allowed).
pub fn allows(call: Call, state: State, interface: Interface) -> bool {
    use State::*;
    if call.interface().is_some_and(|i| i != interface) {
        return false;
    }
    let any_but_fatal = state != Fatal;
    match call {
        Call::Instantiate | Call::FreeInstance => true,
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
        Call::SetValues(t) => {
            matches!(
                state,
                Instantiated | InitializationMode | EventMode | StepComplete
            ) || (state == ContinuousTimeMode && t == BaseType::Real)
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
        Call::CompletedIntegratorStep | Call::SetContinuousStates => state == ContinuousTimeMode,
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
        Call::GetNumberOfEventIndicators
        | Call::GetNumberOfContinuousStates
        | Call::EnterConfigurationMode
        | Call::ExitConfigurationMode
        | Call::EnterStepMode
        | Call::GetAdjointDerivative
        | Call::GetOther(_)
        | Call::SetOther(_)
        | Call::Unserved(_) => false,
    }
}
