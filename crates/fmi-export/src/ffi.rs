//! The C boundary that every FMI version's front end shares: the object an instance pointer
//! points to ([`Component`]), its marker, the runner that checks the pointer, catches panics
//! and flushes the log (`with_parts`), C arrays and strings read safely, and the FMU-state
//! objects (`fmu_state`). FMI 2.0 and 3.0 pass the same things (an opaque instance pointer,
//! `u32` value references, NUL-terminated strings); only their loggers differ ([`Logger`]).

use crate::instance::{Call, Fault, Instance, LogRecord, Model, Outcome, Status};
use crate::state::Capability;
use crate::variables::{FmuInfo, ValueReference};
use std::ffi::{CStr, CString, c_char, c_void};
use std::panic::{AssertUnwindSafe, catch_unwind};

pub mod fmu_state;
pub use fmu_state::StateBox;

/// Marks a live component, so that a pointer that is not one is refused.
pub(crate) const MAGIC: u64 = 0x4649_5832_434f_4d50; // "FIX2COMP"

/// What an instance pointer or FMU state of this layer starts with, in any FMU library built
/// from it: the marker, and which library (and so which model type and FMI version) made it.
/// It is read before the pointer is taken for the model's type, so that another model's
/// pointer is refused rather than misread.
#[repr(C)]
#[derive(Clone, Copy, PartialEq)]
pub struct Header {
    pub(crate) magic: u64,
    pub(crate) library: usize,
}

/// One byte per loaded library: each FMU library links its own copy of this layer, and a
/// static has an address of its own (unlike a function, whose copies may differ or merge).
static LIBRARY: u8 = 0;

/// Identifies this library, and so the one model type it serves (an export macro is used
/// once per library): the address of [`LIBRARY`].
pub(crate) fn library_tag() -> usize {
    &LIBRARY as *const u8 as usize
}

/// The header of a live object of this library, with the given marker.
pub(crate) fn header(magic: u64) -> Header {
    Header {
        magic,
        library: library_tag(),
    }
}

/// The importer's logger, as each FMI version declares it.
#[derive(Clone, Copy)]
pub enum Logger {
    /// fmi2CallbackLogger and its componentEnvironment.
    Fmi2(fmi_sys::fmi2::fmi2CallbackLogger, *mut c_void),
    /// fmi3LogMessageCallback and its instanceEnvironment.
    Fmi3(fmi_sys::fmi3::fmi3LogMessageCallback, *mut c_void),
}

/// What an instance pointer (fmi2Component, fmi3Instance) points to.
#[repr(C)]
pub struct Component<S: Model> {
    pub(crate) header: Header,
    /// Every FMU state this instance made, live or freed: a freed one stays allocated,
    /// marked freed, until it is reused or the instance is freed, so that a stale pointer
    /// to it is refused without reading freed memory. Freeing the instance frees them all.
    pub(crate) states: Vec<Box<StateBox<S>>>,
    pub(crate) logger: Logger,
    pub(crate) name: CString,
    pub(crate) instance: Instance<S>,
}

impl<S: Model> Component<S> {
    /// A live component for `instance`, with the instance's first messages sent; the pointer
    /// the importer gets.
    pub(crate) fn into_raw(instance: Instance<S>, logger: Logger) -> *mut c_void {
        let mut component = Box::new(Component {
            header: header(MAGIC),
            states: Vec::new(),
            logger,
            name: c_text(&instance.name),
            instance,
        });
        let records = component.instance.take_log();
        send(logger, &component.name, records);
        Box::into_raw(component) as *mut c_void
    }
}

/// A call's status as the C enums of both versions number it.
pub(crate) fn to_c(status: Status) -> u32 {
    status as u32
}

/// A C string of `text`, every NUL replaced (so the conversion cannot fail; the default is
/// only a formality).
pub(crate) fn c_text(text: &str) -> CString {
    CString::new(text.replace('\0', "\\0")).unwrap_or_default()
}

