//! The C ABI of FMI 3.0 (Co-Simulation and Model Exchange), for any [`Model`]: here
//! instantiation and the state changes without arguments, reading and writing variables in
//! `access`, the Co-Simulation and Model Exchange calls in their files, FMU states in
//! `fmu_state`. All of it is the same trust boundary as FMI 2.0's ([`crate::ffi`]: every
//! pointer checked, panics caught, the log flushed), answered as fmi3Status. Booleans arrive as
//! bytes: any non-zero byte is true, so that a C caller's value is never read as an invalid
//! Rust `bool`.

use crate::ffi::{self, Logger, text, to_c};
use crate::instance::{Call, EventUse, Fault, Instance, Interface, Model, Outcome, State};
use fmi_sys::fmi3::*;
use std::ffi::{c_char, c_void};
use std::panic::{AssertUnwindSafe, catch_unwind};

/// An fmi3Instance.
pub type Handle = *mut c_void;
/// fmi3Boolean, as the standard's header declares it (C's bool).
pub type Flag = fmi3Boolean;

/// Runs one call ([`ffi::checked`]), answered as an fmi3Status.
///
/// # Safety
/// As for `ffi::with_parts`.
unsafe fn checked<S: Model>(
    c: Handle,
    call: Call,
    body: impl FnOnce(&mut Instance<S>) -> Outcome,
) -> fmi3Status {
    // SAFETY: by this function's contract.
    to_c(unsafe { ffi::checked::<S>(c, call, body) })
}

/// fmi3GetVersion: "3.0".
pub fn version() -> *const c_char {
    fmi3Version.as_ptr() as *const c_char
}

/// fmi3InstantiateModelExchange and fmi3InstantiateCoSimulation: the checks of FMI 2.0's
/// fmi2Instantiate (a name, the instantiation token, the interface offered).
///
/// # Safety
/// Strings must be NULL or NUL-terminated.
pub unsafe fn instantiate<S: Model>(
    instance_name: *const c_char,
    token: *const c_char,
    interface: Interface,
    events: EventUse,
    logging_on: Flag,
    environment: *mut c_void,
    log: fmi3LogMessageCallback,
) -> Handle {
    let function = match interface {
        Interface::ModelExchange => "fmi3InstantiateModelExchange",
        Interface::CoSimulation => "fmi3InstantiateCoSimulation",
    };
    let result = catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: by this function's contract.
        let (name, token) = unsafe { (text(instance_name), text(token)) };
        let logger = Logger::Fmi3(log, environment);
        // The table the instance will share (built here for the first instance only).
        let info = crate::shared::SharedInfo::of::<S>(3);
        let refuse = |why: String| ffi::refuse(logger, name.unwrap_or(""), function, &why);
        let name = match ffi::instance_name(name) {
            Ok(n) => n,
            Err(why) => return refuse(why),
        };
        if interface == Interface::ModelExchange && !info.model_exchange {
            return refuse(format!(
                "Model Exchange is not offered: {} offers Co-Simulation only",
                info.model_identifier
            ));
        }
        if let Err(why) = ffi::check_token(&info, "instantiationToken", token) {
            return refuse(why);
        }
        let mut instance = Instance::<S>::new(name, interface, logging_on, super::FMI3);
        instance.use_events(events);
        ffi::Component::into_raw(instance, logger)
    }));
    result.unwrap_or(std::ptr::null_mut())
}

/// fmi3InstantiateScheduledExecution: not offered; refused with a message.
///
/// # Safety
/// As for [`instantiate`].
pub unsafe fn instantiate_scheduled<S: Model>(
    instance_name: *const c_char,
    environment: *mut c_void,
    log: fmi3LogMessageCallback,
) -> Handle {
    let result = catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: by this function's contract.
        let name = unsafe { text(instance_name) }.unwrap_or("");
        let why = format!(
            "Scheduled Execution is not offered by {}: it has Model Exchange and Co-Simulation",
            crate::model::info_of::<S>().model_identifier
        );
        let logger = Logger::Fmi3(log, environment);
        ffi::refuse(logger, name, "fmi3InstantiateScheduledExecution", &why)
    }));
    result.unwrap_or(std::ptr::null_mut())
}

