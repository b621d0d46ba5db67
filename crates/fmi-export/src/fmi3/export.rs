//! The C ABI of FMI 3.0 (Co-Simulation and Model Exchange), for any [`Slave`]: the same
//! trust boundary as FMI 2.0's ([`crate::ffi`]: every pointer checked, panics caught, the log
//! flushed), answered as fmi3Status. Booleans arrive as bytes: any non-zero byte is true, so
//! that a C caller's value is never read as an invalid Rust `bool`.

use crate::ffi::{self, Logger, array, array_mut, fmu_state as shared, text, to_c, value_refs};
use crate::instance::{Call, EventUse, Fault, Instance, Interface, Outcome, Slave, State, Status};
use crate::state::{OtherType, Unserved};
use crate::variables::{BaseType, Kind, Value, ValueReference};
use fmi_sys::fmi3::*;
use std::ffi::{c_char, c_void};
use std::panic::{AssertUnwindSafe, catch_unwind};

/// An fmi3Instance.
pub type Handle = *mut c_void;
/// fmi3Boolean as C passes it.
pub type Flag = u8;

/// Runs one call ([`ffi::checked`]), answered as an fmi3Status.
///
/// # Safety
/// As for [`ffi::with_parts`].
unsafe fn checked<S: Slave>(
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
pub unsafe fn instantiate<S: Slave>(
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
        let info = S::info();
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
        let mut instance = Instance::<S>::new(name, interface, logging_on != 0, super::FMI3);
        instance.use_events(events);
        ffi::Component::into_raw(instance, logger)
    }));
    result.unwrap_or(std::ptr::null_mut())
}

/// fmi3InstantiateScheduledExecution: not offered; refused with a message.
///
/// # Safety
/// As for [`instantiate`].
pub unsafe fn instantiate_scheduled<S: Slave>(
    instance_name: *const c_char,
    environment: *mut c_void,
    log: fmi3LogMessageCallback,
) -> Handle {
    let result = catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: by this function's contract.
        let name = unsafe { text(instance_name) }.unwrap_or("");
        let why = format!(
            "Scheduled Execution is not offered by {}: it has Model Exchange and Co-Simulation",
            S::info().model_identifier
        );
        let logger = Logger::Fmi3(log, environment);
        ffi::refuse(logger, name, "fmi3InstantiateScheduledExecution", &why)
    }));
    result.unwrap_or(std::ptr::null_mut())
}

/// fmi3FreeInstance.
///
/// # Safety
/// As for [`ffi::with_parts`].
pub unsafe fn free_instance<S: Slave>(c: Handle) {
    // SAFETY: by this function's contract.
    unsafe { ffi::free::<S>(c, Call::FreeInstance) }
}

/// fmi3SetDebugLogging.
///
/// # Safety
/// As for [`ffi::with_parts`]; `categories` NULL or `n` valid strings.
pub unsafe fn set_debug_logging<S: Slave>(
    c: Handle,
    on: Flag,
    n: usize,
    categories: *const *const c_char,
) -> fmi3Status {
    // SAFETY: by this function's contract.
    unsafe {
        checked::<S>(c, Call::SetDebugLogging, |i| {
            let names = ffi::texts(categories, n, "categories", |_| "a category".into())?;
            i.set_debug_logging(on != 0, &names)
        })
    }
}

/// fmi3EnterInitializationMode: the experiment (FMI 2.0's fmi2SetupExperiment), then
/// Initialization Mode; a refused experiment changes nothing.
///
/// # Safety
/// As for [`ffi::with_parts`].
pub unsafe fn enter_initialization_mode<S: Slave>(
    c: Handle,
    start: f64,
    stop_defined: Flag,
    stop: f64,
) -> fmi3Status {
    let call = Call::EnterInitializationMode;
    // SAFETY: by this function's contract.
    unsafe {
        checked::<S>(c, call, |i| {
            i.setup_experiment(start, (stop_defined != 0).then_some(stop))?;
            i.transition(call, State::InitializationMode)
        })
    }
}

