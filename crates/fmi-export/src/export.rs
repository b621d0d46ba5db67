//! The C ABI: every FMI 2.0 Co-Simulation function, for any [`Slave`].
//!
//! This is the trust boundary. Each function checks every pointer, catches panics (a panic
//! is answered with fmi2Fatal and never crosses `extern "C"`), passes the call to the safe
//! [`Instance`] and hands the instance's log to the importer's logger. The unprefixed symbols
//! themselves are defined by [`export_fmu!`] in the crate that builds the
//! shared library, so that each FMU's binary serves exactly one model.

use super::instance::{Call, Instance, Interface, LogRecord, Slave, Snapshot, State, Status};
use super::variables::BaseType;
use fmi_sys::fmi2::*;
use std::ffi::{CStr, CString, c_char};
use std::panic::{AssertUnwindSafe, catch_unwind};

/// Marks a live component, so that a pointer that is not one is refused.
const MAGIC: u64 = 0x4557_425f_464d_5532; // "EWB_FMU2"

/// What an fmi2Component or fmi2FMUstate of this layer starts with, in any FMU library built
/// from it: the marker, and which library (and so which model type) made it. It is read before
/// the pointer is taken for the model's type, so that another model's pointer is refused
/// rather than misread.
#[repr(C)]
#[derive(Clone, Copy, PartialEq)]
struct Header {
    magic: u64,
    library: usize,
}

/// One byte per loaded library: each FMU library links its own copy of this layer, and a
/// static has an address of its own (unlike a function, whose copies may differ or merge).
static LIBRARY: u8 = 0;

/// Identifies this library, and so the one model type it serves ([`export_fmu!`] is used
/// once per library): the address of [`LIBRARY`].
fn library_tag() -> usize {
    &LIBRARY as *const u8 as usize
}

/// The header of a live object of this library, with the given marker.
fn header(magic: u64) -> Header {
    Header {
        magic,
        library: library_tag(),
    }
}

/// What an fmi2Component points to.
#[repr(C)]
pub struct Component<S: Slave> {
    header: Header,
    /// Every FMU state this instance made, live or freed: a freed one stays allocated,
    /// marked freed, until it is reused or the instance is freed, so that a stale pointer
    /// to it is refused without reading freed memory. fmi2FreeInstance frees them all.
    states: Vec<Box<StateBox<S>>>,
    logger: fmi2CallbackLogger,
    environment: fmi2ComponentEnvironment,
    name: CString,
    instance: Instance<S>,
}

fn to_c(status: Status) -> fmi2Status {
    status as fmi2Status
}

fn c_text(text: &str) -> CString {
    // With every NUL replaced the conversion cannot fail; the default is only a formality.
    CString::new(text.replace('\0', "\\0")).unwrap_or_default()
}

/// Sends log records to the importer's logger. The message is passed as the argument of a
/// "%s" format, so a '%' in it is never read as a directive.
fn send(
    logger: fmi2CallbackLogger,
    environment: fmi2ComponentEnvironment,
    name: &CStr,
    records: Vec<LogRecord>,
) {
    let Some(logger) = logger else { return };
    for r in records {
        let category = c_text(r.category);
        let message = c_text(&r.message);
        // SAFETY: the logger is the importer's function of the fmi2CallbackLogger type; all
        // strings are NUL-terminated and live until it returns.
        unsafe {
            logger(
                environment,
                name.as_ptr(),
                to_c(r.status),
                category.as_ptr(),
                c"%s".as_ptr(),
                message.as_ptr(),
            )
        };
    }
}

/// Runs `f` on the component behind `c`: refuses NULL and foreign pointers, turns a panic
/// into fmi2Fatal and flushes the log.
///
/// # Safety
/// `c` must be NULL or a pointer returned by [`instantiate`] for the same `S` and not yet
/// freed (a freed or foreign pointer is detected by its marker on a best-effort basis).
unsafe fn with<S: Slave>(
    c: fmi2Component,
    call: &'static str,
    f: impl FnOnce(&mut Instance<S>) -> Status,
) -> fmi2Status {
    // SAFETY: by this function's contract.
    unsafe { with_parts::<S>(c, call, |i, _| f(i)) }
}

/// Like [`with`], with the instance's FMU states beside the instance.
///
/// # Safety
/// As for [`with`].
unsafe fn with_parts<S: Slave>(
    c: fmi2Component,
    call: &'static str,
    f: impl FnOnce(&mut Instance<S>, &mut Vec<Box<StateBox<S>>>) -> Status,
) -> fmi2Status {
    if c.is_null() {
        return fmi2Status_fmi2Error;
    }
    // SAFETY: c is non-NULL and, by the contract above, points to a component of some FMU
    // library of this layer; each starts with a Header, read before anything else.
    if unsafe { *(c as *const Header) } != header(MAGIC) {
        return fmi2Status_fmi2Error;
    }
    // SAFETY: the header says that this library made it for S.
    let component = unsafe { &mut *(c as *mut Component<S>) };
    let result = catch_unwind(AssertUnwindSafe(|| {
        f(&mut component.instance, &mut component.states)
    }));
    let status = match result {
        Ok(s) => s,
        Err(panic) => {
            let what = panic
                .downcast_ref::<&str>()
                .map(|s| s.to_string())
                .or_else(|| panic.downcast_ref::<String>().cloned())
                .unwrap_or_else(|| "panic".to_string());
            component.instance.fatal(call, &what);
            Status::Fatal
        }
    };
    let records = component.instance.take_log();
    // The flush, too, must not unwind into the caller.
    let _ = catch_unwind(AssertUnwindSafe(|| {
        send(
            component.logger,
            component.environment,
            &component.name,
            records,
        )
    }));
    to_c(status)
}

