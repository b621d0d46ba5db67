//! The oracle: the FMI 2.0 state machines as the standard tabulates them, coded here
//! independently of fmi-export's table.

use super::*;

/// Which calls the standard allows in each state (FMI 2.0, sections 3.2.3 and 4.2.4, as the
/// Reference FMUs mask them); a function of the other interface never.
pub(super) fn allowed(st: St, op: &Op, me: bool) -> bool {
    use St::*;
    match op {
        Op::Instantiate { .. } => st == None,
        Op::Setup { .. } | Op::Enter => st == Instantiated,
        Op::Exit => st == Init,
        Op::Terminate => matches!(st, StepComplete | EventMode | ContinuousTime),
        Op::Reset | Op::DebugLogging { .. } => st != None,
        Op::GetState { .. }
        | Op::SetState(_)
        | Op::FreeState(_)
        | Op::Serialize(_)
        | Op::Deserialize { .. } => st != None,
        // FMI 2.0 section 3.2.3: in Continuous-Time Mode fmi2SetReal (of continuous inputs)
        // alone; fmi2SetInteger, fmi2SetBoolean and fmi2SetString only at events.
        Op::SetReal { .. } => {
            matches!(
                st,
                Instantiated | Init | StepComplete | EventMode | ContinuousTime
            )
        }
        Op::SetInteger { .. } => matches!(st, Instantiated | Init | StepComplete | EventMode),
        Op::GetReal { .. } => matches!(
            st,
            Init | StepComplete | EventMode | ContinuousTime | Terminated | Error
        ),
        Op::DoStep { .. } => !me && st == StepComplete,
        Op::LastSuccessfulTime => !me && matches!(st, StepComplete | Terminated),
        Op::EnterEventMode | Op::SetTime { .. } => me && matches!(st, EventMode | ContinuousTime),
        Op::NewDiscreteStates | Op::EnterContinuousTime => me && st == EventMode,
        Op::CompletedIntegratorStep | Op::SetStates { .. } => me && st == ContinuousTime,
        Op::GetDerivatives => me && matches!(st, EventMode | ContinuousTime | Terminated | Error),
        Op::Free => true,
    }
}
