//! The C ABI: every FMI 2.0 Co-Simulation function, for any [`Model`].
//!
//! This is the trust boundary. Each function checks every pointer, catches panics (a panic
//! is answered with fmi2Fatal and never crosses `extern "C"`), passes the call to the safe
//! [`Instance`] and hands the instance's log to the importer's logger. The unprefixed symbols
//! themselves are defined by [`export_fmi2!`](crate::export_fmi2) in the crate that builds the
//! shared library, so that each FMU's binary serves exactly one model.

use crate::instance::{Call, Instance, Interface, Model, Outcome, State};
use fmi_sys::fmi2::*;
use std::ffi::c_char;
use std::panic::{AssertUnwindSafe, catch_unwind};

pub use crate::ffi::Component;
use crate::ffi::{self, Logger, to_c};
pub(crate) use crate::ffi::{array, array_mut, text, value_refs};

/// Runs one call on the component behind `c` ([`ffi::checked`]), answered as an fmi2Status.
///
/// # Safety
/// As for `ffi::with_parts`.
unsafe fn checked<S: Model>(
    c: fmi2Component,
    call: Call,
    body: impl FnOnce(&mut Instance<S>) -> Outcome,
) -> fmi2Status {
    // SAFETY: by this function's contract.
    to_c(unsafe { ffi::checked::<S>(c, call, body) })
}

/// fmi2Instantiate.
///
/// # Safety
/// Strings must be NULL or NUL-terminated; `functions` NULL or a valid pointer.
pub unsafe fn instantiate<S: Model>(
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
        let logger = callbacks.map_or(Logger::Fmi2(None, std::ptr::null_mut()), |f| {
            Logger::Fmi2(f.logger, f.componentEnvironment)
        });
        // The table the instance will share (built here for the first instance only).
        let info = crate::shared::SharedInfo::of::<S>(2);
        let refuse = |why: String| ffi::refuse(logger, name.unwrap_or(""), "fmi2Instantiate", &why);
        if callbacks.is_none() {
            return refuse("functions is NULL".into());
        }
        let name = match ffi::instance_name(name) {
            Ok(n) => n,
            Err(why) => return refuse(why),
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
        if let Err(why) = ffi::check_token(&info, "fmuGUID", guid) {
            return refuse(why);
        }
        let instance = Instance::<S>::new(name, interface, logging_on != 0, super::FMI2);
        Component::into_raw(instance, logger)
    }));
    result.unwrap_or(std::ptr::null_mut())
}

/// fmi2FreeInstance.
///
/// # Safety
/// As for `ffi::with_parts`.
pub unsafe fn free_instance<S: Model>(c: fmi2Component) {
    // SAFETY: by this function's contract.
    unsafe { ffi::free::<S>(c, Call::FreeInstance) }
}

macro_rules! forward {
    ($fn:ident, $call:expr, ($($arg:ident: $ty:ty),*) => |$i:ident| $body:expr) => {
        #[doc = concat!("[`", stringify!($call), "`]")]
        ///
        /// # Safety
        /// As for `with`.
        pub unsafe fn $fn<S: Model>(c: fmi2Component $(, $arg: $ty)*) -> fmi2Status {
            // SAFETY: by this function's contract.
            unsafe { checked::<S>(c, $call, |$i| $body) }
        }
    };
}

/// fmi2SetDebugLogging.
///
/// # Safety
/// As for `ffi::with_parts`; `categories` NULL or `n` valid strings.
pub unsafe fn set_debug_logging<S: Model>(
    c: fmi2Component,
    on: fmi2Boolean,
    n: usize,
    categories: *const fmi2String,
) -> fmi2Status {
    // SAFETY: by this function's contract.
    unsafe {
        checked::<S>(c, Call::SetDebugLogging, |i| {
            let names = ffi::texts(categories, n, "categories", |_| "a category".into())?;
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
/// As for `ffi::with_parts`.
pub unsafe fn unsupported<S: Model>(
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
pub use crate::ffi::StateBox;
pub use fmu_state::{
    deserialize_fmu_state, free_fmu_state, get_fmu_state, serialize_fmu_state, serialized_size,
    set_fmu_state,
};

#[cfg(test)]
mod tests;
