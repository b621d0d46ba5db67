//! The FMU-state functions of every FMI version: get, set, free and serialisation. A state
//! belongs to the instance that made it; freed ones stay allocated, marked, until reused or
//! until the instance is freed, so that a stale pointer is refused without reading freed
//! memory. Messages name the functions of the instance's version.

use super::{Header, array, array_mut, header, library_tag, with_states};
use crate::instance::{Call, Fault, Model, Snapshot, Status};
use crate::state::Capability;
use crate::state::StateCall;
use std::ffi::c_void;

type FmuState = *mut c_void;

/// The capabilities the state functions need.
const FMU_STATE: Capability = Capability::GetAndSetFmuState;
const SERIALIZE: Capability = Capability::SerializeFmuState;

/// Marks a live FMU state, and one that was freed (and is kept until reused or until its
/// instance is freed), so that a pointer that is neither is refused.
const STATE_MAGIC: u64 = 0x4649_5832_5354_4154; // "FIX2STAT"
const FREED_STATE_MAGIC: u64 = 0x4649_5832_4652_4545; // "FIX2FREE"

/// What an FMU state (fmi2FMUstate, fmi3FMUState) points to.
#[repr(C)]
pub struct StateBox<S: Model> {
    pub(crate) header: Header,
    /// `None` once freed.
    snapshot: Option<Snapshot<S>>,
}

/// Stores a snapshot in the instance's states: in a freed one if there is one, else in a new
/// one. Returns the FMU state.
fn store<S: Model>(states: &mut Vec<Box<StateBox<S>>>, snapshot: Snapshot<S>) -> FmuState {
    let live = StateBox {
        header: header(STATE_MAGIC),
        snapshot: Some(snapshot),
    };
    let slot = match states.iter().position(|b| b.snapshot.is_none()) {
        Some(k) => {
            // In place: the freed state's address becomes the new state's.
            *states[k] = live;
            k
        }
        None => {
            states.push(Box::new(live));
            states.len() - 1
        }
    };
    &mut *states[slot] as *mut StateBox<S> as FmuState
}

/// The position of `p` among the instance's own states, comparing addresses only.
fn own<S: Model>(states: &[Box<StateBox<S>>], p: FmuState) -> Option<usize> {
    states
        .iter()
        .position(|b| std::ptr::eq(&**b, p as *const StateBox<S>))
}

/// The snapshot behind an FMU state argument: one of this instance's own states, or a live
/// state that another instance of this library made (read through its header first).
///
/// # Safety
/// `p` must be NULL or point to readable memory of at least a [`Header`]: an FMU state of
/// some instance of a library of this layer that is not yet freed (an instance keeps its
/// freed states readable, so only a state of a freed instance is beyond this check).
unsafe fn resolve<'a, S: Model>(
    states: &'a [Box<StateBox<S>>],
    p: FmuState,
    freed_by: &str,
) -> Result<&'a Snapshot<S>, String> {
    if p.is_null() {
        return Err("FMUstate is NULL".into());
    }
    if let Some(k) = own(states, p) {
        return states[k]
            .snapshot
            .as_ref()
            .ok_or_else(|| format!("FMUstate was freed by {freed_by}"));
    }
    // SAFETY: readable by this function's contract; every object of this layer that an
    // importer holds a pointer to starts with a Header.
    let h = unsafe { *(p as *const Header) };
    if h.library != library_tag() && matches!(h.magic, STATE_MAGIC | FREED_STATE_MAGIC) {
        return Err(
            "FMUstate was made by another FMU's library: a state belongs to its model".into(),
        );
    }
    match h.magic {
        // SAFETY: the header says that this library made it, for S.
        STATE_MAGIC => unsafe { &*(p as *const StateBox<S>) }
            .snapshot
            .as_ref()
            .ok_or_else(|| "FMUstate was freed".to_string()),
        FREED_STATE_MAGIC => Err(format!("FMUstate was freed by {freed_by}")),
        _ => Err("FMUstate is not an FMU state of this FMU".into()),
    }
}

/// Get an FMU state: a new FMU state when `*out` is NULL; otherwise `*out` must be a live
/// state of this instance, which is overwritten.
///
/// # Safety
/// As for `with_parts`(super::with_parts); `out` NULL or valid.
pub(crate) unsafe fn get_fmu_state<S: Model>(c: *mut c_void, out: *mut FmuState) -> Status {
    let call = Call::FmuState(StateCall::Get);
    // SAFETY: by this function's contract.
    unsafe {
        with_states::<S>(c, call, FMU_STATE, |i, states| {
            if out.is_null() {
                return Err(Fault::null("FMUstate"));
            }
            let reuse = match (*out).is_null() {
                true => None,
                false => match own(states, *out) {
                    Some(k) if states[k].snapshot.is_some() => Some(k),
                    _ => {
                        return Err(Fault::error(
                            "*FMUstate is neither NULL nor a live FMU state of this instance",
                        ));
                    }
                },
            };
            let snapshot = i.snapshot();
            match reuse {
                Some(k) => states[k].snapshot = Some(snapshot),
                None => *out = store(states, snapshot),
            }
            Ok(Status::Ok)
        })
    }
}

