//! The FMI 3.0 Model Exchange functions with arguments (fmi3UpdateDiscreteStates serves
//! Co-Simulation's Event Mode too).

use super::{Flag, Handle, checked};
use crate::ffi::array_mut;
use crate::instance::{Call, Fault, Interface, Model, Status};
use fmi_sys::fmi3::*;

/// fmi3UpdateDiscreteStates: Model Exchange's event update (a mode, a sampled
/// controller), or Co-Simulation's at the event a step returned early at. No further
/// iteration is ever needed; the nominals do not change, the continuous states where the
/// model's update reinitialises them.
///
/// # Safety
/// As for `crate::ffi::with_parts`; the pointers NULL or valid.
pub unsafe fn update_discrete_states<S: Model>(
    c: Handle,
    need_update: *mut Flag,
    terminate: *mut Flag,
    nominals_changed: *mut Flag,
    values_changed: *mut Flag,
    next_defined: *mut Flag,
    next_time: *mut f64,
) -> fmi3Status {
    // SAFETY: by this function's contract.
    unsafe {
        checked::<S>(c, Call::NewDiscreteStates, |i| {
            let flags = [
                need_update,
                terminate,
                nominals_changed,
                values_changed,
                next_defined,
            ];
            if flags.iter().any(|p| p.is_null()) || next_time.is_null() {
                return Err(Fault::null(
                    "discreteStatesNeedUpdate, terminateSimulation, \
                     nominalsOfContinuousStatesChanged, valuesOfContinuousStatesChanged, \
                     nextEventTimeDefined or nextEventTime",
                ));
            }
            let (status, next, changed) = match i.interface() {
                Interface::ModelExchange => i.new_discrete_states()?,
                Interface::CoSimulation => (Status::Ok, i.update_at_event()?, false),
            };
            // SAFETY: all checked non-NULL above; valid by the contract.
            for p in flags {
                p.write(false);
            }
            values_changed.write(changed);
            if let Some(t) = next {
                next_defined.write(true);
                next_time.write(t);
            }
            Ok(status)
        })
    }
}

/// fmi3CompletedIntegratorStep: never asks for an event or the end.
///
/// # Safety
/// As for `crate::ffi::with_parts`; the flags NULL or valid.
pub unsafe fn completed_integrator_step<S: Model>(
    c: Handle,
    enter_event_mode: *mut Flag,
    terminate: *mut Flag,
) -> fmi3Status {
    // SAFETY: by this function's contract.
    unsafe {
        checked::<S>(c, Call::CompletedIntegratorStep, |_| {
            if enter_event_mode.is_null() || terminate.is_null() {
                return Err(Fault::null("enterEventMode or terminateSimulation"));
            }
            // SAFETY: both checked non-NULL; valid by the contract.
            enter_event_mode.write(false);
            terminate.write(false);
            Ok(Status::Ok)
        })
    }
}

/// The state-vector functions and the event indicators: fmi3SetContinuousStates,
/// fmi3GetContinuousStates, fmi3GetContinuousStateDerivatives,
/// fmi3GetNominalsOfContinuousStates, fmi3GetEventIndicators.
///
/// # Safety
/// As for `crate::ffi::with_parts`; `x` NULL or valid for `n` elements.
pub unsafe fn vector<S: Model>(c: Handle, call: Call, x: *mut f64, n: usize) -> fmi3Status {
    // SAFETY: by this function's contract.
    unsafe {
        checked::<S>(c, call, |i| {
            let v = array_mut(x, n, "the array")?;
            match call {
                Call::SetContinuousStates => i.set_continuous_states(v),
                Call::GetContinuousStates => i.get_continuous_states(v),
                Call::GetDerivatives => i.get_derivatives(v),
                Call::GetEventIndicators => i.get_event_indicators(v),
                _ => i.get_nominals(v),
            }
        })
    }
}

/// fmi3GetNumberOfEventIndicators and fmi3GetNumberOfContinuousStates.
///
/// # Safety
/// As for `crate::ffi::with_parts`; `n` NULL or valid.
pub unsafe fn count<S: Model>(c: Handle, call: Call, n: *mut usize) -> fmi3Status {
    // SAFETY: by this function's contract.
    unsafe {
        checked::<S>(c, call, |i| {
            let value = match call {
                Call::GetNumberOfEventIndicators => i.info().event_indicators,
                _ => i.info().states.len(),
            };
            let out = n.as_mut().ok_or_else(|| Fault::null("the count"))?;
            *out = value;
            Ok(Status::Ok)
        })
    }
}