/// Like [`with`], after checking that the state allows `call`: an illegal call is refused as
/// such, whatever its arguments.
///
/// # Safety
/// As for [`with`].
unsafe fn checked<S: Slave>(
    c: fmi2Component,
    call: Call,
    f: impl FnOnce(&mut Instance<S>) -> Status,
) -> fmi2Status {
    // SAFETY: by this function's contract.
    unsafe {
        with::<S>(c, call.name(), |i| match i.enter(call) {
            Ok(()) => f(i),
            Err(s) => s,
        })
    }
}

/// Like [`checked`], with the instance's FMU states beside the instance.
///
/// # Safety
/// As for [`with`].
unsafe fn with_states<S: Slave>(
    c: fmi2Component,
    call: Call,
    f: impl FnOnce(&mut Instance<S>, &mut Vec<Box<StateBox<S>>>) -> Status,
) -> fmi2Status {
    // SAFETY: by this function's contract.
    unsafe {
        with_parts::<S>(c, call.name(), |i, states| match i.enter(call) {
            Ok(()) => f(i, states),
            Err(s) => s,
        })
    }
}

/// Reads a C string that may be NULL.
///
/// # Safety
/// `s` must be NULL or point to a NUL-terminated string.
unsafe fn text<'a>(s: fmi2String) -> Option<&'a str> {
    if s.is_null() {
        None
    } else {
        // SAFETY: non-NULL and NUL-terminated by the contract above.
        Some(
            unsafe { CStr::from_ptr(s) }
                .to_str()
                .unwrap_or("<invalid UTF-8>"),
        )
    }
}

/// Makes a slice from a C array; `None` when the pointer is NULL and n > 0.
///
/// # Safety
/// `p` must be NULL or point to at least `n` valid elements.
unsafe fn slice<'a, T>(p: *const T, n: usize) -> Option<&'a [T]> {
    if n == 0 {
        Some(&[])
    } else if p.is_null() {
        None
    } else {
        // SAFETY: non-NULL with n elements by the contract above.
        Some(unsafe { std::slice::from_raw_parts(p, n) })
    }
}

/// Like [`slice`], for an output array.
///
/// # Safety
/// `p` must be NULL or point to at least `n` writable elements.
unsafe fn slice_mut<'a, T>(p: *mut T, n: usize) -> Option<&'a mut [T]> {
    if n == 0 {
        Some(&mut [])
    } else if p.is_null() {
        None
    } else {
        // SAFETY: non-NULL with n writable elements by the contract above.
        Some(unsafe { std::slice::from_raw_parts_mut(p, n) })
    }
}

fn null(instance: &mut Instance<impl Slave>, call: Call, what: &str) -> Status {
    instance.fail(call, format!("{what} is NULL"))
}

/// fmi2Instantiate.
///
/// # Safety
/// Strings must be NULL or NUL-terminated; `functions` NULL or a valid pointer.
pub unsafe fn instantiate<S: Slave>(
    instance_name: fmi2String,
    fmu_type: fmi2Type,
    guid: fmi2String,
    _resource_location: fmi2String,
    functions: *const fmi2CallbackFunctions,
    _visible: fmi2Boolean,
    logging_on: fmi2Boolean,
) -> fmi2Component {
    let result = catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: by this function's contract.
        let (name, guid) = unsafe { (text(instance_name), text(guid)) };
        // SAFETY: non-NULL pointers to the importer's callbacks, copied at once.
        let callbacks = unsafe { functions.as_ref() }.copied();
        let (logger, environment) = callbacks
            .map(|f| (f.logger, f.componentEnvironment))
            .unwrap_or((None, std::ptr::null_mut()));
        let info = S::info();
        let refuse = |why: String| {
            let records = vec![LogRecord {
                status: Status::Error,
                category: "logStatusError",
                message: format!("fmi2Instantiate: {why}"),
            }];
            send(logger, environment, &c_text(name.unwrap_or("")), records);
            std::ptr::null_mut()
        };
        if callbacks.is_none() {
            return refuse("functions is NULL".into());
        }
        let name = match name {
            Some(n) if !n.trim().is_empty() => n,
            Some(n) => {
                return refuse(format!(
                    "instanceName {n:?} is not allowed: it must have at least one character \
                     that is not white space"
                ));
            }
            None => return refuse("instanceName is NULL".into()),
        };
        let interface = match fmu_type {
            t if t == fmi2Type_fmi2ModelExchange => Interface::ModelExchange,
            t if t == fmi2Type_fmi2CoSimulation => Interface::CoSimulation,
            _ => {
                return refuse(format!(
                    "fmuType = {fmu_type} is not allowed: it must be fmi2ModelExchange (0) or \
                     fmi2CoSimulation (1)"
                ));
            }
        };
        match guid {
            Some(g) if g == info.guid => {}
            other => {
                return refuse(format!(
                    "fmuGUID {:?} does not match {} of {} {} (is the modelDescription from another build?)",
                    other.unwrap_or("NULL"),
                    info.guid,
                    info.model_identifier,
                    info.version
                ));
            }
        }
        let mut instance = Instance::<S>::new(name, interface, logging_on != 0);
        let records = instance.take_log();
        let component = Box::new(Component {
            header: header(MAGIC),
            states: Vec::new(),
            logger,
            environment,
            name: c_text(name),
            instance,
        });
        send(logger, environment, &component.name, records);
        Box::into_raw(component) as fmi2Component
    }));
    result.unwrap_or(std::ptr::null_mut())
}