/// Set an FMU state.
///
/// # Safety
/// As for `with_parts`(super::with_parts); `state` as for [`resolve`].
pub(crate) unsafe fn set_fmu_state<S: Model>(c: *mut c_void, state: FmuState) -> Status {
    let call = Call::FmuState(StateCall::Set);
    // SAFETY: by this function's contract.
    unsafe {
        with_states::<S>(c, call, FMU_STATE, |i, states| {
            i.restore(resolve(
                states,
                state,
                i.function(Call::FmuState(StateCall::Free)),
            )?)
        })
    }
}

/// Free an FMU state: only the instance that made a state frees it.
///
/// # Safety
/// As for `with_parts`(super::with_parts); `state` NULL or valid, `*state` as for [`resolve`].
pub(crate) unsafe fn free_fmu_state<S: Model>(c: *mut c_void, state: *mut FmuState) -> Status {
    let call = Call::FmuState(StateCall::Free);
    // SAFETY: by this function's contract.
    unsafe {
        with_states::<S>(c, call, FMU_STATE, |i, states| {
            if state.is_null() {
                return Err(Fault::null("FMUstate"));
            }
            if (*state).is_null() {
                return Ok(Status::Ok);
            }
            match own(states, *state) {
                Some(k) if states[k].snapshot.is_some() => {
                    states[k].snapshot = None;
                    states[k].header.magic = FREED_STATE_MAGIC;
                    *state = std::ptr::null_mut();
                    Ok(Status::Ok)
                }
                Some(_) => Err(Fault::error("*FMUstate was already freed")),
                None => {
                    match resolve(states, *state, i.function(Call::FmuState(StateCall::Free))) {
                        Ok(_) => Err(Fault::error(
                            "*FMUstate was made by another instance: free it with that instance",
                        )),
                        Err(e) => Err(Fault::Error(format!("*{e}"))),
                    }
                }
            }
        })
    }
}

/// The size of a serialised FMU state.
///
/// # Safety
/// As for `with_parts`(super::with_parts); `state` as for [`resolve`]; `size` NULL or valid.
pub(crate) unsafe fn serialized_size<S: Model>(
    c: *mut c_void,
    state: FmuState,
    size: *mut usize,
) -> Status {
    let call = Call::FmuState(StateCall::SerializedSize);
    // SAFETY: by this function's contract.
    unsafe {
        with_states::<S>(c, call, SERIALIZE, |i, states| {
            let snapshot = resolve(states, state, i.function(Call::FmuState(StateCall::Free)))?;
            if size.is_null() {
                return Err(Fault::null("size"));
            }
            *size = snapshot.serialize(i.info()).len();
            Ok(Status::Ok)
        })
    }
}

/// Serialise an FMU state.
///
/// # Safety
/// As for `with_parts`(super::with_parts); `state` as for [`resolve`]; `buffer` NULL or valid for `size` bytes.
pub(crate) unsafe fn serialize_fmu_state<S: Model>(
    c: *mut c_void,
    state: FmuState,
    buffer: *mut u8,
    size: usize,
) -> Status {
    let call = Call::FmuState(StateCall::Serialize);
    // SAFETY: by this function's contract.
    unsafe {
        with_states::<S>(c, call, SERIALIZE, |i, states| {
            let bytes = resolve(states, state, i.function(Call::FmuState(StateCall::Free)))?
                .serialize(i.info());
            if size != bytes.len() {
                return Err(Fault::Error(format!(
                    "size = {size}: this FMU state takes {} bytes",
                    bytes.len()
                )));
            }
            array_mut(buffer, size, "serializedState")?.copy_from_slice(&bytes);
            Ok(Status::Ok)
        })
    }
}

/// Deserialise an FMU state: a new FMU state of this instance, from a blob that passes every
/// check; a corrupt, truncated, foreign or invalid blob is refused and changes nothing.
/// `*out` is an output only: it is never read.
///
/// # Safety
/// As for `with_parts`(super::with_parts); `buffer` NULL or valid for `size` bytes; `out` NULL or valid.
pub(crate) unsafe fn deserialize_fmu_state<S: Model>(
    c: *mut c_void,
    buffer: *const u8,
    size: usize,
    out: *mut FmuState,
) -> Status {
    let call = Call::FmuState(StateCall::Deserialize);
    // SAFETY: by this function's contract.
    unsafe {
        with_states::<S>(c, call, SERIALIZE, |i, states| {
            if out.is_null() {
                return Err(Fault::null("FMUstate"));
            }
            let bytes = array(buffer, size, "serializedState")?;
            let snapshot =
                Snapshot::<S>::deserialize(bytes, i.info(), i.interface(), i.standard())?;
            out.write(store(states, snapshot));
            Ok(Status::Ok)
        })
    }
}
