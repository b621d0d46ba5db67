//! The FMI 2.0 FMU-state functions: the shared ones ([`crate::ffi::fmu_state`]), answered as
//! fmi2Status.

use crate::ffi::{fmu_state as shared, to_c};
use crate::instance::Model;
use fmi_sys::fmi2::*;

/// fmi2GetFMUstate (`shared::get_fmu_state`).
///
/// # Safety
/// As for `shared::get_fmu_state`.
pub unsafe fn get_fmu_state<S: Model>(c: fmi2Component, out: *mut fmi2FMUstate) -> fmi2Status {
    // SAFETY: by this function's contract.
    to_c(unsafe { shared::get_fmu_state::<S>(c, out) })
}

/// fmi2SetFMUstate (`shared::set_fmu_state`).
///
/// # Safety
/// As for `shared::set_fmu_state`.
pub unsafe fn set_fmu_state<S: Model>(c: fmi2Component, state: fmi2FMUstate) -> fmi2Status {
    // SAFETY: by this function's contract.
    to_c(unsafe { shared::set_fmu_state::<S>(c, state) })
}

/// fmi2FreeFMUstate (`shared::free_fmu_state`).
///
/// # Safety
/// As for `shared::free_fmu_state`.
pub unsafe fn free_fmu_state<S: Model>(c: fmi2Component, state: *mut fmi2FMUstate) -> fmi2Status {
    // SAFETY: by this function's contract.
    to_c(unsafe { shared::free_fmu_state::<S>(c, state) })
}

/// fmi2SerializedFMUstateSize (`shared::serialized_size`).
///
/// # Safety
/// As for `shared::serialized_size`.
pub unsafe fn serialized_size<S: Model>(
    c: fmi2Component,
    state: fmi2FMUstate,
    size: *mut usize,
) -> fmi2Status {
    // SAFETY: by this function's contract.
    to_c(unsafe { shared::serialized_size::<S>(c, state, size) })
}

/// fmi2SerializeFMUstate (`shared::serialize_fmu_state`).
///
/// # Safety
/// As for `shared::serialize_fmu_state`.
pub unsafe fn serialize_fmu_state<S: Model>(
    c: fmi2Component,
    state: fmi2FMUstate,
    buffer: *mut fmi2Byte,
    size: usize,
) -> fmi2Status {
    // SAFETY: by this function's contract.
    to_c(unsafe { shared::serialize_fmu_state::<S>(c, state, buffer as *mut u8, size) })
}

/// fmi2DeSerializeFMUstate (`shared::deserialize_fmu_state`).
///
/// # Safety
/// As for `shared::deserialize_fmu_state`.
pub unsafe fn deserialize_fmu_state<S: Model>(
    c: fmi2Component,
    buffer: *const fmi2Byte,
    size: usize,
    out: *mut fmi2FMUstate,
) -> fmi2Status {
    // SAFETY: by this function's contract.
    to_c(unsafe { shared::deserialize_fmu_state::<S>(c, buffer as *const u8, size, out) })
}