/// fmi2FreeInstance.
///
/// # Safety
/// As for [`with`].
pub unsafe fn free_instance<S: Slave>(c: fmi2Component) {
    if c.is_null() {
        return;
    }
    // SAFETY: by this function's contract; the marker check refuses foreign pointers.
    let status = unsafe { with::<S>(c, "fmi2FreeInstance", |i| i.free()) };
    if status == fmi2Status_fmi2Error {
        return;
    }
    // SAFETY: a live component made by Box::into_raw in instantiate (with() has checked its
    // header); the markers are cleared before it is dropped, with all its FMU states, so
    // that a second free, or a state used after it, is refused where the memory is still
    // readable.
    unsafe {
        let mut component = Box::from_raw(c as *mut Component<S>);
        component.header.magic = 0;
        for state in &mut component.states {
            state.header.magic = 0;
        }
        drop(component);
    }
}

macro_rules! forward {
    ($fn:ident, $name:literal ($($arg:ident: $ty:ty),*) => |$i:ident| $body:expr) => {
        #[doc = $name]
        ///
        /// # Safety
        /// As for `with`.
        pub unsafe fn $fn<S: Slave>(c: fmi2Component $(, $arg: $ty)*) -> fmi2Status {
            // SAFETY: by this function's contract.
            unsafe { with::<S>(c, $name, |$i| $body) }
        }
    };
}

/// fmi2SetDebugLogging.
///
/// # Safety
/// As for [`with`]; `categories` NULL or `n` valid strings.
pub unsafe fn set_debug_logging<S: Slave>(
    c: fmi2Component,
    on: fmi2Boolean,
    n: usize,
    categories: *const fmi2String,
) -> fmi2Status {
    // SAFETY: by this function's contract.
    unsafe {
        checked::<S>(c, Call::SetDebugLogging, |i| {
            if let Err(s) = i.enter(Call::SetDebugLogging) {
                return s;
            }
            let Some(list) = slice(categories, n) else {
                return null(i, Call::SetDebugLogging, "categories");
            };
            let mut names = Vec::with_capacity(n);
            for &p in list {
                match text(p) {
                    Some(s) => names.push(s),
                    None => return null(i, Call::SetDebugLogging, "a category"),
                }
            }
            i.set_debug_logging(on != 0, &names)
        })
    }
}

forward!(setup_experiment, "fmi2SetupExperiment"(_tolerance_defined: fmi2Boolean,
    _tolerance: fmi2Real, start: fmi2Real, stop_defined: fmi2Boolean, stop: fmi2Real)
    => |i| i.setup_experiment(start, (stop_defined != 0).then_some(stop)));
forward!(enter_initialization_mode, "fmi2EnterInitializationMode"()
    => |i| i.enter_initialization_mode());
forward!(exit_initialization_mode, "fmi2ExitInitializationMode"()
    => |i| i.exit_initialization_mode());
forward!(terminate, "fmi2Terminate"() => |i| i.terminate());
forward!(reset, "fmi2Reset"() => |i| i.reset());
forward!(do_step, "fmi2DoStep"(t: fmi2Real, h: fmi2Real, _no_set_prior: fmi2Boolean)
    => |i| i.do_step(t, h));

/// fmi2GetReal and fmi2GetInteger, for the C type `T` of the call.
///
/// # Safety
/// As for [`with`]; `vr` and `value` NULL or valid for `n` elements.
pub unsafe fn get_values<S: Slave, T>(
    c: fmi2Component,
    call: Call,
    base: BaseType,
    vr: *const fmi2ValueReference,
    n: usize,
    value: *mut T,
    to_c: fn(f64) -> T,
) -> fmi2Status {
    // SAFETY: by this function's contract.
    unsafe {
        checked::<S>(c, call, |i| {
            let Some(vrs) = slice(vr, n) else {
                return null(i, call, "vr[]");
            };
            let Some(out) = slice_mut(value, n) else {
                return null(i, call, "value[]");
            };
            i.get(call, base, vrs, |k, v| out[k] = to_c(v))
        })
    }
}

/// fmi2SetReal and fmi2SetInteger, for the C type `T` of the call.
///
/// # Safety
/// As for [`get_values`].
pub unsafe fn set_values<S: Slave, T: Copy>(
    c: fmi2Component,
    call: Call,
    base: BaseType,
    vr: *const fmi2ValueReference,
    n: usize,
    value: *const T,
    from_c: fn(T) -> f64,
) -> fmi2Status {
    // SAFETY: by this function's contract.
    unsafe {
        checked::<S>(c, call, |i| {
            let Some(vrs) = slice(vr, n) else {
                return null(i, call, "vr[]");
            };
            let Some(values) = slice(value, n) else {
                return null(i, call, "value[]");
            };
            i.set(call, base, vrs, |k| from_c(values[k]))
        })
    }
}

/// fmi2GetBoolean, fmi2GetString, fmi2SetBoolean, fmi2SetString: there are no such
/// variables, so only an empty list succeeds.
///
/// # Safety
/// As for [`with`]; `vr` NULL or valid for `n` elements; `values` NULL or valid.
pub unsafe fn no_such_variables<S: Slave>(
    c: fmi2Component,
    call: Call,
    type_name: &'static str,
    vr: *const fmi2ValueReference,
    n: usize,
    values: *const std::ffi::c_void,
) -> fmi2Status {
    // SAFETY: by this function's contract.
    unsafe {
        checked::<S>(c, call, |i| {
            let Some(vrs) = slice(vr, n) else {
                return null(i, call, "vr[]");
            };
            if n > 0 && values.is_null() {
                return null(i, call, "value[]");
            }
            i.no_variables_of_type(call, type_name, vrs)
        })
    }
}

/// An optional function that this FMU does not provide.
///
/// # Safety
/// As for [`with`].
pub unsafe fn unsupported<S: Slave>(
    c: fmi2Component,
    call: Call,
    flag: &'static str,
) -> fmi2Status {
    // SAFETY: by this function's contract.
    unsafe { with::<S>(c, call.name(), |i| i.unsupported(call, flag)) }
}

