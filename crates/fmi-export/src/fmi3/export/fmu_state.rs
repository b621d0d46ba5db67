//! The FMI 3.0 FMU-state functions: the shared ones ([`crate::ffi::fmu_state`]), answered
//! as fmi3Status.

use super::Handle;
use crate::ffi::{fmu_state as shared, to_c};
use crate::instance::Model;
use fmi_sys::fmi3::*;

/// fmi3GetFMUState.
///
/// # Safety
/// As for `shared::get_fmu_state`.
pub unsafe fn get_fmu_state<S: Model>(c: Handle, out: *mut fmi3FMUState) -> fmi3Status {
    // SAFETY: by this function's contract.
    to_c(unsafe { shared::get_fmu_state::<S>(c, out) })
}

/// fmi3SetFMUState.
///
/// # Safety
/// As for `shared::set_fmu_state`.
pub unsafe fn set_fmu_state<S: Model>(c: Handle, state: fmi3FMUState) -> fmi3Status {
    // SAFETY: by this function's contract.
    to_c(unsafe { shared::set_fmu_state::<S>(c, state) })
}

/// fmi3FreeFMUState.
///
/// # Safety
/// As for `shared::free_fmu_state`.
pub unsafe fn free_fmu_state<S: Model>(c: Handle, state: *mut fmi3FMUState) -> fmi3Status {
    // SAFETY: by this function's contract.
    to_c(unsafe { shared::free_fmu_state::<S>(c, state) })
}

/// fmi3SerializedFMUStateSize.
///
/// # Safety
/// As for `shared::serialized_size`.
pub unsafe fn serialized_size<S: Model>(
    c: Handle,
    state: fmi3FMUState,
    size: *mut usize,
) -> fmi3Status {
    // SAFETY: by this function's contract.
    to_c(unsafe { shared::serialized_size::<S>(c, state, size) })
}

/// fmi3SerializeFMUState.
///
/// # Safety
/// As for `shared::serialize_fmu_state`.
pub unsafe fn serialize_fmu_state<S: Model>(
    c: Handle,
    state: fmi3FMUState,
    buffer: *mut u8,
    size: usize,
) -> fmi3Status {
    // SAFETY: by this function's contract.
    to_c(unsafe { shared::serialize_fmu_state::<S>(c, state, buffer, size) })
}

/// fmi3DeserializeFMUState.
///
/// # Safety
/// As for `shared::deserialize_fmu_state`.
pub unsafe fn deserialize_fmu_state<S: Model>(
    c: Handle,
    buffer: *const u8,
    size: usize,
    out: *mut fmi3FMUState,
) -> fmi3Status {
    // SAFETY: by this function's contract.
    to_c(unsafe { shared::deserialize_fmu_state::<S>(c, buffer, size, out) })
}
