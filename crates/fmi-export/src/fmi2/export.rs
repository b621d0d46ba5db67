//! The C ABI: every FMI 2.0 Co-Simulation function, for any [`Slave`].
//!
//! This is the trust boundary. Each function checks every pointer, catches panics (a panic
//! is answered with fmi2Fatal and never crosses `extern "C"`), passes the call to the safe
//! [`Instance`] and hands the instance's log to the importer's logger. The unprefixed symbols
//! themselves are defined by [`export_fmu!`] in the crate that builds the
//! shared library, so that each FMU's binary serves exactly one model.

use crate::instance::{Call, Fault, Instance, Interface, LogRecord, Outcome, Slave, State, Status};
use crate::variables::{Capabilities, ValueReference};
use fmi_sys::fmi2::*;
use std::ffi::{CStr, CString, c_char};
use std::panic::{AssertUnwindSafe, catch_unwind};

/// Marks a live component, so that a pointer that is not one is refused.
const MAGIC: u64 = 0x4649_5832_434f_4d50; // "FIX2COMP"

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
            );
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
                .map(std::string::ToString::to_string)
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
        );
    }));
    to_c(status)
}

/// Runs one call on the component behind `c`, through [`Instance::run`]: the state check
/// once, then `body`; its fault is answered and logged there.
///
/// # Safety
/// As for [`with`].
unsafe fn checked<S: Slave>(
    c: fmi2Component,
    call: Call,
    body: impl FnOnce(&mut Instance<S>) -> Outcome,
) -> fmi2Status {
    // SAFETY: by this function's contract.
    unsafe {
        with::<S>(c, super::state_machine::function(call), |i| {
            i.run(call, body)
        })
    }
}

/// A capability a call needs: its flag's name, and where the description declares it.
type Needs = (&'static str, fn(&Capabilities) -> bool);

/// Like [`checked`], with the capability the call `needs` checked too, and the instance's FMU
/// states beside the instance.
///
/// # Safety
/// As for [`with`].
unsafe fn with_states<S: Slave>(
    c: fmi2Component,
    call: Call,
    (flag, declared): Needs,
    body: impl FnOnce(&mut Instance<S>, &mut Vec<Box<StateBox<S>>>) -> Outcome,
) -> fmi2Status {
    // SAFETY: by this function's contract.
    unsafe {
        with_parts::<S>(c, super::state_machine::function(call), |i, states| {
            i.run(call, |i| {
                i.require(flag, declared)?;
                body(i, states)
            })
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

/// A C array argument as a slice, or the fault that names it as NULL.
///
/// # Safety
/// As for [`slice`].
unsafe fn array<'a, T>(p: *const T, n: usize, what: &str) -> Result<&'a [T], Fault> {
    // SAFETY: by this function's contract.
    unsafe { slice(p, n) }.ok_or_else(|| Fault::null(what))
}

/// Like [`array`], for an output array.
///
/// # Safety
/// As for [`slice_mut`].
unsafe fn array_mut<'a, T>(p: *mut T, n: usize, what: &str) -> Result<&'a mut [T], Fault> {
    // SAFETY: by this function's contract.
    unsafe { slice_mut(p, n) }.ok_or_else(|| Fault::null(what))
}

/// The value references of a call's `vr[]` argument, read in place (no copy: a call per
/// step of a master allocates nothing here).
///
/// # Safety
/// As for [`slice`].
unsafe fn value_refs<'a>(
    p: *const fmi2ValueReference,
    n: usize,
    what: &str,
) -> Result<&'a [ValueReference], Fault> {
    // SAFETY: by this function's contract, p is NULL or points to n fmi2ValueReference
    // (u32); ValueReference is a repr(transparent) u32, so the same memory is n of them.
    let vrs = unsafe { array(p as *const ValueReference, n, what) }?;
    Ok(vrs)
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
        if interface == Interface::ModelExchange && !info.model_exchange {
            return refuse(format!(
                "fmuType = fmi2ModelExchange is not allowed: {} offers Co-Simulation only",
                info.model_identifier
            ));
        }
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
        let mut instance = Instance::<S>::new(name, interface, logging_on != 0, super::FMI2);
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
    let status = unsafe {
        checked::<S>(
            c,
            Call::FreeInstance,
            super::super::instance::Instance::free,
        )
    };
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
    ($fn:ident, $call:expr, ($($arg:ident: $ty:ty),*) => |$i:ident| $body:expr) => {
        #[doc = concat!("[`", stringify!($call), "`]")]
        ///
        /// # Safety
        /// As for `with`.
        pub unsafe fn $fn<S: Slave>(c: fmi2Component $(, $arg: $ty)*) -> fmi2Status {
            // SAFETY: by this function's contract.
            unsafe { checked::<S>(c, $call, |$i| $body) }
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
            let list = array(categories, n, "categories")?;
            let names = list
                .iter()
                .map(|&p| text(p).ok_or_else(|| Fault::null("a category")))
                .collect::<Result<Vec<_>, _>>()?;
            i.set_debug_logging(on != 0, &names)
        })
    }
}

forward!(setup_experiment, Call::SetupExperiment, (_tolerance_defined: fmi2Boolean,
    _tolerance: fmi2Real, start: fmi2Real, stop_defined: fmi2Boolean, stop: fmi2Real)
    => |i| i.setup_experiment(start, (stop_defined != 0).then_some(stop)));
forward!(enter_initialization_mode, Call::EnterInitializationMode, ()
    => |i| i.transition(Call::EnterInitializationMode, State::InitializationMode));
forward!(exit_initialization_mode, Call::ExitInitializationMode, ()
    => |i| i.exit_initialization_mode());
forward!(terminate, Call::Terminate, ()
    => |i| i.transition(Call::Terminate, State::Terminated));
forward!(reset, Call::Reset, () => |i| i.reset());
forward!(do_step, Call::DoStep, (t: fmi2Real, h: fmi2Real, _no_set_prior: fmi2Boolean)
    => |i| i.do_step(t, h));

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
    unsafe { checked::<S>(c, call, |i| i.unsupported(flag)) }
}

/// The platform and version strings.
pub fn types_platform() -> *const c_char {
    fmi2TypesPlatform.as_ptr() as *const c_char
}

/// fmi2GetVersion: "2.0".
pub fn version() -> *const c_char {
    fmi2Version.as_ptr() as *const c_char
}

mod access;
pub use access::{get_reals, get_strings, get_values, set_strings, set_values};

mod co_simulation;
pub use co_simulation::{
    directional_derivative, get_output_derivatives, get_status, set_input_derivatives,
};

mod model_exchange;
pub use model_exchange::{
    completed_integrator_step, event_indicators, new_discrete_states, set_time, state_vector,
    transition,
};

mod fmu_state;
pub use fmu_state::{
    StateBox, deserialize_fmu_state, free_fmu_state, get_fmu_state, serialize_fmu_state,
    serialized_size, set_fmu_state,
};

#[cfg(test)]
mod tests;