/// The fmi2Get*Status functions: this FMU never computes asynchronously, so the only
/// answers are the last successful time and "not terminated".
///
/// # Safety
/// As for [`with`]; `value` NULL or valid.
pub unsafe fn get_status<S: Slave, T>(
    c: fmi2Component,
    call: &'static str,
    kind: fmi2StatusKind,
    value: *mut T,
    answer: impl FnOnce(fmi2StatusKind, f64) -> Option<T>,
) -> fmi2Status {
    let call = Call::GetStatus(call);
    // SAFETY: by this function's contract.
    unsafe {
        checked::<S>(c, call, |i| {
            if let Err(s) = i.enter(call) {
                return s;
            }
            if value.is_null() {
                return null(i, call, "value");
            }
            match answer(kind, i.time()) {
                Some(v) => {
                    // SAFETY: non-NULL, provided by the caller for one value.
                    *value = v;
                    Status::Ok
                }
                None => i.discard(
                    call,
                    format!(
                        "status kind {kind} is not available: this FMU never returns fmi2Pending"
                    ),
                ),
            }
        })
    }
}

/// Marks a live FMU state, and one that was freed (and is kept until reused or until its
/// instance is freed), so that a pointer that is neither is refused.
const STATE_MAGIC: u64 = 0x4557_425f_5354_4154; // "EWB_STAT"
const FREED_STATE_MAGIC: u64 = 0x4557_425f_4652_4545; // "EWB_FREE"

/// What an fmi2FMUstate points to.
#[repr(C)]
pub struct StateBox<S: Slave> {
    header: Header,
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
    let call = Call::FmuState("fmi2GetFMUstate");
    // SAFETY: by this function's contract.
    unsafe {
        with_states::<S>(c, call, |i, states| {
            if out.is_null() {
                return null(i, call, "FMUstate");
            }
            let reuse = match (*out).is_null() {
                true => None,
                false => match own(states, *out) {
                    Some(k) if states[k].snapshot.is_some() => Some(k),
                    _ => {
                        return i.fail(
                            call,
                            "*FMUstate is neither NULL nor a live FMU state of this instance",
                        );
                    }
                },
            };
            let snapshot = match i.snapshot() {
                Ok(snapshot) => snapshot,
                Err(s) => return s,
            };
            match reuse {
                Some(k) => states[k].snapshot = Some(snapshot),
                None => *out = store(states, snapshot),
            }
            Status::Ok
        })
    }
}

/// fmi2SetFMUstate.
///
/// # Safety
/// As for [`with`]; `state` as for [`resolve`].
pub unsafe fn set_fmu_state<S: Slave>(c: fmi2Component, state: fmi2FMUstate) -> fmi2Status {
    let call = Call::FmuState("fmi2SetFMUstate");
    // SAFETY: by this function's contract.
    unsafe {
        with_states::<S>(c, call, |i, states| match resolve(states, state) {
            Ok(snapshot) => i.restore(snapshot),
            Err(e) => i.fail(call, e),
        })
    }
}