/// Sends log records to the importer's logger. FMI 2.0's logger takes a format: the message
/// is passed as the argument of "%s", so a '%' in it is never read as a directive.
pub(crate) fn send(logger: Logger, name: &CStr, records: Vec<LogRecord>) {
    for r in records {
        let category = c_text(r.category);
        let message = c_text(&r.message);
        match logger {
            Logger::Fmi2(Some(log), environment) => {
                // SAFETY: the logger is the importer's function of the fmi2CallbackLogger
                // type; all strings are NUL-terminated and live until it returns.
                unsafe {
                    log(
                        environment,
                        name.as_ptr(),
                        to_c(r.status),
                        category.as_ptr(),
                        c"%s".as_ptr(),
                        message.as_ptr(),
                    );
                }
            }
            Logger::Fmi3(Some(log), environment) => {
                // SAFETY: the logger is the importer's function of the fmi3LogMessageCallback
                // type; both strings are NUL-terminated and live until it returns.
                unsafe {
                    log(
                        environment,
                        to_c(r.status),
                        category.as_ptr(),
                        message.as_ptr(),
                    );
                }
            }
            _ => return,
        }
    }
}

/// Sends one error of a call that has no instance (instantiation refused).
pub(crate) fn refuse(logger: Logger, name: &str, function: &str, why: &str) -> *mut c_void {
    let records = vec![LogRecord {
        status: Status::Error,
        category: "logStatusError",
        message: format!("{function}: {why}"),
    }];
    send(logger, &c_text(name), records);
    std::ptr::null_mut()
}

/// The instance name an instantiation was given: at least one character that is not white
/// space.
pub(crate) fn instance_name(name: Option<&str>) -> Result<&str, String> {
    match name {
        Some(n) if !n.trim().is_empty() => Ok(n),
        Some(n) => Err(format!(
            "instanceName {n:?} is not allowed: it must have at least one character that is not \
             white space"
        )),
        None => Err("instanceName is NULL".into()),
    }
}

/// Checks the GUID (FMI 2.0's `fmuGUID`, FMI 3.0's `instantiationToken`, named by `what`)
/// an instantiation was given against the FMU's.
pub(crate) fn check_token(info: &FmuInfo, what: &str, token: Option<&str>) -> Result<(), String> {
    match token {
        Some(g) if g == info.guid => Ok(()),
        other => Err(format!(
            "{what} {:?} does not match {} of {} {} (is the modelDescription from another build?)",
            other.unwrap_or("NULL"),
            info.guid,
            info.model_identifier,
            info.version
        )),
    }
}

/// Runs `f` on the component behind `c`, with the instance's FMU states beside the instance:
/// refuses NULL and foreign pointers (`Status::Error`, nothing read beyond the header), turns
/// a panic into Fatal and flushes the log.
///
/// # Safety
/// `c` must be NULL or a pointer that [`Component::into_raw`] returned for the same `S` and
/// not yet freed (a freed or foreign pointer is detected by its marker on a best-effort
/// basis).
pub(crate) unsafe fn with_parts<S: Model>(
    c: *mut c_void,
    call: Call,
    f: impl FnOnce(&mut Instance<S>, &mut Vec<Box<StateBox<S>>>) -> Status,
) -> Status {
    if c.is_null() {
        return Status::Error;
    }
    // SAFETY: c is non-NULL and, by the contract above, points to a component of some FMU
    // library of this layer; each starts with a Header, read before anything else.
    if unsafe { *(c as *const Header) } != header(MAGIC) {
        return Status::Error;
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
                .map(std::string::ToString::to_string)
                .or_else(|| panic.downcast_ref::<String>().cloned())
                .unwrap_or_else(|| "panic".to_string());
            let name = component.instance.function(call);
            component.instance.fatal(name, &what);
            Status::Fatal
        }
    };
    if component.instance.has_log() {
        let records = component.instance.take_log();
        // The flush, too, must not unwind into the caller.
        let _ = catch_unwind(AssertUnwindSafe(|| {
            send(component.logger, &component.name, records);
        }));
    }
    status
}

/// Runs one call on the component behind `c`, through [`Instance::run`]: the state check
/// once, then `body`; its fault is answered and logged there.
///
/// # Safety
/// As for `with_parts`.
pub(crate) unsafe fn checked<S: Model>(
    c: *mut c_void,
    call: Call,
    body: impl FnOnce(&mut Instance<S>) -> Outcome,
) -> Status {
    // SAFETY: by this function's contract.
    unsafe { with_parts::<S>(c, call, |i, _| i.run(call, body)) }
}

