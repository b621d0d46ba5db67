//! [`export_fmu3!`](crate::export_fmu3): the FMI 3.0 C functions of one FMU's shared library,
//! from one list (each function's C signature and the function of [`crate::fmi3::export`] it
//! forwards to), through the same per-function wrapper as FMI 2.0's (`fmi2_stubs!`).

/// Defines the FMI 3.0 functions (Model Exchange and Co-Simulation; Scheduled Execution
/// refused) for one [`Slave`](crate::instance::Slave) type. Use it once, in the crate that
/// builds the FMU's shared library; an FMI 3.0 library exports no FMI 2.0 function.
#[macro_export]
macro_rules! export_fmu3 {
    ($slave:ty) => {
        mod fmi3_exports {
            #![allow(non_snake_case, clippy::missing_safety_doc, clippy::too_many_arguments)]
            use std::ffi::{c_char, c_void};
            use $crate::fmi3::export as x;
            use $crate::fmi3::export::{Flag, Handle, Scalar};
            use $crate::instance::{EventUse, Interface};
            use $crate::state::{Call, OtherType, State, Unserved};
            use $crate::variables::Value;
            type S = $slave;
            type Vr = u32;
            type Text = *const c_char;
            type Env = *mut c_void;
            type Log = $crate::sys3::fmi3LogMessageCallback;
            type St = $crate::sys3::fmi3Status;
            type Fs = $crate::sys3::fmi3FMUState;
            // Arguments this layer never reads (absent types, clocks): only their width.
            type Any = *const c_void;

            #[unsafe(no_mangle)]
            pub extern "C" fn fmi3GetVersion() -> *const c_char {
                x::version()
            }

            /// Enumerations: Int64 in FMI 3.0, Int32 items in the core.
            fn int64(v: i64) -> Result<Value, String> {
                i32::try_from(v)
                    .map(Value::Integer)
                    .map_err(|_| format!("{v} is beyond every enumeration item"))
            }

            $crate::fmi2_stubs! {
                fmi3InstantiateModelExchange(name: Text, token: Text, _resources: Text,
                    _visible: Flag, logging: Flag, env: Env, log: Log) -> Handle
                    => x::instantiate::<S>(name, token, Interface::ModelExchange,
                        EventUse::default(), logging, env, log);
                fmi3InstantiateCoSimulation(name: Text, token: Text, _resources: Text,
                    _visible: Flag, logging: Flag, event_mode: Flag, early_return: Flag,
                    _required: *const Vr, _n_required: usize, env: Env, log: Log,
                    _intermediate: Any) -> Handle
                    => x::instantiate::<S>(name, token, Interface::CoSimulation,
                        EventUse { event_mode_used: event_mode != 0,
                            early_return_allowed: early_return != 0 }, logging, env, log);
                fmi3InstantiateScheduledExecution(name: Text, _token: Text, _resources: Text,
                    _visible: Flag, _logging: Flag, env: Env, log: Log, _clock: Any,
                    _lock: Any, _unlock: Any) -> Handle
                    => x::instantiate_scheduled::<S>(name, env, log);
                fmi3FreeInstance(c: Handle) -> () => x::free_instance::<S>(c);
                fmi3SetDebugLogging(c: Handle, on: Flag, n: usize, categories: *const Text)
                    -> St => x::set_debug_logging::<S>(c, on, n, categories);
                fmi3EnterInitializationMode(c: Handle, _tolerance_defined: Flag,
                    _tolerance: f64, start: f64, stop_defined: Flag, stop: f64) -> St
                    => x::enter_initialization_mode::<S>(c, start, stop_defined, stop);
                fmi3ExitInitializationMode(c: Handle) -> St
                    => x::simple::<S>(c, Call::ExitInitializationMode,
                        |i| i.exit_initialization_mode());
                fmi3EnterEventMode(c: Handle) -> St => x::enter_event_mode::<S>(c);
                fmi3Terminate(c: Handle) -> St
                    => x::simple::<S>(c, Call::Terminate,
                        |i| i.transition(Call::Terminate, State::Terminated));
                fmi3Reset(c: Handle) -> St => x::simple::<S>(c, Call::Reset, |i| i.reset());

                fmi3GetFloat64(c: Handle, vr: *const Vr, n: usize, v: *mut f64, nv: usize)
                    -> St => x::get_float64::<S>(c, vr, n, v, nv);
                fmi3GetInt32(c: Handle, vr: *const Vr, n: usize, v: *mut i32, nv: usize) -> St
                    => x::get_scalars::<S, i32>(c, Scalar::Int32, vr, n, v, nv, |v| match v {
                        Value::Integer(i) => i,
                        _ => 0,
                    });
                fmi3GetInt64(c: Handle, vr: *const Vr, n: usize, v: *mut i64, nv: usize) -> St
                    => x::get_scalars::<S, i64>(c, Scalar::Int64, vr, n, v, nv, |v| match v {
                        Value::Integer(i) => i64::from(i),
                        _ => 0,
                    });
                fmi3GetBoolean(c: Handle, vr: *const Vr, n: usize, v: *mut Flag, nv: usize)
                    -> St
                    => x::get_scalars::<S, Flag>(c, Scalar::Boolean, vr, n, v, nv,
                        |v| Flag::from(v == Value::Boolean(true)));
                fmi3GetString(c: Handle, vr: *const Vr, n: usize, v: *mut Text, nv: usize)
                    -> St => x::get_strings::<S>(c, vr, n, v, nv);
                fmi3SetFloat64(c: Handle, vr: *const Vr, n: usize, v: *const f64, nv: usize)
                    -> St => x::set_float64::<S>(c, vr, n, v, nv);
                fmi3SetInt32(c: Handle, vr: *const Vr, n: usize, v: *const i32, nv: usize)
                    -> St
                    => x::set_scalars::<S, i32>(c, Scalar::Int32, vr, n, v, nv,
                        |v| Ok(Value::Integer(v)));
                fmi3SetInt64(c: Handle, vr: *const Vr, n: usize, v: *const i64, nv: usize)
                    -> St => x::set_scalars::<S, i64>(c, Scalar::Int64, vr, n, v, nv, int64);
                // Any non-zero byte is true.
                fmi3SetBoolean(c: Handle, vr: *const Vr, n: usize, v: *const Flag, nv: usize)
                    -> St
                    => x::set_scalars::<S, Flag>(c, Scalar::Boolean, vr, n, v, nv,
                        |b| Ok(Value::Boolean(b != 0)));
                fmi3SetString(c: Handle, vr: *const Vr, n: usize, v: *const Text, nv: usize)
                    -> St => x::set_strings::<S>(c, vr, n, v, nv);

                fmi3GetFloat32(c: Handle, vr: *const Vr, n: usize, _v: Any, _nv: usize) -> St
                    => x::absent::<S>(c, Call::GetOther(OtherType::Float32), vr, n);
                fmi3GetInt8(c: Handle, vr: *const Vr, n: usize, _v: Any, _nv: usize) -> St
                    => x::absent::<S>(c, Call::GetOther(OtherType::Int8), vr, n);
                fmi3GetUInt8(c: Handle, vr: *const Vr, n: usize, _v: Any, _nv: usize) -> St
                    => x::absent::<S>(c, Call::GetOther(OtherType::UInt8), vr, n);
                fmi3GetInt16(c: Handle, vr: *const Vr, n: usize, _v: Any, _nv: usize) -> St
                    => x::absent::<S>(c, Call::GetOther(OtherType::Int16), vr, n);
                fmi3GetUInt16(c: Handle, vr: *const Vr, n: usize, _v: Any, _nv: usize) -> St
                    => x::absent::<S>(c, Call::GetOther(OtherType::UInt16), vr, n);
                fmi3GetUInt32(c: Handle, vr: *const Vr, n: usize, _v: Any, _nv: usize) -> St
                    => x::absent::<S>(c, Call::GetOther(OtherType::UInt32), vr, n);
                fmi3GetUInt64(c: Handle, vr: *const Vr, n: usize, _v: Any, _nv: usize) -> St
                    => x::absent::<S>(c, Call::GetOther(OtherType::UInt64), vr, n);
                fmi3GetBinary(c: Handle, vr: *const Vr, n: usize, _sizes: Any, _v: Any,
                    _nv: usize) -> St
                    => x::absent::<S>(c, Call::GetOther(OtherType::Binary), vr, n);
                fmi3GetClock(c: Handle, vr: *const Vr, n: usize, _v: Any) -> St
                    => x::absent::<S>(c, Call::GetOther(OtherType::Clock), vr, n);
                fmi3SetFloat32(c: Handle, vr: *const Vr, n: usize, _v: Any, _nv: usize) -> St
                    => x::absent::<S>(c, Call::SetOther(OtherType::Float32), vr, n);
                fmi3SetInt8(c: Handle, vr: *const Vr, n: usize, _v: Any, _nv: usize) -> St
                    => x::absent::<S>(c, Call::SetOther(OtherType::Int8), vr, n);
                fmi3SetUInt8(c: Handle, vr: *const Vr, n: usize, _v: Any, _nv: usize) -> St
                    => x::absent::<S>(c, Call::SetOther(OtherType::UInt8), vr, n);
                fmi3SetInt16(c: Handle, vr: *const Vr, n: usize, _v: Any, _nv: usize) -> St
                    => x::absent::<S>(c, Call::SetOther(OtherType::Int16), vr, n);
                fmi3SetUInt16(c: Handle, vr: *const Vr, n: usize, _v: Any, _nv: usize) -> St
                    => x::absent::<S>(c, Call::SetOther(OtherType::UInt16), vr, n);
                fmi3SetUInt32(c: Handle, vr: *const Vr, n: usize, _v: Any, _nv: usize) -> St
                    => x::absent::<S>(c, Call::SetOther(OtherType::UInt32), vr, n);
                fmi3SetUInt64(c: Handle, vr: *const Vr, n: usize, _v: Any, _nv: usize) -> St
                    => x::absent::<S>(c, Call::SetOther(OtherType::UInt64), vr, n);
                fmi3SetBinary(c: Handle, vr: *const Vr, n: usize, _sizes: Any, _v: Any,
                    _nv: usize) -> St
                    => x::absent::<S>(c, Call::SetOther(OtherType::Binary), vr, n);
                fmi3SetClock(c: Handle, vr: *const Vr, n: usize, _v: Any) -> St
                    => x::absent::<S>(c, Call::SetOther(OtherType::Clock), vr, n);
                fmi3GetIntervalDecimal(c: Handle, vr: *const Vr, n: usize, _v: Any, _q: Any)
                    -> St => x::absent::<S>(c, Call::GetOther(OtherType::IntervalDecimal), vr, n);
                fmi3GetIntervalFraction(c: Handle, vr: *const Vr, n: usize, _counters: Any, _resolutions: Any,
                    _q: Any) -> St
                    => x::absent::<S>(c, Call::GetOther(OtherType::IntervalFraction), vr, n);
                fmi3GetShiftDecimal(c: Handle, vr: *const Vr, n: usize, _v: Any) -> St
                    => x::absent::<S>(c, Call::GetOther(OtherType::ShiftDecimal), vr, n);
                fmi3GetShiftFraction(c: Handle, vr: *const Vr, n: usize, _counters: Any, _resolutions: Any)
                    -> St => x::absent::<S>(c, Call::GetOther(OtherType::ShiftFraction), vr, n);
                fmi3SetIntervalDecimal(c: Handle, vr: *const Vr, n: usize, _v: Any) -> St
                    => x::absent::<S>(c, Call::SetOther(OtherType::IntervalDecimal), vr, n);
                fmi3SetIntervalFraction(c: Handle, vr: *const Vr, n: usize, _counters: Any, _resolutions: Any)
                    -> St => x::absent::<S>(c, Call::SetOther(OtherType::IntervalFraction), vr, n);
                fmi3SetShiftDecimal(c: Handle, vr: *const Vr, n: usize, _v: Any) -> St
                    => x::absent::<S>(c, Call::SetOther(OtherType::ShiftDecimal), vr, n);
                fmi3SetShiftFraction(c: Handle, vr: *const Vr, n: usize, _counters: Any, _resolutions: Any)
                    -> St => x::absent::<S>(c, Call::SetOther(OtherType::ShiftFraction), vr, n);

                fmi3GetNumberOfVariableDependencies(c: Handle, _vr: Vr, _n: *mut usize) -> St
                    => x::unserved::<S>(c, Unserved::NumberOfVariableDependencies,
                        "the dependencies are those of modelDescription.xml's ModelStructure");
                fmi3GetVariableDependencies(c: Handle, _vr: Vr, _a: Any, _b: Any, _d: Any,
                    _e: Any, _n: usize) -> St
                    => x::unserved::<S>(c, Unserved::VariableDependencies,
                        "the dependencies are those of modelDescription.xml's ModelStructure");
                fmi3EvaluateDiscreteStates(c: Handle) -> St
                    => x::unserved::<S>(c, Unserved::EvaluateDiscreteStates,
                        "this FMU has no clocks");
                fmi3ActivateModelPartition(c: Handle, _clock: Vr, _time: f64) -> St
                    => x::unserved::<S>(c, Unserved::ActivateModelPartition,
                        "Scheduled Execution is not offered");
                fmi3EnterConfigurationMode(c: Handle) -> St
                    => x::enter_configuration_mode::<S>(c);
                fmi3ExitConfigurationMode(c: Handle) -> St
                    => x::simple::<S>(c, Call::ExitConfigurationMode,
                        |i| i.transition(Call::ExitConfigurationMode, State::Instantiated));

                fmi3GetFMUState(c: Handle, s: *mut Fs) -> St => x::get_fmu_state::<S>(c, s);
                fmi3SetFMUState(c: Handle, s: Fs) -> St => x::set_fmu_state::<S>(c, s);
                fmi3FreeFMUState(c: Handle, s: *mut Fs) -> St => x::free_fmu_state::<S>(c, s);
                fmi3SerializedFMUStateSize(c: Handle, s: Fs, n: *mut usize) -> St
                    => x::serialized_size::<S>(c, s, n);
                fmi3SerializeFMUState(c: Handle, s: Fs, b: *mut u8, n: usize) -> St
                    => x::serialize_fmu_state::<S>(c, s, b, n);
                fmi3DeserializeFMUState(c: Handle, b: *const u8, n: usize, s: *mut Fs) -> St
                    => x::deserialize_fmu_state::<S>(c, b, n, s);

                fmi3GetDirectionalDerivative(c: Handle, u: *const Vr, nu: usize, k: *const Vr,
                    nk: usize, seed: *const f64, ns: usize, out: *mut f64, no: usize) -> St
                    => x::derivative::<S>(c, false, u, nu, k, nk, seed, ns, out, no);
                fmi3GetAdjointDerivative(c: Handle, u: *const Vr, nu: usize, k: *const Vr,
                    nk: usize, seed: *const f64, ns: usize, out: *mut f64, no: usize) -> St
                    => x::derivative::<S>(c, true, u, nu, k, nk, seed, ns, out, no);

                fmi3UpdateDiscreteStates(c: Handle, need: *mut Flag, terminate: *mut Flag,
                    nominals: *mut Flag, values: *mut Flag, next_defined: *mut Flag,
                    next: *mut f64) -> St
                    => x::update_discrete_states::<S>(c, need, terminate, nominals, values,
                        next_defined, next);
                fmi3EnterContinuousTimeMode(c: Handle) -> St
                    => x::simple::<S>(c, Call::EnterContinuousTimeMode,
                        |i| i.transition(Call::EnterContinuousTimeMode, State::ContinuousTimeMode));
                fmi3CompletedIntegratorStep(c: Handle, _no_prior: Flag, e: *mut Flag,
                    t: *mut Flag) -> St => x::completed_integrator_step::<S>(c, e, t);
                fmi3SetTime(c: Handle, t: f64) -> St
                    => x::simple::<S>(c, Call::SetTime, |i| i.set_time(t));
                // The array is only read.
                fmi3SetContinuousStates(c: Handle, v: *const f64, n: usize) -> St
                    => x::vector::<S>(c, Call::SetContinuousStates, v as *mut f64, n);
                fmi3GetContinuousStateDerivatives(c: Handle, v: *mut f64, n: usize) -> St
                    => x::vector::<S>(c, Call::GetDerivatives, v, n);
                fmi3GetEventIndicators(c: Handle, v: *mut f64, n: usize) -> St
                    => x::vector::<S>(c, Call::GetEventIndicators, v, n);
                fmi3GetContinuousStates(c: Handle, v: *mut f64, n: usize) -> St
                    => x::vector::<S>(c, Call::GetContinuousStates, v, n);
                fmi3GetNominalsOfContinuousStates(c: Handle, v: *mut f64, n: usize) -> St
                    => x::vector::<S>(c, Call::GetNominalsOfContinuousStates, v, n);
                fmi3GetNumberOfEventIndicators(c: Handle, n: *mut usize) -> St
                    => x::count::<S>(c, Call::GetNumberOfEventIndicators, n);
                fmi3GetNumberOfContinuousStates(c: Handle, n: *mut usize) -> St
                    => x::count::<S>(c, Call::GetNumberOfContinuousStates, n);

                fmi3EnterStepMode(c: Handle) -> St
                    => x::simple::<S>(c, Call::EnterStepMode,
                        |i| i.transition(Call::EnterStepMode, State::StepComplete));
                fmi3GetOutputDerivatives(c: Handle, vr: *const Vr, n: usize, o: *const i32,
                    v: *mut f64, nv: usize) -> St
                    => x::get_output_derivatives::<S>(c, vr, n, o, v, nv);
                fmi3DoStep(c: Handle, t: f64, h: f64, _no_prior: Flag, event: *mut Flag,
                    terminate: *mut Flag, early: *mut Flag, last: *mut f64) -> St
                    => x::do_step::<S>(c, t, h, event, terminate, early, last);
            }
        }
    };
}