/// fmi3FreeInstance.
///
/// # Safety
/// As for `ffi::with_parts`.
pub unsafe fn free_instance<S: Model>(c: Handle) {
    // SAFETY: by this function's contract.
    unsafe { ffi::free::<S>(c, Call::FreeInstance) }
}

/// fmi3SetDebugLogging.
///
/// # Safety
/// As for `ffi::with_parts`; `categories` NULL or `n` valid strings.
pub unsafe fn set_debug_logging<S: Model>(
    c: Handle,
    on: Flag,
    n: usize,
    categories: *const *const c_char,
) -> fmi3Status {
    // SAFETY: by this function's contract.
    unsafe {
        checked::<S>(c, Call::SetDebugLogging, |i| {
            let names = ffi::texts(categories, n, "categories", |_| "a category".into())?;
            i.set_debug_logging(on, &names)
        })
    }
}

/// fmi3EnterInitializationMode: the experiment (FMI 2.0's fmi2SetupExperiment), then
/// Initialization Mode; a refused experiment changes nothing.
///
/// # Safety
/// As for `ffi::with_parts`.
pub unsafe fn enter_initialization_mode<S: Model>(
    c: Handle,
    start: f64,
    stop_defined: Flag,
    stop: f64,
) -> fmi3Status {
    let call = Call::EnterInitializationMode;
    // SAFETY: by this function's contract.
    unsafe {
        checked::<S>(c, call, |i| {
            i.setup_experiment(start, stop_defined.then_some(stop))?;
            i.transition(call, State::InitializationMode)
        })
    }
}

/// A call without arguments that moves the state machine, or does what `body` does.
///
/// # Safety
/// As for `ffi::with_parts`.
pub unsafe fn simple<S: Model>(
    c: Handle,
    call: Call,
    body: impl FnOnce(&mut Instance<S>) -> Outcome,
) -> fmi3Status {
    // SAFETY: by this function's contract.
    unsafe { checked::<S>(c, call, body) }
}

/// fmi3EnterEventMode: Model Exchange's, or Co-Simulation's when the importer uses it.
///
/// # Safety
/// As for `ffi::with_parts`.
pub unsafe fn enter_event_mode<S: Model>(c: Handle) -> fmi3Status {
    let call = Call::EnterEventMode;
    // SAFETY: by this function's contract.
    unsafe {
        checked::<S>(c, call, |i| match i.interface() {
            Interface::ModelExchange => i.transition(call, State::EventMode),
            Interface::CoSimulation => i.enter_co_simulation_event_mode(),
        })
    }
}

/// fmi3EnterConfigurationMode: refused, this layer declares no structural parameters.
///
/// # Safety
/// As for `ffi::with_parts`.
pub unsafe fn enter_configuration_mode<S: Model>(c: Handle) -> fmi3Status {
    // SAFETY: by this function's contract.
    unsafe {
        checked::<S>(c, Call::EnterConfigurationMode, |_| {
            Err(Fault::error(
                "this FMU has no structural parameters, so no Configuration Mode",
            ))
        })
    }
}

mod access;
pub use access::{
    Scalar, absent, get_float64, get_scalars, get_strings, set_float64, set_scalars, set_strings,
    unserved,
};

mod co_simulation;
pub use co_simulation::{derivative, do_step, get_output_derivatives};

mod model_exchange;
pub use model_exchange::{completed_integrator_step, count, update_discrete_states, vector};

mod fmu_state;
pub use fmu_state::{
    deserialize_fmu_state, free_fmu_state, get_fmu_state, serialize_fmu_state, serialized_size,
    set_fmu_state,
};

#[cfg(test)]
mod tests;
