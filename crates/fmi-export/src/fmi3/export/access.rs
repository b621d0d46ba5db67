//! The FMI 3.0 functions that read and write variables: Float64, Int32, Int64 (enumerations),
//! Boolean and String, and the types no variable of this layer has.

use super::{Handle, checked};
use crate::ffi::{self, array, array_mut, value_refs};
use crate::instance::{Call, Fault, Instance, Model, Outcome, Status};
use crate::state::{OtherType, Unserved};
use crate::variables::{BaseType, Kind, Value, ValueReference};
use fmi_sys::fmi3::*;
use std::ffi::c_char;

/// Checks that the Int32 calls name Int32 variables and the Int64 calls enumerations (FMI
/// 3.0 reads and writes enumerations as Int64).
fn expect_integers<S: Model>(
    i: &Instance<S>,
    vrs: &[ValueReference],
    enumeration: bool,
) -> Outcome {
    for &vr in vrs {
        let Some(v) = i.info().variable(vr) else {
            continue;
        };
        let is_enumeration = matches!(v.kind, Kind::Enumeration { .. });
        if matches!(v.kind, Kind::Integer { .. } | Kind::Enumeration { .. })
            && is_enumeration != enumeration
        {
            let (is, with) = if is_enumeration {
                ("an Enumeration", "fmi3GetInt64 and fmi3SetInt64")
            } else {
                ("an Int32", "fmi3GetInt32 and fmi3SetInt32")
            };
            return Err(Fault::Error(format!(
                "value reference {vr} ({}) is {is}: FMI 3.0 reads and writes it with {with}",
                v.name
            )));
        }
    }
    Ok(Status::Ok)
}

/// The value count of a scalar get or set: one value per value reference.
pub(super) fn expect_values(n_vr: usize, n_values: usize) -> Outcome {
    if n_values == n_vr {
        Ok(Status::Ok)
    } else {
        Err(Fault::Error(format!(
            "nValues = {n_values} is not allowed: every variable of this FMU is a scalar, so \
             nValues must equal nValueReferences = {n_vr}"
        )))
    }
}

/// The integer and boolean types of the get and set calls, as FMI 3.0 passes them.
#[derive(Clone, Copy)]
pub enum Scalar {
    /// fmi3Int32: Int32 variables.
    Int32,
    /// fmi3Int64: enumerations.
    Int64,
    /// fmi3Boolean.
    Boolean,
}

impl Scalar {
    fn get_call(self) -> Call {
        match self {
            Scalar::Int32 => Call::GetValues(BaseType::Integer),
            Scalar::Int64 => Call::GetOther(OtherType::Int64),
            Scalar::Boolean => Call::GetValues(BaseType::Boolean),
        }
    }

    fn set_call(self) -> Call {
        match self {
            Scalar::Int32 => Call::SetValues(BaseType::Integer),
            Scalar::Int64 => Call::SetOther(OtherType::Int64),
            Scalar::Boolean => Call::SetValues(BaseType::Boolean),
        }
    }

    fn base(self) -> BaseType {
        match self {
            Scalar::Int32 | Scalar::Int64 => BaseType::Integer,
            Scalar::Boolean => BaseType::Boolean,
        }
    }

    fn check<S: Model>(self, i: &Instance<S>, vrs: &[ValueReference]) -> Outcome {
        match self {
            Scalar::Int32 => expect_integers(i, vrs, false),
            Scalar::Int64 => expect_integers(i, vrs, true),
            Scalar::Boolean => Ok(Status::Ok),
        }
    }
}

/// fmi3GetFloat64.
///
/// # Safety
/// As for `crate::ffi::with_parts`; `vr` valid for `n_vr`, `value` for `n_values` elements.
pub unsafe fn get_float64<S: Model>(
    c: Handle,
    vr: *const u32,
    n_vr: usize,
    value: *mut f64,
    n_values: usize,
) -> fmi3Status {
    // SAFETY: by this function's contract.
    unsafe {
        checked::<S>(c, Call::GetValues(BaseType::Real), |i| {
            expect_values(n_vr, n_values)?;
            let vrs = value_refs(vr, n_vr, "valueReferences[]")?;
            i.get_reals(vrs, array_mut(value, n_values, "values[]")?)
        })
    }
}

/// fmi3GetInt32, fmi3GetInt64 and fmi3GetBoolean, for the C type `T` of the call.
///
/// # Safety
/// As for [`get_float64`].
pub unsafe fn get_scalars<S: Model, T>(
    c: Handle,
    scalar: Scalar,
    vr: *const u32,
    n_vr: usize,
    value: *mut T,
    n_values: usize,
    to_c: fn(Value) -> T,
) -> fmi3Status {
    // SAFETY: by this function's contract.
    unsafe {
        checked::<S>(c, scalar.get_call(), |i| {
            expect_values(n_vr, n_values)?;
            let vrs = value_refs(vr, n_vr, "valueReferences[]")?;
            scalar.check(i, vrs)?;
            i.get_values(
                scalar.base(),
                vrs,
                array_mut(value, n_values, "values[]")?,
                to_c,
            )
        })
    }
}

