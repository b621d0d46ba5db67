//! The FMI 3.0 state machines of Model Exchange and Co-Simulation as one table (sections
//! 3.2 and 4.2 of the standard; Scheduled Execution is not served): which call is allowed in
//! which state, the interface each call belongs to, and the C function of each call.
//!
//! The core's states carry FMI 3.0's modes: StepComplete is Step Mode, StepFailed is the
//! state after a discarded step, EventMode serves both interfaces (Co-Simulation's only
//! when the importer uses it). Configuration Mode is never entered: these FMUs have no
//! structural parameters.

use crate::state::{Call, Capability, Interface, OtherType, Standard, State, StateCall, Unserved};
use crate::variables::BaseType;

/// What the FMI 3.0 front end tells an instance.
pub const FMI3: Standard = Standard {
    version: 3,
    function,
    interface_of,
    state_name,
    co_simulation_events: true,
    nominals: true,
    attribute,
};

/// FMI 3.0's attribute of a capability (FMI 3.0 has no input derivatives: the one FMI 2.0
/// name is kept for it).
pub fn attribute(capability: Capability) -> &'static str {
    match capability {
        Capability::GetAndSetFmuState => "canGetAndSetFMUState",
        Capability::SerializeFmuState => "canSerializeFMUState",
        Capability::DirectionalDerivative => "providesDirectionalDerivatives",
        Capability::InterpolateInputs => "canInterpolateInputs",
    }
}

/// FMI 3.0's name of a state.
pub fn state_name(state: State) -> &'static str {
    match state {
        State::StepComplete => "StepMode",
        State::StepFailed => "StepDiscarded",
        other => other.name(),
    }
}

/// The FMI 3.0 C function that makes `call`.
pub fn function(call: Call) -> &'static str {
    match call {
        Call::Instantiate => "fmi3Instantiate",
        Call::SetDebugLogging => "fmi3SetDebugLogging",
        Call::FreeInstance => "fmi3FreeInstance",
        // FMI 3.0 passes the experiment to fmi3EnterInitializationMode.
        Call::SetupExperiment | Call::EnterInitializationMode => "fmi3EnterInitializationMode",
        Call::ExitInitializationMode => "fmi3ExitInitializationMode",
        Call::Terminate => "fmi3Terminate",
        Call::Reset => "fmi3Reset",
        Call::GetValues(t) => match t {
            BaseType::Real => "fmi3GetFloat64",
            BaseType::Integer => "fmi3GetInt32",
            BaseType::Boolean => "fmi3GetBoolean",
            BaseType::String => "fmi3GetString",
        },
        Call::SetValues(t) => match t {
            BaseType::Real => "fmi3SetFloat64",
            BaseType::Integer => "fmi3SetInt32",
            BaseType::Boolean => "fmi3SetBoolean",
            BaseType::String => "fmi3SetString",
        },
        Call::FmuState(f) => match f {
            StateCall::Get => "fmi3GetFMUState",
            StateCall::Set => "fmi3SetFMUState",
            StateCall::Free => "fmi3FreeFMUState",
            StateCall::SerializedSize => "fmi3SerializedFMUStateSize",
            StateCall::Serialize => "fmi3SerializeFMUState",
            StateCall::Deserialize => "fmi3DeserializeFMUState",
        },
        Call::GetDirectionalDerivative => "fmi3GetDirectionalDerivative",
        Call::GetAdjointDerivative => "fmi3GetAdjointDerivative",
        Call::GetRealOutputDerivatives => "fmi3GetOutputDerivatives",
        Call::DoStep => "fmi3DoStep",
        Call::EnterEventMode => "fmi3EnterEventMode",
        Call::NewDiscreteStates => "fmi3UpdateDiscreteStates",
        Call::EnterContinuousTimeMode => "fmi3EnterContinuousTimeMode",
        Call::CompletedIntegratorStep => "fmi3CompletedIntegratorStep",
        Call::SetTime => "fmi3SetTime",
        Call::SetContinuousStates => "fmi3SetContinuousStates",
        Call::GetEventIndicators => "fmi3GetEventIndicators",
        Call::GetContinuousStates => "fmi3GetContinuousStates",
        Call::GetDerivatives => "fmi3GetContinuousStateDerivatives",
        Call::GetNominalsOfContinuousStates => "fmi3GetNominalsOfContinuousStates",
        Call::GetNumberOfEventIndicators => "fmi3GetNumberOfEventIndicators",
        Call::GetNumberOfContinuousStates => "fmi3GetNumberOfContinuousStates",
        Call::EnterConfigurationMode => "fmi3EnterConfigurationMode",
        Call::ExitConfigurationMode => "fmi3ExitConfigurationMode",
        Call::EnterStepMode => "fmi3EnterStepMode",
        Call::GetOther(t) => other(t, true),
        Call::SetOther(t) => other(t, false),
        Call::Unserved(u) => match u {
            Unserved::NumberOfVariableDependencies => "fmi3GetNumberOfVariableDependencies",
            Unserved::VariableDependencies => "fmi3GetVariableDependencies",
            Unserved::EvaluateDiscreteStates => "fmi3EvaluateDiscreteStates",
            Unserved::ActivateModelPartition => "fmi3ActivateModelPartition",
        },
        // FMI 2.0's own calls: never allowed here, and so only named in a refusal.
        Call::SetRealInputDerivatives | Call::CancelStep | Call::GetStatus(_) => {
            "(an FMI 2.0 function)"
        }
    }
}

