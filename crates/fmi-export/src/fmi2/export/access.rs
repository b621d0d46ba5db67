//! The C functions that read and write variables: fmi2Get/Set of Real, Integer, Boolean and
//! String.

use super::{array, array_mut, checked, value_refs};
use crate::instance::{Call, Model};
use crate::variables::{BaseType, Value};
use fmi_sys::fmi2::*;

/// fmi2GetReal.
///
/// # Safety
/// As for `with_parts`; `vr` and `value` NULL or valid for `n` elements.
pub unsafe fn get_reals<S: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    n: usize,
    value: *mut fmi2Real,
) -> fmi2Status {
    // SAFETY: by this function's contract.
    unsafe {
        checked::<S>(c, Call::GetValues(BaseType::Real), |i| {
            let vrs = value_refs(vr, n, "vr[]")?;
            i.get_reals(vrs, array_mut(value, n, "value[]")?)
        })
    }
}

/// fmi2GetInteger and fmi2GetBoolean, for the C type `T` of the call.
///
/// # Safety
/// As for [`get_reals`].
pub unsafe fn get_values<S: Model, T>(
    c: fmi2Component,
    call: Call,
    base: BaseType,
    vr: *const fmi2ValueReference,
    n: usize,
    value: *mut T,
    to_c: fn(Value) -> T,
) -> fmi2Status {
    // SAFETY: by this function's contract.
    unsafe {
        checked::<S>(c, call, |i| {
            let vrs = value_refs(vr, n, "vr[]")?;
            i.get_values(base, vrs, array_mut(value, n, "value[]")?, to_c)
        })
    }
}

/// fmi2GetString: pointers to the instance's own copies, valid until a call changes them.
///
/// # Safety
/// As for [`get_reals`].
pub unsafe fn get_strings<S: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    n: usize,
    value: *mut fmi2String,
) -> fmi2Status {
    // SAFETY: by this function's contract.
    unsafe {
        checked::<S>(c, Call::GetValues(BaseType::String), |i| {
            let vrs = value_refs(vr, n, "vr[]")?;
            let out = array_mut(value, n, "value[]")?;
            i.get_strings(vrs, |k, s| out[k] = s.as_ptr())
        })
    }
}

/// fmi2SetReal, fmi2SetInteger and fmi2SetBoolean, for the C type `T` of the call.
///
/// # Safety
/// As for [`get_reals`].
pub unsafe fn set_values<S: Model, T: Copy>(
    c: fmi2Component,
    call: Call,
    base: BaseType,
    vr: *const fmi2ValueReference,
    n: usize,
    value: *const T,
    from_c: fn(T) -> Value,
) -> fmi2Status {
    // SAFETY: by this function's contract.
    unsafe {
        checked::<S>(c, call, |i| {
            let vrs = value_refs(vr, n, "vr[]")?;
            let values = array(value, n, "value[]")?;
            i.set(base, vrs, |k| from_c(values[k]), call)
        })
    }
}

/// fmi2SetString: each string copied; a NULL string is refused.
///
/// # Safety
/// As for [`get_reals`]; each string NULL or NUL-terminated.
pub unsafe fn set_strings<S: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    n: usize,
    value: *const fmi2String,
) -> fmi2Status {
    let call = Call::SetValues(BaseType::String);
    // SAFETY: by this function's contract.
    unsafe {
        checked::<S>(c, call, |i| {
            let vrs = value_refs(vr, n, "vr[]")?;
            let strings = crate::ffi::texts(value, n, "value[]", |k| format!("value[{k}]"))?;
            i.set(
                BaseType::String,
                vrs,
                |k| Value::String(strings[k].to_string()),
                call,
            )
        })
    }
}