/// Like [`checked`], with the capability the call `needs` checked too, and the instance's FMU
/// states beside the instance.
///
/// # Safety
/// As for `with_parts`.
pub(crate) unsafe fn with_states<S: Model>(
    c: *mut c_void,
    call: Call,
    needs: Capability,
    body: impl FnOnce(&mut Instance<S>, &mut Vec<Box<StateBox<S>>>) -> Outcome,
) -> Status {
    // SAFETY: by this function's contract.
    unsafe {
        with_parts::<S>(c, call, |i, states| {
            i.run(call, |i| {
                i.require(needs)?;
                body(i, states)
            })
        })
    }
}

/// Frees the component behind `c` with all its FMU states, after the state machine's check.
///
/// # Safety
/// As for `with_parts`.
pub(crate) unsafe fn free<S: Model>(c: *mut c_void, call: Call) {
    if c.is_null() {
        return;
    }
    // SAFETY: by this function's contract; the marker check refuses foreign pointers.
    let status = unsafe { checked::<S>(c, call, Instance::free) };
    if status == Status::Error {
        return;
    }
    // SAFETY: a live component made by Box::into_raw in Component::into_raw (with_parts has
    // checked its header); the markers are cleared before it is dropped, with all its FMU
    // states, so that a second free, or a state used after it, is refused where the memory
    // is still readable.
    unsafe {
        let mut component = Box::from_raw(c as *mut Component<S>);
        component.header.magic = 0;
        for state in &mut component.states {
            state.header.magic = 0;
        }
        drop(component);
    }
}

/// Reads a C string that may be NULL.
///
/// # Safety
/// `s` must be NULL or point to a NUL-terminated string.
pub(crate) unsafe fn text<'a>(s: *const c_char) -> Option<&'a str> {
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
pub(crate) unsafe fn slice<'a, T>(p: *const T, n: usize) -> Option<&'a [T]> {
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
pub(crate) unsafe fn slice_mut<'a, T>(p: *mut T, n: usize) -> Option<&'a mut [T]> {
    if n == 0 {
        Some(&mut [])
    } else if p.is_null() {
        None
    } else {
        // SAFETY: non-NULL with n writable elements by the contract above.
        Some(unsafe { std::slice::from_raw_parts_mut(p, n) })
    }
}

/// A C array argument as a slice, or the fault that names it as NULL.
///
/// # Safety
/// As for [`slice`].
pub(crate) unsafe fn array<'a, T>(p: *const T, n: usize, what: &str) -> Result<&'a [T], Fault> {
    // SAFETY: by this function's contract.
    unsafe { slice(p, n) }.ok_or_else(|| Fault::null(what))
}

/// Like [`array`], for an output array.
///
/// # Safety
/// As for [`slice_mut`].
pub(crate) unsafe fn array_mut<'a, T>(
    p: *mut T,
    n: usize,
    what: &str,
) -> Result<&'a mut [T], Fault> {
    // SAFETY: by this function's contract.
    unsafe { slice_mut(p, n) }.ok_or_else(|| Fault::null(what))
}

/// A C array of `n` strings, each read in place: a NULL array (n > 0) is refused as `what`, a
/// NULL string as `element(k)`.
///
/// # Safety
/// `p` must be NULL or point to `n` pointers, each NULL or to a NUL-terminated string.
pub(crate) unsafe fn texts<'a>(
    p: *const *const c_char,
    n: usize,
    what: &str,
    element: impl Fn(usize) -> String,
) -> Result<Vec<&'a str>, Fault> {
    // SAFETY: by this function's contract.
    let list = unsafe { array(p, n, what) }?;
    list.iter()
        .enumerate()
        // SAFETY: each pointer NULL or to a NUL-terminated string, by the contract.
        .map(|(k, &s)| unsafe { text(s) }.ok_or_else(|| Fault::null(&element(k))))
        .collect()
}

/// The value references of a call's `vr[]` argument, read in place (no copy: a call per
/// step of a master allocates nothing here).
///
/// # Safety
/// As for [`slice`].
pub(crate) unsafe fn value_refs<'a>(
    p: *const u32,
    n: usize,
    what: &str,
) -> Result<&'a [ValueReference], Fault> {
    // SAFETY: by this function's contract, p is NULL or points to n value references (u32);
    // ValueReference is a repr(transparent) u32, so the same memory is n of them.
    let vrs = unsafe { array(p as *const ValueReference, n, what) }?;
    Ok(vrs)
}