/// fmi3GetString: pointers to the instance's own copies, valid until a call changes them.
///
/// # Safety
/// As for [`get_float64`].
pub unsafe fn get_strings<S: Model>(
    c: Handle,
    vr: *const u32,
    n_vr: usize,
    value: *mut *const c_char,
    n_values: usize,
) -> fmi3Status {
    // SAFETY: by this function's contract.
    unsafe {
        checked::<S>(c, Call::GetValues(BaseType::String), |i| {
            expect_values(n_vr, n_values)?;
            let vrs = value_refs(vr, n_vr, "valueReferences[]")?;
            let out = array_mut(value, n_values, "values[]")?;
            i.get_strings(vrs, |k, s| out[k] = s.as_ptr())
        })
    }
}

/// fmi3SetFloat64.
///
/// # Safety
/// As for [`get_float64`], `value` readable.
pub unsafe fn set_float64<S: Model>(
    c: Handle,
    vr: *const u32,
    n_vr: usize,
    value: *const f64,
    n_values: usize,
) -> fmi3Status {
    let call = Call::SetValues(BaseType::Real);
    // SAFETY: by this function's contract.
    unsafe {
        checked::<S>(c, call, |i| {
            expect_values(n_vr, n_values)?;
            let vrs = value_refs(vr, n_vr, "valueReferences[]")?;
            let values = array(value, n_values, "values[]")?;
            i.set(BaseType::Real, vrs, |k| Value::Real(values[k]), call)
        })
    }
}

/// fmi3SetInt32, fmi3SetInt64 and fmi3SetBoolean, for the C type `T` of the call; `from_c`
/// refuses a value the core's types cannot hold (an Int64 beyond Int32's range, which no
/// enumeration item has).
///
/// # Safety
/// As for [`set_float64`].
pub unsafe fn set_scalars<S: Model, T: Copy>(
    c: Handle,
    scalar: Scalar,
    vr: *const u32,
    n_vr: usize,
    value: *const T,
    n_values: usize,
    from_c: fn(T) -> Result<Value, String>,
) -> fmi3Status {
    let call = scalar.set_call();
    // SAFETY: by this function's contract.
    unsafe {
        checked::<S>(c, call, |i| {
            expect_values(n_vr, n_values)?;
            let vrs = value_refs(vr, n_vr, "valueReferences[]")?;
            scalar.check(i, vrs)?;
            let values = array(value, n_values, "values[]")?
                .iter()
                .enumerate()
                .map(|(k, &v)| from_c(v).map_err(|e| Fault::Error(format!("values[{k}] = {e}"))))
                .collect::<Result<Vec<_>, _>>()?;
            i.set(scalar.base(), vrs, |k| values[k].clone(), call)
        })
    }
}

/// fmi3SetString: each string copied; a NULL string is refused.
///
/// # Safety
/// As for [`set_float64`]; each string NULL or NUL-terminated.
pub unsafe fn set_strings<S: Model>(
    c: Handle,
    vr: *const u32,
    n_vr: usize,
    value: *const *const c_char,
    n_values: usize,
) -> fmi3Status {
    let call = Call::SetValues(BaseType::String);
    // SAFETY: by this function's contract.
    unsafe {
        checked::<S>(c, call, |i| {
            expect_values(n_vr, n_values)?;
            let vrs = value_refs(vr, n_vr, "valueReferences[]")?;
            let strings = ffi::texts(value, n_values, "values[]", |k| format!("values[{k}]"))?;
            i.set(
                BaseType::String,
                vrs,
                |k| Value::String(strings[k].to_string()),
                call,
            )
        })
    }
}

/// The get and set functions of the types no variable of this FMU has (Float32, the other
/// integers, Binary, Clock and the clocks' intervals and shifts): fmi3OK for no value
/// references, else an error that names the first and the types the FMU has.
///
/// # Safety
/// As for `crate::ffi::with_parts`; `vr` valid for `n_vr` elements.
pub unsafe fn absent<S: Model>(c: Handle, call: Call, vr: *const u32, n_vr: usize) -> fmi3Status {
    // SAFETY: by this function's contract.
    unsafe {
        checked::<S>(c, call, |i| {
            let vrs = value_refs(vr, n_vr, "valueReferences[]")?;
            match vrs.first() {
                None => Ok(Status::Ok),
                Some(&vr) => {
                    let what = i
                        .info()
                        .variable(vr)
                        .map_or_else(|| "no variable".to_string(), |v| v.name.to_string());
                    Err(Fault::Error(format!(
                        "value reference {vr} ({what}) is not of this function's type: this \
                         FMU's variables are Float64, Int32, Enumerations (Int64), Boolean and \
                         String"
                    )))
                }
            }
        })
    }
}

/// A function of a feature these FMUs do not serve: refused with the reason.
///
/// # Safety
/// As for `crate::ffi::with_parts`.
pub unsafe fn unserved<S: Model>(c: Handle, function: Unserved, why: &str) -> fmi3Status {
    // SAFETY: by this function's contract.
    unsafe {
        checked::<S>(c, Call::Unserved(function), |_| {
            Err(Fault::Error(format!("not supported by this FMU: {why}")))
        })
    }
}
