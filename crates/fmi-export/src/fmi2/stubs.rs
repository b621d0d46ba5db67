//! [`export_fmi2!`](crate::export_fmi2): the unprefixed FMI 2.0 C functions of one FMU's shared
//! library. They are generated from one list: each function's C signature, and the function of
//! [`crate::export`] that it forwards to.

/// Defines the unprefixed FMI 2.0 functions (Co-Simulation and Model Exchange) for one
/// [`Model`](crate::instance::Model) type. Use it once, in the crate that builds the FMU's
/// shared library.
#[macro_export]
macro_rules! export_fmi2 {
    ($model:ty) => {
        mod fmi2_exports {
            #![allow(non_snake_case, clippy::missing_safety_doc)]
            // The model type as the caller names it, from the module the macro is used in.
            #[allow(unused_imports)]
            use super::*;
            use $crate::fmi2::export as x;
            use $crate::state::{Call, State, StateCall};
            use $crate::sys::*;
            use $crate::variables::{BaseType, Value};
            type S = $model;

            #[unsafe(no_mangle)]
            pub extern "C" fn fmi2GetTypesPlatform() -> *const std::ffi::c_char {
                x::types_platform()
            }
            #[unsafe(no_mangle)]
            pub extern "C" fn fmi2GetVersion() -> *const std::ffi::c_char {
                x::version()
            }
            const _: fmi2GetTypesPlatformTYPE = Some(fmi2GetTypesPlatform);
            const _: fmi2GetVersionTYPE = Some(fmi2GetVersion);

            $crate::fmi_stubs! {
                fmi2Instantiate(name: fmi2String, ty: fmi2Type, guid: fmi2String,
                    resources: fmi2String, functions: *const fmi2CallbackFunctions,
                    visible: fmi2Boolean, logging: fmi2Boolean) -> fmi2Component
                    as fmi2InstantiateTYPE
                    => x::instantiate::<S>(name, ty, guid, resources, functions, visible, logging);
                fmi2FreeInstance(c: fmi2Component) -> ()
                    as fmi2FreeInstanceTYPE => x::free_instance::<S>(c);
                fmi2SetDebugLogging(c: fmi2Component, on: fmi2Boolean, n: usize,
                    categories: *const fmi2String) -> fmi2Status
                    as fmi2SetDebugLoggingTYPE => x::set_debug_logging::<S>(c, on, n, categories);
                fmi2SetupExperiment(c: fmi2Component, td: fmi2Boolean, tol: fmi2Real,
                    start: fmi2Real, sd: fmi2Boolean, stop: fmi2Real) -> fmi2Status
                    as fmi2SetupExperimentTYPE
                    => x::setup_experiment::<S>(c, td, tol, start, sd, stop);
                fmi2EnterInitializationMode(c: fmi2Component) -> fmi2Status
                    as fmi2EnterInitializationModeTYPE => x::enter_initialization_mode::<S>(c);
                fmi2ExitInitializationMode(c: fmi2Component) -> fmi2Status
                    as fmi2ExitInitializationModeTYPE => x::exit_initialization_mode::<S>(c);
                fmi2Terminate(c: fmi2Component) -> fmi2Status
                    as fmi2TerminateTYPE => x::terminate::<S>(c);
                fmi2Reset(c: fmi2Component) -> fmi2Status
                    as fmi2ResetTYPE => x::reset::<S>(c);
                fmi2GetReal(c: fmi2Component, vr: *const fmi2ValueReference, n: usize,
                    v: *mut fmi2Real) -> fmi2Status
                    as fmi2GetRealTYPE => x::get_reals::<S>(c, vr, n, v);
                fmi2GetInteger(c: fmi2Component, vr: *const fmi2ValueReference, n: usize,
                    v: *mut fmi2Integer) -> fmi2Status
                    as fmi2GetIntegerTYPE
                    => x::get_values::<S, fmi2Integer>(c, Call::GetValues(BaseType::Integer),
                        BaseType::Integer, vr, n, v, |v| match v {
                            Value::Integer(i) => i,
                            _ => 0,
                        });
                fmi2GetBoolean(c: fmi2Component, vr: *const fmi2ValueReference, n: usize,
                    v: *mut fmi2Boolean) -> fmi2Status
                    as fmi2GetBooleanTYPE
                    => x::get_values::<S, fmi2Boolean>(c, Call::GetValues(BaseType::Boolean),
                        BaseType::Boolean, vr, n, v, |v| {
                            fmi2Boolean::from(v == Value::Boolean(true))
                        });
                fmi2GetString(c: fmi2Component, vr: *const fmi2ValueReference, n: usize,
                    v: *mut fmi2String) -> fmi2Status
                    as fmi2GetStringTYPE => x::get_strings::<S>(c, vr, n, v);
                fmi2SetReal(c: fmi2Component, vr: *const fmi2ValueReference, n: usize,
                    v: *const fmi2Real) -> fmi2Status
                    as fmi2SetRealTYPE
                    => x::set_values::<S, fmi2Real>(c, Call::SetValues(BaseType::Real),
                        BaseType::Real, vr, n, v, Value::Real);
                fmi2SetInteger(c: fmi2Component, vr: *const fmi2ValueReference, n: usize,
                    v: *const fmi2Integer) -> fmi2Status
                    as fmi2SetIntegerTYPE
                    => x::set_values::<S, fmi2Integer>(c, Call::SetValues(BaseType::Integer),
                        BaseType::Integer, vr, n, v, Value::Integer);
                // Any non-zero fmi2Boolean is true (fmi2True is 1, but C code passes others).
                fmi2SetBoolean(c: fmi2Component, vr: *const fmi2ValueReference, n: usize,
                    v: *const fmi2Boolean) -> fmi2Status
                    as fmi2SetBooleanTYPE
                    => x::set_values::<S, fmi2Boolean>(c, Call::SetValues(BaseType::Boolean),
                        BaseType::Boolean, vr, n, v, |b| Value::Boolean(b != 0));
                fmi2SetString(c: fmi2Component, vr: *const fmi2ValueReference, n: usize,
                    v: *const fmi2String) -> fmi2Status
                    as fmi2SetStringTYPE => x::set_strings::<S>(c, vr, n, v);
                fmi2GetFMUstate(c: fmi2Component, s: *mut fmi2FMUstate) -> fmi2Status
                    as fmi2GetFMUstateTYPE => x::get_fmu_state::<S>(c, s);
                fmi2SetFMUstate(c: fmi2Component, s: fmi2FMUstate) -> fmi2Status
                    as fmi2SetFMUstateTYPE => x::set_fmu_state::<S>(c, s);
                fmi2FreeFMUstate(c: fmi2Component, s: *mut fmi2FMUstate) -> fmi2Status
                    as fmi2FreeFMUstateTYPE => x::free_fmu_state::<S>(c, s);
                fmi2SerializedFMUstateSize(c: fmi2Component, s: fmi2FMUstate, n: *mut usize)
                    -> fmi2Status
                    as fmi2SerializedFMUstateSizeTYPE => x::serialized_size::<S>(c, s, n);
                fmi2SerializeFMUstate(c: fmi2Component, s: fmi2FMUstate, b: *mut fmi2Byte,
                    n: usize) -> fmi2Status
                    as fmi2SerializeFMUstateTYPE => x::serialize_fmu_state::<S>(c, s, b, n);
                fmi2DeSerializeFMUstate(c: fmi2Component, b: *const fmi2Byte, n: usize,
                    s: *mut fmi2FMUstate) -> fmi2Status
                    as fmi2DeSerializeFMUstateTYPE => x::deserialize_fmu_state::<S>(c, b, n, s);
                fmi2GetDirectionalDerivative(c: fmi2Component, u: *const fmi2ValueReference,
                    nu: usize, k: *const fmi2ValueReference, nk: usize, dk: *const fmi2Real,
                    du: *mut fmi2Real) -> fmi2Status
                    as fmi2GetDirectionalDerivativeTYPE
                    => x::directional_derivative::<S>(c, u, nu, k, nk, dk, du);
                fmi2SetRealInputDerivatives(c: fmi2Component, vr: *const fmi2ValueReference,
                    n: usize, o: *const fmi2Integer, v: *const fmi2Real) -> fmi2Status
                    as fmi2SetRealInputDerivativesTYPE
                    => x::set_input_derivatives::<S>(c, vr, n, o, v);
                fmi2GetRealOutputDerivatives(c: fmi2Component, vr: *const fmi2ValueReference,
                    n: usize, o: *const fmi2Integer, v: *mut fmi2Real) -> fmi2Status
                    as fmi2GetRealOutputDerivativesTYPE
                    => x::get_output_derivatives::<S>(c, vr, n, o, v);
                fmi2DoStep(c: fmi2Component, t: fmi2Real, h: fmi2Real, no_prior: fmi2Boolean)
                    -> fmi2Status
                    as fmi2DoStepTYPE => x::do_step::<S>(c, t, h, no_prior);
                fmi2EnterEventMode(c: fmi2Component) -> fmi2Status
                    as fmi2EnterEventModeTYPE
                    => x::transition::<S>(c, Call::EnterEventMode, State::EventMode);
                fmi2NewDiscreteStates(c: fmi2Component, e: *mut fmi2EventInfo) -> fmi2Status
                    as fmi2NewDiscreteStatesTYPE => x::new_discrete_states::<S>(c, e);
                fmi2EnterContinuousTimeMode(c: fmi2Component) -> fmi2Status
                    as fmi2EnterContinuousTimeModeTYPE
                    => x::transition::<S>(c, Call::EnterContinuousTimeMode,
                        State::ContinuousTimeMode);
                fmi2CompletedIntegratorStep(c: fmi2Component, _no_prior: fmi2Boolean,
                    e: *mut fmi2Boolean, t: *mut fmi2Boolean) -> fmi2Status
                    as fmi2CompletedIntegratorStepTYPE
                    => x::completed_integrator_step::<S>(c, e, t);
                fmi2SetTime(c: fmi2Component, t: fmi2Real) -> fmi2Status
                    as fmi2SetTimeTYPE => x::set_time::<S>(c, t);
                // The array is only read.
                fmi2SetContinuousStates(c: fmi2Component, v: *const fmi2Real, n: usize)
                    -> fmi2Status
                    as fmi2SetContinuousStatesTYPE
                    => x::state_vector::<S>(c, Call::SetContinuousStates, v as *mut fmi2Real, n);
                fmi2GetContinuousStates(c: fmi2Component, v: *mut fmi2Real, n: usize)
                    -> fmi2Status
                    as fmi2GetContinuousStatesTYPE
                    => x::state_vector::<S>(c, Call::GetContinuousStates, v, n);
                fmi2GetDerivatives(c: fmi2Component, v: *mut fmi2Real, n: usize) -> fmi2Status
                    as fmi2GetDerivativesTYPE
                    => x::state_vector::<S>(c, Call::GetDerivatives, v, n);
                fmi2GetNominalsOfContinuousStates(c: fmi2Component, v: *mut fmi2Real, n: usize)
                    -> fmi2Status
                    as fmi2GetNominalsOfContinuousStatesTYPE
                    => x::state_vector::<S>(c, Call::GetNominalsOfContinuousStates, v, n);
                fmi2GetEventIndicators(c: fmi2Component, v: *mut fmi2Real, n: usize)
                    -> fmi2Status
                    as fmi2GetEventIndicatorsTYPE => x::event_indicators::<S>(c, v, n);
                fmi2CancelStep(c: fmi2Component) -> fmi2Status
                    as fmi2CancelStepTYPE
                    => x::unsupported::<S>(c, Call::CancelStep, "canRunAsynchronuously = false");
                fmi2GetStatus(c: fmi2Component, k: fmi2StatusKind, v: *mut fmi2Status)
                    -> fmi2Status
                    as fmi2GetStatusTYPE
                    => x::get_status::<S, fmi2Status>(c, None, k, v, |_, _| None);
                fmi2GetRealStatus(c: fmi2Component, k: fmi2StatusKind, v: *mut fmi2Real)
                    -> fmi2Status
                    as fmi2GetRealStatusTYPE
                    => x::get_status::<S, fmi2Real>(c, Some(BaseType::Real), k, v, |k, t| {
                        (k == fmi2StatusKind_fmi2LastSuccessfulTime).then_some(t)
                    });
                fmi2GetIntegerStatus(c: fmi2Component, k: fmi2StatusKind, v: *mut fmi2Integer)
                    -> fmi2Status
                    as fmi2GetIntegerStatusTYPE
                    => x::get_status::<S, fmi2Integer>(c, Some(BaseType::Integer), k, v,
                        |_, _| None);
                fmi2GetBooleanStatus(c: fmi2Component, k: fmi2StatusKind, v: *mut fmi2Boolean)
                    -> fmi2Status
                    as fmi2GetBooleanStatusTYPE
                    => x::get_status::<S, fmi2Boolean>(c, Some(BaseType::Boolean), k, v, |k, _| {
                        (k == fmi2StatusKind_fmi2Terminated).then_some(fmi2False as fmi2Boolean)
                    });
                fmi2GetStringStatus(c: fmi2Component, k: fmi2StatusKind, v: *mut fmi2String)
                    -> fmi2Status
                    as fmi2GetStringStatusTYPE
                    => x::get_status::<S, fmi2String>(c, Some(BaseType::String), k, v,
                        |_, _| None);
            }
        }
    };
}

/// One `#[no_mangle]` C function per entry of [`export_fmi2!`](crate::export_fmi2)'s list: the
/// signature, and the function of `export` it forwards to, which checks every pointer and
/// the component itself.
#[doc(hidden)]
#[macro_export]
macro_rules! fmi_stubs {
    ($($(#[$meta:meta])* $name:ident($($arg:ident: $ty:ty),* $(,)?) -> $ret:ty as $header:ident
        => $body:expr;)*) => {
        $(
            // The signature is the standard header's, as fmi-sys generates it: a function that
            // differs in one argument's type does not compile.
            const _: $header = Some($name);
            $(#[$meta])*
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn $name($($arg: $ty),*) -> $ret {
                // SAFETY: the function forwarded to checks the component and every pointer
                // (a NULL or foreign component, NULL arrays with n > 0) before it reads them;
                // what it cannot check is the importer's part of the FMI contract.
                unsafe { $body }
            }
        )*
    };
}
