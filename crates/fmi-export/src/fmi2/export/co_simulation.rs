//! The Co-Simulation C functions with arguments: the status queries, input and output
//! derivatives, and the directional derivative (which serves Model Exchange too).

use super::{array, array_mut, checked, value_refs};
use crate::instance::{Call, Fault, Model, Status};
use crate::variables::BaseType;
use fmi_sys::fmi2::*;

/// The fmi2Get*Status functions: this FMU never computes asynchronously, so the only
/// answers are the last successful time and "not terminated".
///
/// # Safety
/// As for `with_parts`; `value` NULL or valid.
pub unsafe fn get_status<S: Model, T>(
    c: fmi2Component,
    base: Option<BaseType>,
    kind: fmi2StatusKind,
    value: *mut T,
    answer: impl FnOnce(fmi2StatusKind, f64) -> Option<T>,
) -> fmi2Status {
    // SAFETY: by this function's contract.
    unsafe {
        checked::<S>(c, Call::GetStatus(base), |i| {
            if value.is_null() {
                return Err(Fault::null("value"));
            }
            match answer(kind, i.time()) {
                Some(v) => {
                    // SAFETY: non-NULL, provided by the caller for one value.
                    *value = v;
                    Ok(Status::Ok)
                }
                None => Err(Fault::Discard(format!(
                    "status kind {kind} is not available: this FMU never returns fmi2Pending"
                ))),
            }
        })
    }
}

/// fmi2SetRealInputDerivatives.
///
/// # Safety
/// As for `with_parts`; arrays NULL or valid for `n` elements.
pub unsafe fn set_input_derivatives<S: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    n: usize,
    order: *const fmi2Integer,
    value: *const fmi2Real,
) -> fmi2Status {
    let what = "vr[], order[] or value[]";
    // SAFETY: by this function's contract.
    unsafe {
        checked::<S>(c, Call::SetRealInputDerivatives, |i| {
            let (vrs, orders, values) = (
                value_refs(vr, n, what)?,
                array(order, n, what)?,
                array(value, n, what)?,
            );
            i.set_input_derivatives(vrs, orders, values)
        })
    }
}

/// fmi2GetRealOutputDerivatives.
///
/// # Safety
/// As for `with_parts`; arrays NULL or valid for `n` elements.
pub unsafe fn get_output_derivatives<S: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    n: usize,
    order: *const fmi2Integer,
    value: *mut fmi2Real,
) -> fmi2Status {
    let what = "vr[], order[] or value[]";
    // SAFETY: by this function's contract.
    unsafe {
        checked::<S>(c, Call::GetRealOutputDerivatives, |i| {
            let (vrs, orders, out) = (
                value_refs(vr, n, what)?,
                array(order, n, what)?,
                array_mut(value, n, what)?,
            );
            i.get_output_derivatives(vrs, orders, out)
        })
    }
}

/// fmi2GetDirectionalDerivative.
///
/// # Safety
/// As for `with_parts`; arrays NULL or valid for their lengths.
pub unsafe fn directional_derivative<S: Model>(
    c: fmi2Component,
    unknowns: *const fmi2ValueReference,
    n_unknown: usize,
    knowns: *const fmi2ValueReference,
    n_known: usize,
    seed: *const fmi2Real,
    out: *mut fmi2Real,
) -> fmi2Status {
    let what = "vUnknown_ref[], vKnown_ref[], dvKnown[] or dvUnknown[]";
    // SAFETY: by this function's contract.
    unsafe {
        checked::<S>(c, Call::GetDirectionalDerivative, |i| {
            let (u, k, d, o) = (
                value_refs(unknowns, n_unknown, what)?,
                value_refs(knowns, n_known, what)?,
                array(seed, n_known, what)?,
                array_mut(out, n_unknown, what)?,
            );
            i.directional_derivative(u, k, d, o)
        })
    }
}
