//! [`export_fmi3!`](crate::export_fmi3): the FMI 3.0 C functions of one FMU's shared library,
//! from one list (each function's C signature and the function of [`crate::fmi3::export`] it
//! forwards to), through the same per-function wrapper as FMI 2.0's (`fmi_stubs!`).

/// Defines the FMI 3.0 functions (Model Exchange and Co-Simulation; Scheduled Execution
/// refused) for one [`Model`](crate::instance::Model) type. Use it once, in the crate that
/// builds the FMU's shared library; an FMI 3.0 library exports no FMI 2.0 function.
#[macro_export]
macro_rules! export_fmi3 {
    ($model:ty) => {
        mod fmi3_exports {
            #![allow(non_snake_case, clippy::missing_safety_doc, clippy::too_many_arguments)]
            // The model type as the caller names it, from the module the macro is used in.
            #[allow(unused_imports)]
            use super::*;
            use std::ffi::{c_char, c_void};
            use $crate::fmi3::export as x;
            use $crate::fmi3::export::{Flag, Handle, Scalar};
            use $crate::instance::{EventUse, Interface};
            use $crate::state::{Call, OtherType, State, Unserved};
            use $crate::sys3::*;
            use $crate::variables::Value;
            type S = $model;
            type Vr = u32;
            type Text = *const c_char;
            type Env = *mut c_void;
            type Log = $crate::sys3::fmi3LogMessageCallback;
            type St = $crate::sys3::fmi3Status;
            type Fs = $crate::sys3::fmi3FMUState;

            #[unsafe(no_mangle)]
            pub extern "C" fn fmi3GetVersion() -> *const c_char {
                x::version()
            }
            const _: fmi3GetVersionTYPE = Some(fmi3GetVersion);

            /// Enumerations: Int64 in FMI 3.0, Int32 items in the core.
            fn int64(v: i64) -> Result<Value, String> {
                i32::try_from(v)
                    .map(Value::Integer)
                    .map_err(|_| format!("{v} is beyond every enumeration item"))
            }

            $crate::fmi_stubs! {
                fmi3InstantiateModelExchange(name: Text, token: Text, _resources: Text,
                    _visible: Flag, logging: Flag, env: Env, log: Log) -> Handle
                    as fmi3InstantiateModelExchangeTYPE
                    => x::instantiate::<S>(name, token, Interface::ModelExchange,
                        EventUse::default(), logging, env, log);
                fmi3InstantiateCoSimulation(name: Text, token: Text, _resources: Text,
                    _visible: Flag, logging: Flag, event_mode: Flag, early_return: Flag,
                    _required: *const Vr, _n_required: usize, env: Env, log: Log,
                    _intermediate: fmi3IntermediateUpdateCallback) -> Handle
                    as fmi3InstantiateCoSimulationTYPE
                    => x::instantiate::<S>(name, token, Interface::CoSimulation,
                        EventUse { event_mode_used: event_mode,
                            early_return_allowed: early_return }, logging, env, log);
                fmi3InstantiateScheduledExecution(name: Text, _token: Text, _resources: Text,
                    _visible: Flag, _logging: Flag, env: Env, log: Log,
                    _clock: fmi3ClockUpdateCallback, _lock: fmi3LockPreemptionCallback,
                    _unlock: fmi3UnlockPreemptionCallback) -> Handle
                    as fmi3InstantiateScheduledExecutionTYPE
                    => x::instantiate_scheduled::<S>(name, env, log);
                fmi3FreeInstance(c: Handle) -> ()
                    as fmi3FreeInstanceTYPE => x::free_instance::<S>(c);
                fmi3SetDebugLogging(c: Handle, on: Flag, n: usize, categories: *const Text)
                    -> St
                    as fmi3SetDebugLoggingTYPE => x::set_debug_logging::<S>(c, on, n, categories);
                fmi3EnterInitializationMode(c: Handle, _tolerance_defined: Flag,
                    _tolerance: f64, start: f64, stop_defined: Flag, stop: f64) -> St
                    as fmi3EnterInitializationModeTYPE
                    => x::enter_initialization_mode::<S>(c, start, stop_defined, stop);
                fmi3ExitInitializationMode(c: Handle) -> St
                    as fmi3ExitInitializationModeTYPE
                    => x::simple::<S>(c, Call::ExitInitializationMode,
                        |i| i.exit_initialization_mode());
                fmi3EnterEventMode(c: Handle) -> St
                    as fmi3EnterEventModeTYPE => x::enter_event_mode::<S>(c);
                fmi3Terminate(c: Handle) -> St
                    as fmi3TerminateTYPE => x::simple::<S>(c, Call::Terminate,
                        |i| i.transition(Call::Terminate, State::Terminated));
                fmi3Reset(c: Handle) -> St
                    as fmi3ResetTYPE => x::simple::<S>(c, Call::Reset, |i| i.reset());

                fmi3GetFloat64(c: Handle, vr: *const Vr, n: usize, v: *mut f64, nv: usize)
                    -> St
                    as fmi3GetFloat64TYPE => x::get_float64::<S>(c, vr, n, v, nv);
                fmi3GetInt32(c: Handle, vr: *const Vr, n: usize, v: *mut i32, nv: usize) -> St
                    as fmi3GetInt32TYPE
                    => x::get_scalars::<S, i32>(c, Scalar::Int32, vr, n, v, nv, |v| match v {
                        Value::Integer(i) => i,
                        _ => 0,
                    });
                fmi3GetInt64(c: Handle, vr: *const Vr, n: usize, v: *mut i64, nv: usize) -> St
                    as fmi3GetInt64TYPE
                    => x::get_scalars::<S, i64>(c, Scalar::Int64, vr, n, v, nv, |v| match v {
                        Value::Integer(i) => i64::from(i),
                        _ => 0,
                    });
                fmi3GetBoolean(c: Handle, vr: *const Vr, n: usize, v: *mut Flag, nv: usize)
                    -> St
                    as fmi3GetBooleanTYPE
                    => x::get_scalars::<S, Flag>(c, Scalar::Boolean, vr, n, v, nv,
                        |v| Flag::from(v == Value::Boolean(true)));
                fmi3GetString(c: Handle, vr: *const Vr, n: usize, v: *mut Text, nv: usize)
                    -> St
                    as fmi3GetStringTYPE => x::get_strings::<S>(c, vr, n, v, nv);
                fmi3SetFloat64(c: Handle, vr: *const Vr, n: usize, v: *const f64, nv: usize)
                    -> St
                    as fmi3SetFloat64TYPE => x::set_float64::<S>(c, vr, n, v, nv);
                fmi3SetInt32(c: Handle, vr: *const Vr, n: usize, v: *const i32, nv: usize)
                    -> St
                    as fmi3SetInt32TYPE => x::set_scalars::<S, i32>(c, Scalar::Int32, vr, n, v, nv,
                        |v| Ok(Value::Integer(v)));
                fmi3SetInt64(c: Handle, vr: *const Vr, n: usize, v: *const i64, nv: usize)
                    -> St
                    as fmi3SetInt64TYPE
                    => x::set_scalars::<S, i64>(c, Scalar::Int64, vr, n, v, nv, int64);
                // Any non-zero byte is true: the array is read as bytes, so that a C bool that
                // is neither 0 nor 1 is no undefined behaviour here.
                fmi3SetBoolean(c: Handle, vr: *const Vr, n: usize, v: *const Flag, nv: usize)
                    -> St
                    as fmi3SetBooleanTYPE
                    => x::set_scalars::<S, u8>(c, Scalar::Boolean, vr, n, v.cast::<u8>(), nv,
                        |b| Ok(Value::Boolean(b != 0)));
                fmi3SetString(c: Handle, vr: *const Vr, n: usize, v: *const Text, nv: usize)
                    -> St
                    as fmi3SetStringTYPE => x::set_strings::<S>(c, vr, n, v, nv);

                fmi3GetFloat32(c: Handle, vr: *const Vr, n: usize, _v: *mut f32, _nv: usize) -> St
                    as fmi3GetFloat32TYPE
                    => x::absent::<S>(c, Call::GetOther(OtherType::Float32), vr, n);
                fmi3GetInt8(c: Handle, vr: *const Vr, n: usize, _v: *mut i8, _nv: usize) -> St
                    as fmi3GetInt8TYPE => x::absent::<S>(c, Call::GetOther(OtherType::Int8), vr, n);
                fmi3GetUInt8(c: Handle, vr: *const Vr, n: usize, _v: *mut u8, _nv: usize) -> St
                    as fmi3GetUInt8TYPE
                    => x::absent::<S>(c, Call::GetOther(OtherType::UInt8), vr, n);
                fmi3GetInt16(c: Handle, vr: *const Vr, n: usize, _v: *mut i16, _nv: usize) -> St
                    as fmi3GetInt16TYPE
                    => x::absent::<S>(c, Call::GetOther(OtherType::Int16), vr, n);
                fmi3GetUInt16(c: Handle, vr: *const Vr, n: usize, _v: *mut u16, _nv: usize) -> St
                    as fmi3GetUInt16TYPE
                    => x::absent::<S>(c, Call::GetOther(OtherType::UInt16), vr, n);
                fmi3GetUInt32(c: Handle, vr: *const Vr, n: usize, _v: *mut u32, _nv: usize) -> St
                    as fmi3GetUInt32TYPE
                    => x::absent::<S>(c, Call::GetOther(OtherType::UInt32), vr, n);
                fmi3GetUInt64(c: Handle, vr: *const Vr, n: usize, _v: *mut u64, _nv: usize) -> St
                    as fmi3GetUInt64TYPE
                    => x::absent::<S>(c, Call::GetOther(OtherType::UInt64), vr, n);
                fmi3GetBinary(c: Handle, vr: *const Vr, n: usize, _sizes: *mut usize,
                    _v: *mut fmi3Binary,
                    _nv: usize) -> St
                    as fmi3GetBinaryTYPE
                    => x::absent::<S>(c, Call::GetOther(OtherType::Binary), vr, n);
                fmi3GetClock(c: Handle, vr: *const Vr, n: usize, _v: *mut fmi3Clock) -> St
                    as fmi3GetClockTYPE
                    => x::absent::<S>(c, Call::GetOther(OtherType::Clock), vr, n);
                fmi3SetFloat32(c: Handle, vr: *const Vr, n: usize, _v: *const f32, _nv: usize) -> St
                    as fmi3SetFloat32TYPE
                    => x::absent::<S>(c, Call::SetOther(OtherType::Float32), vr, n);
                fmi3SetInt8(c: Handle, vr: *const Vr, n: usize, _v: *const i8, _nv: usize) -> St
                    as fmi3SetInt8TYPE => x::absent::<S>(c, Call::SetOther(OtherType::Int8), vr, n);
                fmi3SetUInt8(c: Handle, vr: *const Vr, n: usize, _v: *const u8, _nv: usize) -> St
                    as fmi3SetUInt8TYPE
                    => x::absent::<S>(c, Call::SetOther(OtherType::UInt8), vr, n);
                fmi3SetInt16(c: Handle, vr: *const Vr, n: usize, _v: *const i16, _nv: usize) -> St
                    as fmi3SetInt16TYPE
                    => x::absent::<S>(c, Call::SetOther(OtherType::Int16), vr, n);
                fmi3SetUInt16(c: Handle, vr: *const Vr, n: usize, _v: *const u16, _nv: usize) -> St
                    as fmi3SetUInt16TYPE
                    => x::absent::<S>(c, Call::SetOther(OtherType::UInt16), vr, n);
                fmi3SetUInt32(c: Handle, vr: *const Vr, n: usize, _v: *const u32, _nv: usize) -> St
                    as fmi3SetUInt32TYPE
                    => x::absent::<S>(c, Call::SetOther(OtherType::UInt32), vr, n);
                fmi3SetUInt64(c: Handle, vr: *const Vr, n: usize, _v: *const u64, _nv: usize) -> St
                    as fmi3SetUInt64TYPE
                    => x::absent::<S>(c, Call::SetOther(OtherType::UInt64), vr, n);
                fmi3SetBinary(c: Handle, vr: *const Vr, n: usize, _sizes: *const usize,
                    _v: *const fmi3Binary,
                    _nv: usize) -> St
                    as fmi3SetBinaryTYPE
                    => x::absent::<S>(c, Call::SetOther(OtherType::Binary), vr, n);
                fmi3SetClock(c: Handle, vr: *const Vr, n: usize, _v: *const fmi3Clock) -> St
                    as fmi3SetClockTYPE
                    => x::absent::<S>(c, Call::SetOther(OtherType::Clock), vr, n);
                fmi3GetIntervalDecimal(c: Handle, vr: *const Vr, n: usize, _v: *mut f64,
                    _q: *mut fmi3IntervalQualifier)
                    -> St
                    as fmi3GetIntervalDecimalTYPE
                    => x::absent::<S>(c, Call::GetOther(OtherType::IntervalDecimal), vr, n);
                fmi3GetIntervalFraction(c: Handle, vr: *const Vr, n: usize, _counters: *mut u64,
                    _resolutions: *mut u64, _q: *mut fmi3IntervalQualifier) -> St
                    as fmi3GetIntervalFractionTYPE
                    => x::absent::<S>(c, Call::GetOther(OtherType::IntervalFraction), vr, n);
                fmi3GetShiftDecimal(c: Handle, vr: *const Vr, n: usize, _v: *mut f64) -> St
                    as fmi3GetShiftDecimalTYPE
                    => x::absent::<S>(c, Call::GetOther(OtherType::ShiftDecimal), vr, n);
                fmi3GetShiftFraction(c: Handle, vr: *const Vr, n: usize, _counters: *mut u64,
                    _resolutions: *mut u64)
                    -> St
                    as fmi3GetShiftFractionTYPE
                    => x::absent::<S>(c, Call::GetOther(OtherType::ShiftFraction), vr, n);
                fmi3SetIntervalDecimal(c: Handle, vr: *const Vr, n: usize, _v: *const f64) -> St
                    as fmi3SetIntervalDecimalTYPE
                    => x::absent::<S>(c, Call::SetOther(OtherType::IntervalDecimal), vr, n);
                fmi3SetIntervalFraction(c: Handle, vr: *const Vr, n: usize, _counters: *const u64,
                    _resolutions: *const u64)
                    -> St
                    as fmi3SetIntervalFractionTYPE
                    => x::absent::<S>(c, Call::SetOther(OtherType::IntervalFraction), vr, n);
                fmi3SetShiftDecimal(c: Handle, vr: *const Vr, n: usize, _v: *const f64) -> St
                    as fmi3SetShiftDecimalTYPE
                    => x::absent::<S>(c, Call::SetOther(OtherType::ShiftDecimal), vr, n);
                fmi3SetShiftFraction(c: Handle, vr: *const Vr, n: usize, _counters: *const u64,
                    _resolutions: *const u64)
                    -> St
                    as fmi3SetShiftFractionTYPE
                    => x::absent::<S>(c, Call::SetOther(OtherType::ShiftFraction), vr, n);

                fmi3GetNumberOfVariableDependencies(c: Handle, _vr: Vr, _n: *mut usize) -> St
                    as fmi3GetNumberOfVariableDependenciesTYPE
                    => x::unserved::<S>(c, Unserved::NumberOfVariableDependencies,
                        "the dependencies are those of modelDescription.xml's ModelStructure");
                fmi3GetVariableDependencies(c: Handle, _vr: Vr, _a: *mut usize, _b: *mut Vr,
                    _d: *mut usize, _e: *mut fmi3DependencyKind, _n: usize) -> St
                    as fmi3GetVariableDependenciesTYPE
                    => x::unserved::<S>(c, Unserved::VariableDependencies,
                        "the dependencies are those of modelDescription.xml's ModelStructure");
                fmi3EvaluateDiscreteStates(c: Handle) -> St
                    as fmi3EvaluateDiscreteStatesTYPE
                    => x::unserved::<S>(c, Unserved::EvaluateDiscreteStates,
                        "this FMU has no clocks");
                fmi3ActivateModelPartition(c: Handle, _clock: Vr, _time: f64) -> St
                    as fmi3ActivateModelPartitionTYPE
                    => x::unserved::<S>(c, Unserved::ActivateModelPartition,
                        "Scheduled Execution is not offered");
                fmi3EnterConfigurationMode(c: Handle) -> St
                    as fmi3EnterConfigurationModeTYPE => x::enter_configuration_mode::<S>(c);
                fmi3ExitConfigurationMode(c: Handle) -> St
                    as fmi3ExitConfigurationModeTYPE
                    => x::simple::<S>(c, Call::ExitConfigurationMode,
                        |i| i.transition(Call::ExitConfigurationMode, State::Instantiated));

                fmi3GetFMUState(c: Handle, s: *mut Fs) -> St
                    as fmi3GetFMUStateTYPE => x::get_fmu_state::<S>(c, s);
                fmi3SetFMUState(c: Handle, s: Fs) -> St
                    as fmi3SetFMUStateTYPE => x::set_fmu_state::<S>(c, s);
                fmi3FreeFMUState(c: Handle, s: *mut Fs) -> St
                    as fmi3FreeFMUStateTYPE => x::free_fmu_state::<S>(c, s);
                fmi3SerializedFMUStateSize(c: Handle, s: Fs, n: *mut usize) -> St
                    as fmi3SerializedFMUStateSizeTYPE => x::serialized_size::<S>(c, s, n);
                fmi3SerializeFMUState(c: Handle, s: Fs, b: *mut u8, n: usize) -> St
                    as fmi3SerializeFMUStateTYPE => x::serialize_fmu_state::<S>(c, s, b, n);
                fmi3DeserializeFMUState(c: Handle, b: *const u8, n: usize, s: *mut Fs) -> St
                    as fmi3DeserializeFMUStateTYPE => x::deserialize_fmu_state::<S>(c, b, n, s);

                fmi3GetDirectionalDerivative(c: Handle, u: *const Vr, nu: usize, k: *const Vr,
                    nk: usize, seed: *const f64, ns: usize, out: *mut f64, no: usize) -> St
                    as fmi3GetDirectionalDerivativeTYPE
                    => x::derivative::<S>(c, false, u, nu, k, nk, seed, ns, out, no);
                fmi3GetAdjointDerivative(c: Handle, u: *const Vr, nu: usize, k: *const Vr,
                    nk: usize, seed: *const f64, ns: usize, out: *mut f64, no: usize) -> St
                    as fmi3GetAdjointDerivativeTYPE
                    => x::derivative::<S>(c, true, u, nu, k, nk, seed, ns, out, no);

                fmi3UpdateDiscreteStates(c: Handle, need: *mut Flag, terminate: *mut Flag,
                    nominals: *mut Flag, values: *mut Flag, next_defined: *mut Flag,
                    next: *mut f64) -> St
                    as fmi3UpdateDiscreteStatesTYPE
                    => x::update_discrete_states::<S>(c, need, terminate, nominals, values,
                        next_defined, next);
                fmi3EnterContinuousTimeMode(c: Handle) -> St
                    as fmi3EnterContinuousTimeModeTYPE
                    => x::simple::<S>(c, Call::EnterContinuousTimeMode,
                        |i| i.transition(Call::EnterContinuousTimeMode, State::ContinuousTimeMode));
                fmi3CompletedIntegratorStep(c: Handle, _no_prior: Flag, e: *mut Flag,
                    t: *mut Flag) -> St
                    as fmi3CompletedIntegratorStepTYPE
                    => x::completed_integrator_step::<S>(c, e, t);
                fmi3SetTime(c: Handle, t: f64) -> St
                    as fmi3SetTimeTYPE => x::simple::<S>(c, Call::SetTime, |i| i.set_time(t));
                // The array is only read.
                fmi3SetContinuousStates(c: Handle, v: *const f64, n: usize) -> St
                    as fmi3SetContinuousStatesTYPE
                    => x::vector::<S>(c, Call::SetContinuousStates, v as *mut f64, n);
                fmi3GetContinuousStateDerivatives(c: Handle, v: *mut f64, n: usize) -> St
                    as fmi3GetContinuousStateDerivativesTYPE
                    => x::vector::<S>(c, Call::GetDerivatives, v, n);
                fmi3GetEventIndicators(c: Handle, v: *mut f64, n: usize) -> St
                    as fmi3GetEventIndicatorsTYPE
                    => x::vector::<S>(c, Call::GetEventIndicators, v, n);
                fmi3GetContinuousStates(c: Handle, v: *mut f64, n: usize) -> St
                    as fmi3GetContinuousStatesTYPE
                    => x::vector::<S>(c, Call::GetContinuousStates, v, n);
                fmi3GetNominalsOfContinuousStates(c: Handle, v: *mut f64, n: usize) -> St
                    as fmi3GetNominalsOfContinuousStatesTYPE
                    => x::vector::<S>(c, Call::GetNominalsOfContinuousStates, v, n);
                fmi3GetNumberOfEventIndicators(c: Handle, n: *mut usize) -> St
                    as fmi3GetNumberOfEventIndicatorsTYPE
                    => x::count::<S>(c, Call::GetNumberOfEventIndicators, n);
                fmi3GetNumberOfContinuousStates(c: Handle, n: *mut usize) -> St
                    as fmi3GetNumberOfContinuousStatesTYPE
                    => x::count::<S>(c, Call::GetNumberOfContinuousStates, n);

                fmi3EnterStepMode(c: Handle) -> St
                    as fmi3EnterStepModeTYPE => x::simple::<S>(c, Call::EnterStepMode,
                        |i| i.transition(Call::EnterStepMode, State::StepComplete));
                fmi3GetOutputDerivatives(c: Handle, vr: *const Vr, n: usize, o: *const i32,
                    v: *mut f64, nv: usize) -> St
                    as fmi3GetOutputDerivativesTYPE
                    => x::get_output_derivatives::<S>(c, vr, n, o, v, nv);
                fmi3DoStep(c: Handle, t: f64, h: f64, _no_prior: Flag, event: *mut Flag,
                    terminate: *mut Flag, early: *mut Flag, last: *mut f64) -> St
                    as fmi3DoStepTYPE => x::do_step::<S>(c, t, h, event, terminate, early, last);
            }
        }
    };
}
