//! The Model Exchange C functions: mode changes, time, the state vector, event indicators.

use super::{array_mut, checked};
use crate::instance::{Call, Fault, Model, State, Status};
use fmi_sys::fmi2::*;

/// fmi2EnterEventMode, fmi2EnterContinuousTimeMode: moves between the ME modes.
///
/// # Safety
/// As for `with_parts`.
pub unsafe fn transition<S: Model>(c: fmi2Component, call: Call, to: State) -> fmi2Status {
    // SAFETY: by this function's contract.
    unsafe { checked::<S>(c, call, |i| i.transition(call, to)) }
}

/// fmi2NewDiscreteStates: the model's discrete state is updated; no further iteration; the
/// model's next time event, if it has one.
///
/// # Safety
/// As for `with_parts`; `info` NULL or valid.
pub unsafe fn new_discrete_states<S: Model>(
    c: fmi2Component,
    info: *mut fmi2EventInfo,
) -> fmi2Status {
    let call = Call::NewDiscreteStates;
    // SAFETY: by this function's contract.
    unsafe {
        checked::<S>(c, call, |i| {
            let info = info.as_mut().ok_or_else(|| Fault::null("fmi2EventInfo"))?;
            let (status, next, changed) = i.new_discrete_states()?;
            *info = fmi2EventInfo::default();
            info.valuesOfContinuousStatesChanged = fmi2Boolean::from(changed);
            if let Some(t) = next {
                info.nextEventTimeDefined = 1;
                info.nextEventTime = t;
            }
            Ok(status)
        })
    }
}

/// fmi2CompletedIntegratorStep: never asks for an event or the end.
///
/// # Safety
/// As for `with_parts`; the flags NULL or valid.
pub unsafe fn completed_integrator_step<S: Model>(
    c: fmi2Component,
    enter_event_mode: *mut fmi2Boolean,
    terminate: *mut fmi2Boolean,
) -> fmi2Status {
    // SAFETY: by this function's contract.
    unsafe {
        checked::<S>(c, Call::CompletedIntegratorStep, |_| {
            if enter_event_mode.is_null() || terminate.is_null() {
                return Err(Fault::null("enterEventMode or terminateSimulation"));
            }
            *enter_event_mode = 0;
            *terminate = 0;
            Ok(Status::Ok)
        })
    }
}

/// fmi2SetTime.
///
/// # Safety
/// As for `with_parts`.
pub unsafe fn set_time<S: Model>(c: fmi2Component, t: fmi2Real) -> fmi2Status {
    // SAFETY: by this function's contract.
    unsafe { checked::<S>(c, Call::SetTime, |i| i.set_time(t)) }
}

/// The state-vector functions: fmi2SetContinuousStates, fmi2GetContinuousStates,
/// fmi2GetDerivatives, fmi2GetNominalsOfContinuousStates.
///
/// # Safety
/// As for `with_parts`; `x` NULL or valid for `n` elements.
pub unsafe fn state_vector<S: Model>(
    c: fmi2Component,
    call: Call,
    x: *mut fmi2Real,
    n: usize,
) -> fmi2Status {
    // SAFETY: by this function's contract.
    unsafe {
        checked::<S>(c, call, |i| {
            let v = array_mut(x, n, "the state array")?;
            match call {
                Call::SetContinuousStates => i.set_continuous_states(v),
                Call::GetContinuousStates => i.get_continuous_states(v),
                Call::GetDerivatives => i.get_derivatives(v),
                _ => i.get_nominals(v),
            }
        })
    }
}

/// fmi2GetEventIndicators.
///
/// # Safety
/// As for `with_parts`; `z` NULL or valid for `n` elements.
pub unsafe fn event_indicators<S: Model>(
    c: fmi2Component,
    z: *mut fmi2Real,
    n: usize,
) -> fmi2Status {
    // SAFETY: by this function's contract.
    unsafe {
        checked::<S>(c, Call::GetEventIndicators, |i| {
            i.get_event_indicators(array_mut(z, n, "eventIndicators[]")?)
        })
    }
}
