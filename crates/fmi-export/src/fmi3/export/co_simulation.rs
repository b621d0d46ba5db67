//! The FMI 3.0 Co-Simulation functions with arguments: the derivatives (which serve Model
//! Exchange too) and fmi3DoStep with its early return.

use super::access::expect_values;
use super::{Flag, Handle, checked};
use crate::ffi::{array, array_mut, value_refs};
use crate::instance::{Call, Fault, Model, Status};
use fmi_sys::fmi3::*;

/// fmi3GetDirectionalDerivative and fmi3GetAdjointDerivative: the seed has one value per
/// known (per unknown for the adjoint), the sensitivity one per unknown (per known).
///
/// # Safety
/// As for `crate::ffi::with_parts`; arrays valid for their lengths.
#[allow(clippy::too_many_arguments)]
pub unsafe fn derivative<S: Model>(
    c: Handle,
    adjoint: bool,
    unknowns: *const u32,
    n_unknowns: usize,
    knowns: *const u32,
    n_knowns: usize,
    seed: *const f64,
    n_seed: usize,
    sensitivity: *mut f64,
    n_sensitivity: usize,
) -> fmi3Status {
    let call = if adjoint {
        Call::GetAdjointDerivative
    } else {
        Call::GetDirectionalDerivative
    };
    let (seeds, sensitivities) = if adjoint {
        (n_unknowns, n_knowns)
    } else {
        (n_knowns, n_unknowns)
    };
    let what = "unknowns[], knowns[], seed[] or sensitivity[]";
    // SAFETY: by this function's contract.
    unsafe {
        checked::<S>(c, call, |i| {
            if n_seed != seeds || n_sensitivity != sensitivities {
                return Err(Fault::Error(format!(
                    "nSeed = {n_seed} and nSensitivity = {n_sensitivity} are not allowed: for \
                     {n_unknowns} unknowns and {n_knowns} knowns (scalars) they are {seeds} and \
                     {sensitivities}"
                )));
            }
            let (u, k, d, o) = (
                value_refs(unknowns, n_unknowns, what)?,
                value_refs(knowns, n_knowns, what)?,
                array(seed, n_seed, what)?,
                array_mut(sensitivity, n_sensitivity, what)?,
            );
            if adjoint {
                i.adjoint_derivative(u, k, d, o)
            } else {
                i.directional_derivative(u, k, d, o)
            }
        })
    }
}

/// fmi3GetOutputDerivatives.
///
/// # Safety
/// As for `crate::ffi::with_parts`; arrays valid for their lengths.
pub unsafe fn get_output_derivatives<S: Model>(
    c: Handle,
    vr: *const u32,
    n_vr: usize,
    order: *const i32,
    value: *mut f64,
    n_values: usize,
) -> fmi3Status {
    let what = "valueReferences[], orders[] or values[]";
    // SAFETY: by this function's contract.
    unsafe {
        checked::<S>(c, Call::GetRealOutputDerivatives, |i| {
            expect_values(n_vr, n_values)?;
            let (vrs, orders, out) = (
                value_refs(vr, n_vr, what)?,
                array(order, n_vr, what)?,
                array_mut(value, n_values, what)?,
            );
            i.get_output_derivatives(vrs, orders, out)
        })
    }
}

/// fmi3DoStep: with Event Mode used and early return allowed, the step ends at its first
/// event (earlyReturn, eventHandlingNeeded, lastSuccessfulTime there); otherwise the whole
/// step, exact across events. The flags are written when every pointer is valid, also when
/// the step fails (lastSuccessfulTime is then the unchanged time).
///
/// # Safety
/// As for `crate::ffi::with_parts`; the flag pointers NULL or valid.
#[allow(clippy::too_many_arguments)]
pub unsafe fn do_step<S: Model>(
    c: Handle,
    t: f64,
    h: f64,
    event_handling_needed: *mut Flag,
    terminate: *mut Flag,
    early_return: *mut Flag,
    last_successful_time: *mut f64,
) -> fmi3Status {
    // SAFETY: by this function's contract.
    unsafe {
        checked::<S>(c, Call::DoStep, |i| {
            if event_handling_needed.is_null()
                || terminate.is_null()
                || early_return.is_null()
                || last_successful_time.is_null()
            {
                return Err(Fault::null(
                    "eventHandlingNeeded, terminateSimulation, earlyReturn or lastSuccessfulTime",
                ));
            }
            let end = i.do_step_to_event(t, h);
            let (early, time) = match &end {
                Ok(end) => (end.early, end.time),
                Err(_) => (false, i.time()),
            };
            // SAFETY: all four checked non-NULL above; valid by the contract.
            event_handling_needed.write(Flag::from(early));
            terminate.write(false);
            early_return.write(Flag::from(early));
            last_successful_time.write(time);
            end.map(|_| Status::Ok)
        })
    }
}