/// The get (`get`) or set function of a type beyond the core's four.
fn other(t: OtherType, get: bool) -> &'static str {
    use OtherType::*;
    let (g, s) = match t {
        Float32 => ("fmi3GetFloat32", "fmi3SetFloat32"),
        Int8 => ("fmi3GetInt8", "fmi3SetInt8"),
        UInt8 => ("fmi3GetUInt8", "fmi3SetUInt8"),
        Int16 => ("fmi3GetInt16", "fmi3SetInt16"),
        UInt16 => ("fmi3GetUInt16", "fmi3SetUInt16"),
        UInt32 => ("fmi3GetUInt32", "fmi3SetUInt32"),
        Int64 => ("fmi3GetInt64", "fmi3SetInt64"),
        UInt64 => ("fmi3GetUInt64", "fmi3SetUInt64"),
        Binary => ("fmi3GetBinary", "fmi3SetBinary"),
        Clock => ("fmi3GetClock", "fmi3SetClock"),
        IntervalDecimal => ("fmi3GetIntervalDecimal", "fmi3SetIntervalDecimal"),
        IntervalFraction => ("fmi3GetIntervalFraction", "fmi3SetIntervalFraction"),
        ShiftDecimal => ("fmi3GetShiftDecimal", "fmi3SetShiftDecimal"),
        ShiftFraction => ("fmi3GetShiftFraction", "fmi3SetShiftFraction"),
    };
    if get { g } else { s }
}

/// The interface an FMI 3.0 call belongs to; `None` for the calls of both (Event Mode and
/// the counts serve Co-Simulation too).
pub fn interface_of(call: Call) -> Option<Interface> {
    match call {
        Call::EnterStepMode | Call::GetRealOutputDerivatives | Call::DoStep => {
            Some(Interface::CoSimulation)
        }
        Call::EnterContinuousTimeMode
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

/// The states from Initialization Mode on in which values and derivatives can be got.
fn gettable(state: State) -> bool {
    use State::*;
    matches!(
        state,
        InitializationMode
            | EventMode
            | ContinuousTimeMode
            | StepComplete
            | StepFailed
            | Terminated
            | Error
    )
}

/// Whether FMI 3.0 allows the call in `state` of an instance of `interface` (a function of
/// the other interface is never allowed; Error allows the getters, reset and free, Fatal only
/// free).
pub fn allows(call: Call, state: State, interface: Interface) -> bool {
    use State::*;
    if interface_of(call).is_some_and(|i| i != interface) {
        return false;
    }
    let any_but_fatal = state != Fatal;
    match call {
        Call::Instantiate | Call::FreeInstance => true,
        Call::SetDebugLogging | Call::Reset | Call::FmuState(_) => any_but_fatal,
        Call::GetNumberOfEventIndicators | Call::GetNumberOfContinuousStates => any_but_fatal,
        Call::Unserved(_) => any_but_fatal,
        Call::SetupExperiment | Call::EnterInitializationMode => state == Instantiated,
        Call::ExitInitializationMode => state == InitializationMode,
        Call::EnterEventMode => matches!(state, ContinuousTimeMode | StepComplete),
        Call::Terminate => matches!(
            state,
            EventMode | ContinuousTimeMode | StepComplete | StepFailed
        ),
        // FMI 3.0.2: the start values can be got in Instantiated too (the Reference-FMUs do).
        Call::GetValues(_) | Call::GetOther(_) => state == Instantiated || gettable(state),
        Call::GetDirectionalDerivative | Call::GetAdjointDerivative => gettable(state),
        // In Continuous-Time Mode only Float64 of continuous inputs (the variable rule is
        // the instance's): the other types change at events only.
        Call::SetValues(t) => {
            matches!(
                state,
                Instantiated | InitializationMode | EventMode | StepComplete
            ) || (state == ContinuousTimeMode && t == BaseType::Real)
        }
        Call::SetOther(_) => matches!(
            state,
            Instantiated | InitializationMode | EventMode | StepComplete
        ),
        Call::EnterConfigurationMode => matches!(state, Instantiated | StepComplete | EventMode),
        // Configuration Mode is never entered.
        Call::ExitConfigurationMode => false,
        Call::EnterStepMode => state == EventMode,
        Call::GetRealOutputDerivatives => {
            matches!(state, StepComplete | StepFailed | Terminated | Error)
        }
        Call::DoStep => state == StepComplete,
        Call::NewDiscreteStates => state == EventMode,
        Call::EnterContinuousTimeMode => state == EventMode,
        Call::SetTime => matches!(state, EventMode | ContinuousTimeMode),
        Call::CompletedIntegratorStep | Call::SetContinuousStates => state == ContinuousTimeMode,
        Call::GetEventIndicators
        | Call::GetContinuousStates
        | Call::GetDerivatives
        | Call::GetNominalsOfContinuousStates => matches!(
            state,
            InitializationMode | EventMode | ContinuousTimeMode | Terminated | Error
        ),
        Call::SetRealInputDerivatives | Call::CancelStep | Call::GetStatus(_) => false,
    }
}
