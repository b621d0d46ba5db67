//! [`export_fmu!`](crate::export_fmu): the unprefixed FMI 2.0 C functions of one FMU's shared
//! library, each a stub that forwards to [`crate::export`].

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
