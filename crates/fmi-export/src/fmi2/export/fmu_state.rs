//! The FMU-state functions: fmi2Get/Set/FreeFMUstate and serialisation. A state belongs to
//! the instance that made it; freed ones stay allocated, marked, until reused or until the
//! instance is freed, so that a stale pointer is refused without reading freed memory.

use super::{Header, Needs, array, array_mut, header, library_tag, with_states};
use crate::instance::{Call, Fault, Slave, Snapshot, Status};
use crate::state::StateCall;
use fmi_sys::fmi2::*;

/// The capabilities the state functions need.
const FMU_STATE: Needs = ("canGetAndSetFMUstate", |c| c.can_get_and_set_fmu_state);
const SERIALIZE: Needs = ("canSerializeFMUstate", |c| c.can_serialize_fmu_state);

/// Marks a live FMU state, and one that was freed (and is kept until reused or until its
/// instance is freed), so that a pointer that is neither is refused.
const STATE_MAGIC: u64 = 0x4649_5832_5354_4154; // "FIX2STAT"
const FREED_STATE_MAGIC: u64 = 0x4649_5832_4652_4545; // "FIX2FREE"

/// What an fmi2FMUstate points to.
#[repr(C)]
pub struct StateBox<S: Slave> {
    pub(super) header: Header,
    /// `None` once freed.
    snapshot: Option<Snapshot<S>>,
}

/// Stores a snapshot in the instance's states: in a freed one if there is one, else in a new
/// one. Returns the FMU state.
fn store<S: Slave>(states: &mut Vec<Box<StateBox<S>>>, snapshot: Snapshot<S>) -> fmi2FMUstate {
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
    &mut *states[slot] as *mut StateBox<S> as fmi2FMUstate
}

/// The position of `p` among the instance's own states, comparing addresses only.
fn own<S: Slave>(states: &[Box<StateBox<S>>], p: fmi2FMUstate) -> Option<usize> {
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
unsafe fn resolve<S: Slave>(
    states: &[Box<StateBox<S>>],
    p: fmi2FMUstate,
) -> Result<&Snapshot<S>, String> {
    if p.is_null() {
        return Err("FMUstate is NULL".into());
    }
    if let Some(k) = own(states, p) {
        return states[k]
            .snapshot
            .as_ref()
            .ok_or_else(|| "FMUstate was freed by fmi2FreeFMUstate".to_string());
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
        FREED_STATE_MAGIC => Err("FMUstate was freed by fmi2FreeFMUstate".into()),
        _ => Err("FMUstate is not an FMU state of this FMU".into()),
    }
}

/// fmi2GetFMUstate: a new FMU state when `*out` is NULL; otherwise `*out` must be a live
/// state of this instance, which is overwritten.
///
/// # Safety
/// As for [`with`]; `out` NULL or valid.
pub unsafe fn get_fmu_state<S: Slave>(c: fmi2Component, out: *mut fmi2FMUstate) -> fmi2Status {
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

/// fmi2SetFMUstate.
///
/// # Safety
/// As for [`with`]; `state` as for [`resolve`].
pub unsafe fn set_fmu_state<S: Slave>(c: fmi2Component, state: fmi2FMUstate) -> fmi2Status {
    let call = Call::FmuState(StateCall::Set);
    // SAFETY: by this function's contract.
    unsafe {
        with_states::<S>(c, call, FMU_STATE, |i, states| {
            i.restore(resolve(states, state)?)
        })
    }
}

/// fmi2FreeFMUstate: only the instance that made a state frees it.
///
/// # Safety
/// As for [`with`]; `state` NULL or valid, `*state` as for [`resolve`].
pub unsafe fn free_fmu_state<S: Slave>(c: fmi2Component, state: *mut fmi2FMUstate) -> fmi2Status {
    let call = Call::FmuState(StateCall::Free);
    // SAFETY: by this function's contract.
    unsafe {
        with_states::<S>(c, call, FMU_STATE, |_, states| {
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
                None => match resolve(states, *state) {
                    Ok(_) => Err(Fault::error(
                        "*FMUstate was made by another instance: free it with that instance",
                    )),
                    Err(e) => Err(Fault::Error(format!("*{e}"))),
                },
            }
        })
    }
}

/// fmi2SerializedFMUstateSize.
///
/// # Safety
/// As for [`with`]; `state` as for [`resolve`]; `size` NULL or valid.
pub unsafe fn serialized_size<S: Slave>(
    c: fmi2Component,
    state: fmi2FMUstate,
    size: *mut usize,
) -> fmi2Status {
    let call = Call::FmuState(StateCall::SerializedSize);
    // SAFETY: by this function's contract.
    unsafe {
        with_states::<S>(c, call, SERIALIZE, |i, states| {
            let snapshot = resolve(states, state)?;
            if size.is_null() {
                return Err(Fault::null("size"));
            }
            *size = snapshot.serialize(i.info()).len();
            Ok(Status::Ok)
        })
    }
}

/// fmi2SerializeFMUstate.
///
/// # Safety
/// As for [`with`]; `state` as for [`resolve`]; `buffer` NULL or valid for `size` bytes.
pub unsafe fn serialize_fmu_state<S: Slave>(
    c: fmi2Component,
    state: fmi2FMUstate,
    buffer: *mut fmi2Byte,
    size: usize,
) -> fmi2Status {
    let call = Call::FmuState(StateCall::Serialize);
    // SAFETY: by this function's contract.
    unsafe {
        with_states::<S>(c, call, SERIALIZE, |i, states| {
            let bytes = resolve(states, state)?.serialize(i.info());
            if size != bytes.len() {
                return Err(Fault::Error(format!(
                    "size = {size}: this FMU state takes {} bytes",
                    bytes.len()
                )));
            }
            array_mut(buffer as *mut u8, size, "serializedState")?.copy_from_slice(&bytes);
            Ok(Status::Ok)
        })
    }
}

/// fmi2DeSerializeFMUstate: a new FMU state of this instance, from a blob that passes every
/// check; a corrupt, truncated, foreign or invalid blob is refused and changes nothing.
/// `*out` is an output only: it is never read.
///
/// # Safety
/// As for [`with`]; `buffer` NULL or valid for `size` bytes; `out` NULL or valid.
pub unsafe fn deserialize_fmu_state<S: Slave>(
    c: fmi2Component,
    buffer: *const fmi2Byte,
    size: usize,
    out: *mut fmi2FMUstate,
) -> fmi2Status {
    let call = Call::FmuState(StateCall::Deserialize);
    // SAFETY: by this function's contract.
    unsafe {
        with_states::<S>(c, call, SERIALIZE, |i, states| {
            if out.is_null() {
                return Err(Fault::null("FMUstate"));
            }
            let bytes = array(buffer as *const u8, size, "serializedState")?;
            let snapshot = Snapshot::<S>::deserialize(bytes, i.info(), i.interface())?;
            out.write(store(states, snapshot));
            Ok(Status::Ok)
        })
    }
}