/// fmi2FreeFMUstate: only the instance that made a state frees it.
///
/// # Safety
/// As for [`with`]; `state` NULL or valid, `*state` as for [`resolve`].
pub unsafe fn free_fmu_state<S: Slave>(c: fmi2Component, state: *mut fmi2FMUstate) -> fmi2Status {
    let call = Call::FmuState("fmi2FreeFMUstate");
    // SAFETY: by this function's contract.
    unsafe {
        with_states::<S>(c, call, |i, states| {
            if state.is_null() {
                return null(i, call, "FMUstate");
            }
            if (*state).is_null() {
                return Status::Ok;
            }
            match own(states, *state) {
                Some(k) if states[k].snapshot.is_some() => {
                    states[k].snapshot = None;
                    states[k].header.magic = FREED_STATE_MAGIC;
                    *state = std::ptr::null_mut();
                    Status::Ok
                }
                Some(_) => i.fail(call, "*FMUstate was already freed"),
                None => match resolve(states, *state) {
                    Ok(_) => i.fail(
                        call,
                        "*FMUstate was made by another instance: free it with that instance",
                    ),
                    Err(e) => i.fail(call, format!("*{e}")),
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
    let call = Call::FmuState("fmi2SerializedFMUstateSize");
    // SAFETY: by this function's contract.
    unsafe {
        with_states::<S>(c, call, |i, states| {
            let snapshot = match resolve(states, state) {
                Ok(snapshot) => snapshot,
                Err(e) => return i.fail(call, e),
            };
            if size.is_null() {
                return null(i, call, "size");
            }
            *size = snapshot.serialize(i.info().model_identifier).len();
            Status::Ok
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
    let call = Call::FmuState("fmi2SerializeFMUstate");
    // SAFETY: by this function's contract.
    unsafe {
        with_states::<S>(c, call, |i, states| {
            let snapshot = match resolve(states, state) {
                Ok(snapshot) => snapshot,
                Err(e) => return i.fail(call, e),
            };
            let bytes = snapshot.serialize(i.info().model_identifier);
            if size != bytes.len() {
                let msg = format!("size = {size}: this FMU state takes {} bytes", bytes.len());
                return i.fail(call, msg);
            }
            let Some(out) = slice_mut(buffer as *mut u8, size) else {
                return null(i, call, "serializedState");
            };
            out.copy_from_slice(&bytes);
            Status::Ok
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
    let call = Call::FmuState("fmi2DeSerializeFMUstate");
    // SAFETY: by this function's contract.
    unsafe {
        with_states::<S>(c, call, |i, states| {
            if out.is_null() {
                return null(i, call, "FMUstate");
            }
            let Some(bytes) = slice(buffer as *const u8, size) else {
                return null(i, call, "serializedState");
            };
            match Snapshot::<S>::deserialize(bytes, i.info(), i.interface()) {
                Ok(snapshot) => {
                    out.write(store(states, snapshot));
                    Status::Ok
                }
                Err(e) => i.fail(call, e),
            }
        })
    }
}

/// fmi2SetRealInputDerivatives.
///
/// # Safety
/// As for [`with`]; arrays NULL or valid for `n` elements.
pub unsafe fn set_input_derivatives<S: Slave>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    n: usize,
    order: *const fmi2Integer,
    value: *const fmi2Real,
) -> fmi2Status {
    let call = Call::SetRealInputDerivatives;
    // SAFETY: by this function's contract.
    unsafe {
        checked::<S>(c, call, |i| {
            match (slice(vr, n), slice(order, n), slice(value, n)) {
                (Some(v), Some(o), Some(x)) => i.set_input_derivatives(v, o, x),
                _ => null(i, call, "vr[], order[] or value[]"),
            }
        })
    }
}

/// fmi2GetRealOutputDerivatives.
///
/// # Safety
/// As for [`with`]; arrays NULL or valid for `n` elements.
pub unsafe fn get_output_derivatives<S: Slave>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    n: usize,
    order: *const fmi2Integer,
    value: *mut fmi2Real,
) -> fmi2Status {
    let call = Call::GetRealOutputDerivatives;
    // SAFETY: by this function's contract.
    unsafe {
        checked::<S>(c, call, |i| {
            match (slice(vr, n), slice(order, n), slice_mut(value, n)) {
                (Some(v), Some(o), Some(x)) => i.get_output_derivatives(v, o, x),
                _ => null(i, call, "vr[], order[] or value[]"),
            }
        })
    }
}

/// fmi2GetDirectionalDerivative.
///
/// # Safety
/// As for [`with`]; arrays NULL or valid for their lengths.
pub unsafe fn directional_derivative<S: Slave>(
    c: fmi2Component,
    unknowns: *const fmi2ValueReference,
    n_unknown: usize,
    knowns: *const fmi2ValueReference,
    n_known: usize,
    seed: *const fmi2Real,
    out: *mut fmi2Real,
) -> fmi2Status {
    let call = Call::GetDirectionalDerivative;
    // SAFETY: by this function's contract.
    unsafe {
        checked::<S>(c, call, |i| {
            match (
                slice(unknowns, n_unknown),
                slice(knowns, n_known),
                slice(seed, n_known),
                slice_mut(out, n_unknown),
            ) {
                (Some(u), Some(k), Some(d), Some(o)) => i.directional_derivative(u, k, d, o),
                _ => null(
                    i,
                    call,
                    "vUnknown_ref[], vKnown_ref[], dvKnown[] or dvUnknown[]",
                ),
            }
        })
    }
}

/// fmi2EnterEventMode, fmi2EnterContinuousTimeMode: moves between the ME modes.
///
/// # Safety
/// As for [`with`].
pub unsafe fn transition<S: Slave>(c: fmi2Component, call: Call, to: State) -> fmi2Status {
    // SAFETY: by this function's contract.
    unsafe { with::<S>(c, call.name(), |i| i.transition(call, to)) }
}

/// fmi2NewDiscreteStates: this model has no discrete states and no events.
///
/// # Safety
/// As for [`with`]; `info` NULL or valid.
pub unsafe fn new_discrete_states<S: Slave>(
    c: fmi2Component,
    info: *mut fmi2EventInfo,
) -> fmi2Status {
    let call = Call::NewDiscreteStates;
    // SAFETY: by this function's contract.
    unsafe {
        checked::<S>(c, call, |i| {
            let Some(info) = info.as_mut() else {
                return null(i, call, "fmi2EventInfo");
            };
            *info = fmi2EventInfo::default();
            i.transition(call, State::EventMode)
        })
    }
}

/// fmi2CompletedIntegratorStep: never asks for an event or the end.
///
/// # Safety
/// As for [`with`]; the flags NULL or valid.
pub unsafe fn completed_integrator_step<S: Slave>(
    c: fmi2Component,
    enter_event_mode: *mut fmi2Boolean,
    terminate: *mut fmi2Boolean,
) -> fmi2Status {
    let call = Call::CompletedIntegratorStep;
    // SAFETY: by this function's contract.
    unsafe {
        checked::<S>(c, call, |i| {
            if enter_event_mode.is_null() || terminate.is_null() {
                return null(i, call, "enterEventMode or terminateSimulation");
            }
            *enter_event_mode = 0;
            *terminate = 0;
            Status::Ok
        })
    }
}

/// fmi2SetTime.
///
/// # Safety
/// As for [`with`].
pub unsafe fn set_time<S: Slave>(c: fmi2Component, t: fmi2Real) -> fmi2Status {
    // SAFETY: by this function's contract.
    unsafe { with::<S>(c, "fmi2SetTime", |i| i.set_time(t)) }
}

/// The state-vector functions: fmi2SetContinuousStates, fmi2GetContinuousStates,
/// fmi2GetDerivatives, fmi2GetNominalsOfContinuousStates.
///
/// # Safety
/// As for [`with`]; `x` NULL or valid for `n` elements.
pub unsafe fn state_vector<S: Slave>(
    c: fmi2Component,
    call: Call,
    x: *mut fmi2Real,
    n: usize,
) -> fmi2Status {
    // SAFETY: by this function's contract.
    unsafe {
        checked::<S>(c, call, |i| {
            let Some(v) = slice_mut(x, n) else {
                return null(i, call, "the state array");
            };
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
/// As for [`with`].
pub unsafe fn event_indicators<S: Slave>(c: fmi2Component, n: usize) -> fmi2Status {
    // SAFETY: by this function's contract.
    unsafe { with::<S>(c, "fmi2GetEventIndicators", |i| i.get_event_indicators(n)) }
}

/// The platform and version strings.
pub fn types_platform() -> *const c_char {
    fmi2TypesPlatform.as_ptr() as *const c_char
}

pub fn version() -> *const c_char {
    fmi2Version.as_ptr() as *const c_char
}

/// Defines the unprefixed FMI 2.0 Co-Simulation functions for one [`Slave`] type. Use it
/// once, in the crate that builds the FMU's shared library.
#[macro_export]
macro_rules! export_fmu {
    ($slave:ty) => {
        mod fmi2_exports {
            #![allow(non_snake_case, clippy::missing_safety_doc)]
            use $crate::export as x;
            use $crate::instance::{Call, State};
            use $crate::sys::*;
            use $crate::variables::BaseType;
            type S = $slave;

            #[unsafe(no_mangle)]
            pub extern "C" fn fmi2GetTypesPlatform() -> *const std::ffi::c_char {
                x::types_platform()
            }
            #[unsafe(no_mangle)]
            pub extern "C" fn fmi2GetVersion() -> *const std::ffi::c_char {
                x::version()
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2Instantiate(
                name: fmi2String,
                ty: fmi2Type,
                guid: fmi2String,
                resources: fmi2String,
                functions: *const fmi2CallbackFunctions,
                visible: fmi2Boolean,
                logging: fmi2Boolean,
            ) -> fmi2Component {
                // SAFETY: the importer passes what fmi2Instantiate's contract asks for.
                unsafe {
                    x::instantiate::<S>(name, ty, guid, resources, functions, visible, logging)
                }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2FreeInstance(c: fmi2Component) {
                // SAFETY: c is what fmi2Instantiate returned, or is refused.
                unsafe { x::free_instance::<S>(c) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetDebugLogging(
                c: fmi2Component,
                on: fmi2Boolean,
                n: usize,
                categories: *const fmi2String,
            ) -> fmi2Status {
                // SAFETY: pointers are checked inside.
                unsafe { x::set_debug_logging::<S>(c, on, n, categories) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetupExperiment(
                c: fmi2Component,
                td: fmi2Boolean,
                tol: fmi2Real,
                start: fmi2Real,
                sd: fmi2Boolean,
                stop: fmi2Real,
            ) -> fmi2Status {
                // SAFETY: c is checked inside.
                unsafe { x::setup_experiment::<S>(c, td, tol, start, sd, stop) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2EnterInitializationMode(c: fmi2Component) -> fmi2Status {
                // SAFETY: c is checked inside.
                unsafe { x::enter_initialization_mode::<S>(c) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2ExitInitializationMode(c: fmi2Component) -> fmi2Status {
                // SAFETY: c is checked inside.
                unsafe { x::exit_initialization_mode::<S>(c) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2Terminate(c: fmi2Component) -> fmi2Status {
                // SAFETY: c is checked inside.
                unsafe { x::terminate::<S>(c) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2Reset(c: fmi2Component) -> fmi2Status {
                // SAFETY: c is checked inside.
                unsafe { x::reset::<S>(c) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetReal(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: usize,
                v: *mut fmi2Real,
            ) -> fmi2Status {
                // SAFETY: pointers are checked inside.
                unsafe {
                    x::get_values::<S, fmi2Real>(
                        c,
                        Call::GetValues("fmi2GetReal"),
                        BaseType::Real,
                        vr,
                        n,
                        v,
                        |v| v,
                    )
                }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetInteger(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: usize,
                v: *mut fmi2Integer,
            ) -> fmi2Status {
                // SAFETY: pointers are checked inside.
                unsafe {
                    x::get_values::<S, fmi2Integer>(
                        c,
                        Call::GetValues("fmi2GetInteger"),
                        BaseType::Integer,
                        vr,
                        n,
                        v,
                        |v| v as fmi2Integer,
                    )
                }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetBoolean(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: usize,
                v: *mut fmi2Boolean,
            ) -> fmi2Status {
                // SAFETY: pointers are checked inside.
                unsafe {
                    x::no_such_variables::<S>(
                        c,
                        Call::GetValues("fmi2GetBoolean"),
                        "Boolean",
                        vr,
                        n,
                        v as *const _,
                    )
                }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetString(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: usize,
                v: *mut fmi2String,
            ) -> fmi2Status {
                // SAFETY: pointers are checked inside.
                unsafe {
                    x::no_such_variables::<S>(
                        c,
                        Call::GetValues("fmi2GetString"),
                        "String",
                        vr,
                        n,
                        v as *const _,
                    )
                }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetReal(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: usize,
                v: *const fmi2Real,
            ) -> fmi2Status {
                // SAFETY: pointers are checked inside.
                unsafe {
                    x::set_values::<S, fmi2Real>(
                        c,
                        Call::SetValues("fmi2SetReal"),
                        BaseType::Real,
                        vr,
                        n,
                        v,
                        |v| v,
                    )
                }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetInteger(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: usize,
                v: *const fmi2Integer,
            ) -> fmi2Status {
                // SAFETY: pointers are checked inside.
                unsafe {
                    x::set_values::<S, fmi2Integer>(
                        c,
                        Call::SetValues("fmi2SetInteger"),
                        BaseType::Integer,
                        vr,
                        n,
                        v,
                        f64::from,
                    )
                }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetBoolean(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: usize,
                v: *const fmi2Boolean,
            ) -> fmi2Status {
                // SAFETY: pointers are checked inside.
                unsafe {
                    x::no_such_variables::<S>(
                        c,
                        Call::SetValues("fmi2SetBoolean"),
                        "Boolean",
                        vr,
                        n,
                        v as *const _,
                    )
                }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetString(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: usize,
                v: *const fmi2String,
            ) -> fmi2Status {
                // SAFETY: pointers are checked inside.
                unsafe {
                    x::no_such_variables::<S>(
                        c,
                        Call::SetValues("fmi2SetString"),
                        "String",
                        vr,
                        n,
                        v as *const _,
                    )
                }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetFMUstate(
                c: fmi2Component,
                s: *mut fmi2FMUstate,
            ) -> fmi2Status {
                // SAFETY: pointers are checked inside.
                unsafe { x::get_fmu_state::<S>(c, s) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetFMUstate(
                c: fmi2Component,
                s: fmi2FMUstate,
            ) -> fmi2Status {
                // SAFETY: pointers are checked inside.
                unsafe { x::set_fmu_state::<S>(c, s) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2FreeFMUstate(
                c: fmi2Component,
                s: *mut fmi2FMUstate,
            ) -> fmi2Status {
                // SAFETY: pointers are checked inside.
                unsafe { x::free_fmu_state::<S>(c, s) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SerializedFMUstateSize(
                c: fmi2Component,
                s: fmi2FMUstate,
                n: *mut usize,
            ) -> fmi2Status {
                // SAFETY: pointers are checked inside.
                unsafe { x::serialized_size::<S>(c, s, n) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SerializeFMUstate(
                c: fmi2Component,
                s: fmi2FMUstate,
                b: *mut fmi2Byte,
                n: usize,
            ) -> fmi2Status {
                // SAFETY: pointers are checked inside.
                unsafe { x::serialize_fmu_state::<S>(c, s, b, n) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2DeSerializeFMUstate(
                c: fmi2Component,
                b: *const fmi2Byte,
                n: usize,
                s: *mut fmi2FMUstate,
            ) -> fmi2Status {
                // SAFETY: pointers are checked inside.
                unsafe { x::deserialize_fmu_state::<S>(c, b, n, s) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetDirectionalDerivative(
                c: fmi2Component,
                u: *const fmi2ValueReference,
                nu: usize,
                k: *const fmi2ValueReference,
                nk: usize,
                dk: *const fmi2Real,
                du: *mut fmi2Real,
            ) -> fmi2Status {
                // SAFETY: pointers are checked inside.
                unsafe { x::directional_derivative::<S>(c, u, nu, k, nk, dk, du) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetRealInputDerivatives(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: usize,
                o: *const fmi2Integer,
                v: *const fmi2Real,
            ) -> fmi2Status {
                // SAFETY: pointers are checked inside.
                unsafe { x::set_input_derivatives::<S>(c, vr, n, o, v) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetRealOutputDerivatives(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: usize,
                o: *const fmi2Integer,
                v: *mut fmi2Real,
            ) -> fmi2Status {
                // SAFETY: pointers are checked inside.
                unsafe { x::get_output_derivatives::<S>(c, vr, n, o, v) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2DoStep(
                c: fmi2Component,
                t: fmi2Real,
                h: fmi2Real,
                no_prior: fmi2Boolean,
            ) -> fmi2Status {
                // SAFETY: c is checked inside.
                unsafe { x::do_step::<S>(c, t, h, no_prior) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2EnterEventMode(c: fmi2Component) -> fmi2Status {
                // SAFETY: c is checked inside.
                unsafe { x::transition::<S>(c, Call::EnterEventMode, State::EventMode) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2NewDiscreteStates(
                c: fmi2Component,
                e: *mut fmi2EventInfo,
            ) -> fmi2Status {
                // SAFETY: pointers are checked inside.
                unsafe { x::new_discrete_states::<S>(c, e) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2EnterContinuousTimeMode(c: fmi2Component) -> fmi2Status {
                // SAFETY: c is checked inside.
                unsafe {
                    x::transition::<S>(c, Call::EnterContinuousTimeMode, State::ContinuousTimeMode)
                }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2CompletedIntegratorStep(
                c: fmi2Component,
                _no_prior: fmi2Boolean,
                e: *mut fmi2Boolean,
                t: *mut fmi2Boolean,
            ) -> fmi2Status {
                // SAFETY: pointers are checked inside.
                unsafe { x::completed_integrator_step::<S>(c, e, t) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetTime(c: fmi2Component, t: fmi2Real) -> fmi2Status {
                // SAFETY: c is checked inside.
                unsafe { x::set_time::<S>(c, t) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetContinuousStates(
                c: fmi2Component,
                v: *const fmi2Real,
                n: usize,
            ) -> fmi2Status {
                // SAFETY: pointers are checked inside; the array is only read.
                unsafe { x::state_vector::<S>(c, Call::SetContinuousStates, v as *mut fmi2Real, n) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetContinuousStates(
                c: fmi2Component,
                v: *mut fmi2Real,
                n: usize,
            ) -> fmi2Status {
                // SAFETY: pointers are checked inside.
                unsafe { x::state_vector::<S>(c, Call::GetContinuousStates, v, n) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetDerivatives(
                c: fmi2Component,
                v: *mut fmi2Real,
                n: usize,
            ) -> fmi2Status {
                // SAFETY: pointers are checked inside.
                unsafe { x::state_vector::<S>(c, Call::GetDerivatives, v, n) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetNominalsOfContinuousStates(
                c: fmi2Component,
                v: *mut fmi2Real,
                n: usize,
            ) -> fmi2Status {
                // SAFETY: pointers are checked inside.
                unsafe { x::state_vector::<S>(c, Call::GetNominalsOfContinuousStates, v, n) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetEventIndicators(
                c: fmi2Component,
                _v: *mut fmi2Real,
                n: usize,
            ) -> fmi2Status {
                // SAFETY: c is checked inside; with n = 0 nothing is written.
                unsafe { x::event_indicators::<S>(c, n) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2CancelStep(c: fmi2Component) -> fmi2Status {
                // SAFETY: c is checked inside.
                unsafe { x::unsupported::<S>(c, Call::CancelStep, "canRunAsynchronuously = false") }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetStatus(
                c: fmi2Component,
                k: fmi2StatusKind,
                v: *mut fmi2Status,
            ) -> fmi2Status {
                // SAFETY: pointers are checked inside.
                unsafe { x::get_status::<S, fmi2Status>(c, "fmi2GetStatus", k, v, |_, _| None) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetRealStatus(
                c: fmi2Component,
                k: fmi2StatusKind,
                v: *mut fmi2Real,
            ) -> fmi2Status {
                // SAFETY: pointers are checked inside.
                unsafe {
                    x::get_status::<S, fmi2Real>(c, "fmi2GetRealStatus", k, v, |k, t| {
                        (k == fmi2StatusKind_fmi2LastSuccessfulTime).then_some(t)
                    })
                }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetIntegerStatus(
                c: fmi2Component,
                k: fmi2StatusKind,
                v: *mut fmi2Integer,
            ) -> fmi2Status {
                // SAFETY: pointers are checked inside.
                unsafe {
                    x::get_status::<S, fmi2Integer>(c, "fmi2GetIntegerStatus", k, v, |_, _| None)
                }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetBooleanStatus(
                c: fmi2Component,
                k: fmi2StatusKind,
                v: *mut fmi2Boolean,
            ) -> fmi2Status {
                // SAFETY: pointers are checked inside.
                unsafe {
                    x::get_status::<S, fmi2Boolean>(c, "fmi2GetBooleanStatus", k, v, |k, _| {
                        (k == fmi2StatusKind_fmi2Terminated).then_some(fmi2False as fmi2Boolean)
                    })
                }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetStringStatus(
                c: fmi2Component,
                k: fmi2StatusKind,
                v: *mut fmi2String,
            ) -> fmi2Status {
                // SAFETY: pointers are checked inside.
                unsafe {
                    x::get_status::<S, fmi2String>(c, "fmi2GetStringStatus", k, v, |_, _| None)
                }
            }
        }
    };
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::variables::{Causality, FmuInfo, Kind, Variability, Variable};

    /// A slave that panics when asked to step with the input 13.
    #[derive(Clone)]
    struct Panicky;

    impl Slave for Panicky {
        fn info() -> FmuInfo {
            let var = |name, causality, start| Variable {
                name,
                description: String::new(),
                causality,
                variability: Variability::Continuous,
                kind: Kind::Real {
                    unit: "1",
                    display_unit: None,
                    min: None,
                    max: None,
                },
                start,
                derivative: None,
            };
            FmuInfo {
                model_identifier: "Panicky",
                model_name: "Panicky".into(),
                description: String::new(),
                version: "0",
                guid: "{panicky}".into(),
                variables: vec![
                    var("u", Causality::Input, Some(0.0)),
                    var("y", Causality::Output, None),
                ],
                units: vec![],
                enumerations: vec![],
                log_categories: vec![],
                default_experiment: (0.0, 1.0, 0.1),
                output_dependencies: vec![],
                initial_dependencies: vec![],
                states: vec![],
                derivative_dependencies: vec![],
            }
        }
        fn check(_: &[f64]) -> Result<Vec<String>, String> {
            Ok(vec![])
        }
        fn new(_: &[f64]) -> Result<Self, String> {
            Ok(Panicky)
        }
        fn do_step(&mut self, values: &[f64], _: &[f64], _: f64) -> Result<(), String> {
            assert!(values[0] != 13.0, "unlucky input");
            Ok(())
        }
        fn output_derivative(&self, _: usize, _: &[f64], _: &[f64]) -> f64 {
            0.0
        }
        fn partial_derivative(&self, _: usize, _: usize, _: &[f64]) -> f64 {
            1.0
        }
        fn retune(&mut self, _: &[f64]) -> Result<(), String> {
            Ok(())
        }
        fn continuous(&self, _: usize, values: &[f64]) -> f64 {
            values[0]
        }
        fn continuous_partial(&self, _: usize, _: usize) -> f64 {
            1.0
        }
        fn save(&self) -> Vec<f64> {
            vec![]
        }
        fn restore(_: &[f64], _: &[f64]) -> Result<Self, String> {
            Ok(Panicky)
        }
        fn output(&self, _: usize, values: &[f64]) -> f64 {
            values[0]
        }
    }

    #[test]
    fn a_panic_is_answered_with_fatal_and_freezes_the_instance() {
        let callbacks = fmi2CallbackFunctions {
            logger: None,
            allocateMemory: None,
            freeMemory: None,
            stepFinished: None,
            componentEnvironment: std::ptr::null_mut(),
        };
        // SAFETY: valid strings and callbacks; the component is used until it is freed.
        unsafe {
            let c = instantiate::<Panicky>(
                c"p".as_ptr(),
                fmi2Type_fmi2CoSimulation,
                c"{panicky}".as_ptr(),
                std::ptr::null(),
                &callbacks,
                0,
                0,
            );
            assert!(!c.is_null());
            assert_eq!(
                setup_experiment::<Panicky>(c, 0, 0.0, 0.0, 0, 0.0),
                fmi2Status_fmi2OK
            );
            assert_eq!(enter_initialization_mode::<Panicky>(c), fmi2Status_fmi2OK);
            assert_eq!(exit_initialization_mode::<Panicky>(c), fmi2Status_fmi2OK);
            assert_eq!(
                set_values::<Panicky, f64>(
                    c,
                    Call::SetValues("fmi2SetReal"),
                    BaseType::Real,
                    [0].as_ptr(),
                    1,
                    [13.0].as_ptr(),
                    |v| v
                ),
                fmi2Status_fmi2OK
            );
            assert_eq!(do_step::<Panicky>(c, 0.0, 0.1, 1), fmi2Status_fmi2Fatal);
            let component = &*(c as *const Component<Panicky>);
            assert_eq!(
                component.instance.state(),
                super::super::instance::State::Fatal
            );
            // After fmi2Fatal only fmi2FreeInstance is allowed.
            assert_eq!(reset::<Panicky>(c), fmi2Status_fmi2Error);
            free_instance::<Panicky>(c);
        }
    }
}