/// A call without arguments that moves the state machine, or does what `body` does.
///
/// # Safety
/// As for [`ffi::with_parts`].
pub unsafe fn simple<S: Slave>(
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
/// As for [`ffi::with_parts`].
pub unsafe fn enter_event_mode<S: Slave>(c: Handle) -> fmi3Status {
    let call = Call::EnterEventMode;
    // SAFETY: by this function's contract.
    unsafe {
        checked::<S>(c, call, |i| match i.interface() {
            Interface::ModelExchange => i.transition(call, State::EventMode),
            Interface::CoSimulation => i.enter_co_simulation_event_mode(),
        })
    }
}

/// fmi3EnterConfigurationMode: refused, these FMUs have no structural parameters.
///
/// # Safety
/// As for [`ffi::with_parts`].
pub unsafe fn enter_configuration_mode<S: Slave>(c: Handle) -> fmi3Status {
    // SAFETY: by this function's contract.
    unsafe {
        checked::<S>(c, Call::EnterConfigurationMode, |_| {
            Err(Fault::error(
                "this FMU has no structural parameters, so no Configuration Mode",
            ))
        })
    }
}

/// Checks that the Int32 calls name Int32 variables and the Int64 calls enumerations (FMI
/// 3.0 reads and writes enumerations as Int64).
fn expect_integers<S: Slave>(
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
fn expect_values(n_vr: usize, n_values: usize) -> Outcome {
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

    fn check<S: Slave>(self, i: &Instance<S>, vrs: &[ValueReference]) -> Outcome {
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
/// As for [`ffi::with_parts`]; `vr` valid for `n_vr`, `value` for `n_values` elements.
pub unsafe fn get_float64<S: Slave>(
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
pub unsafe fn get_scalars<S: Slave, T>(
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
pub unsafe fn get_strings<S: Slave>(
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
pub unsafe fn set_float64<S: Slave>(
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
pub unsafe fn set_scalars<S: Slave, T: Copy>(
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
pub unsafe fn set_strings<S: Slave>(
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
/// As for [`ffi::with_parts`]; `vr` valid for `n_vr` elements.
pub unsafe fn absent<S: Slave>(c: Handle, call: Call, vr: *const u32, n_vr: usize) -> fmi3Status {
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
/// As for [`ffi::with_parts`].
pub unsafe fn unserved<S: Slave>(c: Handle, function: Unserved, why: &str) -> fmi3Status {
    // SAFETY: by this function's contract.
    unsafe {
        checked::<S>(c, Call::Unserved(function), |_| {
            Err(Fault::Error(format!("not supported by this FMU: {why}")))
        })
    }
}

/// fmi3GetDirectionalDerivative and fmi3GetAdjointDerivative: the seed has one value per
/// known (per unknown for the adjoint), the sensitivity one per unknown (per known).
///
/// # Safety
/// As for [`ffi::with_parts`]; arrays valid for their lengths.
#[allow(clippy::too_many_arguments)]
pub unsafe fn derivative<S: Slave>(
    c: Handle,
    adjoint: bool,
    unknowns: *const u32,
    n_unknowns: usize,
    knowns: *const u32,
    n_knowns: usize,
    seed: *const f64,
    n_seed: usize,
    sensitivity: *mut f64,
    n_sensitivity: usize,
) -> fmi3Status {
    let call = if adjoint {
        Call::GetAdjointDerivative
    } else {
        Call::GetDirectionalDerivative
    };
    let (seeds, sensitivities) = if adjoint {
        (n_unknowns, n_knowns)
    } else {
        (n_knowns, n_unknowns)
    };
    let what = "unknowns[], knowns[], seed[] or sensitivity[]";
    // SAFETY: by this function's contract.
    unsafe {
        checked::<S>(c, call, |i| {
            if n_seed != seeds || n_sensitivity != sensitivities {
                return Err(Fault::Error(format!(
                    "nSeed = {n_seed} and nSensitivity = {n_sensitivity} are not allowed: for \
                     {n_unknowns} unknowns and {n_knowns} knowns (scalars) they are {seeds} and \
                     {sensitivities}"
                )));
            }
            let (u, k, d, o) = (
                value_refs(unknowns, n_unknowns, what)?,
                value_refs(knowns, n_knowns, what)?,
                array(seed, n_seed, what)?,
                array_mut(sensitivity, n_sensitivity, what)?,
            );
            if adjoint {
                i.adjoint_derivative(u, k, d, o)
            } else {
                i.directional_derivative(u, k, d, o)
            }
        })
    }
}

/// fmi3GetOutputDerivatives.
///
/// # Safety
/// As for [`ffi::with_parts`]; arrays valid for their lengths.
pub unsafe fn get_output_derivatives<S: Slave>(
    c: Handle,
    vr: *const u32,
    n_vr: usize,
    order: *const i32,
    value: *mut f64,
    n_values: usize,
) -> fmi3Status {
    let what = "valueReferences[], orders[] or values[]";
    // SAFETY: by this function's contract.
    unsafe {
        checked::<S>(c, Call::GetRealOutputDerivatives, |i| {
            expect_values(n_vr, n_values)?;
            let (vrs, orders, out) = (
                value_refs(vr, n_vr, what)?,
                array(order, n_vr, what)?,
                array_mut(value, n_values, what)?,
            );
            i.get_output_derivatives(vrs, orders, out)
        })
    }
}

/// fmi3DoStep: with Event Mode used and early return allowed, the step ends at its first
/// event (earlyReturn, eventHandlingNeeded, lastSuccessfulTime there); otherwise the whole
/// step, exact across events. The flags are written when every pointer is valid, also when
/// the step fails (lastSuccessfulTime is then the unchanged time).
///
/// # Safety
/// As for [`ffi::with_parts`]; the flag pointers NULL or valid.
#[allow(clippy::too_many_arguments)]
pub unsafe fn do_step<S: Slave>(
    c: Handle,
    t: f64,
    h: f64,
    event_handling_needed: *mut Flag,
    terminate: *mut Flag,
    early_return: *mut Flag,
    last_successful_time: *mut f64,
) -> fmi3Status {
    // SAFETY: by this function's contract.
    unsafe {
        checked::<S>(c, Call::DoStep, |i| {
            if event_handling_needed.is_null()
                || terminate.is_null()
                || early_return.is_null()
                || last_successful_time.is_null()
            {
                return Err(Fault::null(
                    "eventHandlingNeeded, terminateSimulation, earlyReturn or lastSuccessfulTime",
                ));
            }
            let end = i.do_step_to_event(t, h);
            let (early, time) = match &end {
                Ok(end) => (end.early, end.time),
                Err(_) => (false, i.time()),
            };
            // SAFETY: all four checked non-NULL above; valid by the contract.
            event_handling_needed.write(Flag::from(early));
            terminate.write(0);
            early_return.write(Flag::from(early));
            last_successful_time.write(time);
            end.map(|_| Status::Ok)
        })
    }
}

/// fmi3UpdateDiscreteStates: Model Exchange's event update (the pads' mode, a sampled
/// controller), or Co-Simulation's at the event a step returned early at. No further
/// iteration is ever needed, the continuous states and nominals do not change.
///
/// # Safety
/// As for [`ffi::with_parts`]; the pointers NULL or valid.
pub unsafe fn update_discrete_states<S: Slave>(
    c: Handle,
    need_update: *mut Flag,
    terminate: *mut Flag,
    nominals_changed: *mut Flag,
    values_changed: *mut Flag,
    next_defined: *mut Flag,
    next_time: *mut f64,
) -> fmi3Status {
    // SAFETY: by this function's contract.
    unsafe {
        checked::<S>(c, Call::NewDiscreteStates, |i| {
            let flags = [
                need_update,
                terminate,
                nominals_changed,
                values_changed,
                next_defined,
            ];
            if flags.iter().any(|p| p.is_null()) || next_time.is_null() {
                return Err(Fault::null(
                    "discreteStatesNeedUpdate, terminateSimulation, \
                     nominalsOfContinuousStatesChanged, valuesOfContinuousStatesChanged, \
                     nextEventTimeDefined or nextEventTime",
                ));
            }
            let (status, next) = match i.interface() {
                Interface::ModelExchange => i.new_discrete_states()?,
                Interface::CoSimulation => (Status::Ok, i.update_at_event()?),
            };
            // SAFETY: all checked non-NULL above; valid by the contract.
            for p in flags {
                p.write(0);
            }
            if let Some(t) = next {
                next_defined.write(1);
                next_time.write(t);
            }
            Ok(status)
        })
    }
}

/// fmi3CompletedIntegratorStep: never asks for an event or the end.
///
/// # Safety
/// As for [`ffi::with_parts`]; the flags NULL or valid.
pub unsafe fn completed_integrator_step<S: Slave>(
    c: Handle,
    enter_event_mode: *mut Flag,
    terminate: *mut Flag,
) -> fmi3Status {
    // SAFETY: by this function's contract.
    unsafe {
        checked::<S>(c, Call::CompletedIntegratorStep, |_| {
            if enter_event_mode.is_null() || terminate.is_null() {
                return Err(Fault::null("enterEventMode or terminateSimulation"));
            }
            // SAFETY: both checked non-NULL; valid by the contract.
            enter_event_mode.write(0);
            terminate.write(0);
            Ok(Status::Ok)
        })
    }
}

/// The state-vector functions and the event indicators: fmi3SetContinuousStates,
/// fmi3GetContinuousStates, fmi3GetContinuousStateDerivatives,
/// fmi3GetNominalsOfContinuousStates, fmi3GetEventIndicators.
///
/// # Safety
/// As for [`ffi::with_parts`]; `x` NULL or valid for `n` elements.
pub unsafe fn vector<S: Slave>(c: Handle, call: Call, x: *mut f64, n: usize) -> fmi3Status {
    // SAFETY: by this function's contract.
    unsafe {
        checked::<S>(c, call, |i| {
            let v = array_mut(x, n, "the array")?;
            match call {
                Call::SetContinuousStates => i.set_continuous_states(v),
                Call::GetContinuousStates => i.get_continuous_states(v),
                Call::GetDerivatives => i.get_derivatives(v),
                Call::GetEventIndicators => i.get_event_indicators(v),
                _ => i.get_nominals(v),
            }
        })
    }
}

/// fmi3GetNumberOfEventIndicators and fmi3GetNumberOfContinuousStates.
///
/// # Safety
/// As for [`ffi::with_parts`]; `n` NULL or valid.
pub unsafe fn count<S: Slave>(c: Handle, call: Call, n: *mut usize) -> fmi3Status {
    // SAFETY: by this function's contract.
    unsafe {
        checked::<S>(c, call, |i| {
            let value = match call {
                Call::GetNumberOfEventIndicators => i.info().event_indicators,
                _ => i.info().states.len(),
            };
            let out = n.as_mut().ok_or_else(|| Fault::null("the count"))?;
            *out = value;
            Ok(Status::Ok)
        })
    }
}

/// fmi3GetFMUState.
///
/// # Safety
/// As for [`shared::get_fmu_state`].
pub unsafe fn get_fmu_state<S: Slave>(c: Handle, out: *mut fmi3FMUState) -> fmi3Status {
    // SAFETY: by this function's contract.
    to_c(unsafe { shared::get_fmu_state::<S>(c, out) })
}

/// fmi3SetFMUState.
///
/// # Safety
/// As for [`shared::set_fmu_state`].
pub unsafe fn set_fmu_state<S: Slave>(c: Handle, state: fmi3FMUState) -> fmi3Status {
    // SAFETY: by this function's contract.
    to_c(unsafe { shared::set_fmu_state::<S>(c, state) })
}

/// fmi3FreeFMUState.
///
/// # Safety
/// As for [`shared::free_fmu_state`].
pub unsafe fn free_fmu_state<S: Slave>(c: Handle, state: *mut fmi3FMUState) -> fmi3Status {
    // SAFETY: by this function's contract.
    to_c(unsafe { shared::free_fmu_state::<S>(c, state) })
}

/// fmi3SerializedFMUStateSize.
///
/// # Safety
/// As for [`shared::serialized_size`].
pub unsafe fn serialized_size<S: Slave>(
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
/// As for [`shared::serialize_fmu_state`].
pub unsafe fn serialize_fmu_state<S: Slave>(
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
/// As for [`shared::deserialize_fmu_state`].
pub unsafe fn deserialize_fmu_state<S: Slave>(
    c: Handle,
    buffer: *const u8,
    size: usize,
    out: *mut fmi3FMUState,
) -> fmi3Status {
    // SAFETY: by this function's contract.
    to_c(unsafe { shared::deserialize_fmu_state::<S>(c, buffer, size, out) })
}
