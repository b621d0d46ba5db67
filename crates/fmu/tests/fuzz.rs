//! Call-sequence fuzzing of the raw C ABI: random sequences of FMI calls with random arguments,
//! on Co-Simulation and Model Exchange instances, checked against the FMI 2.0 state machines
//! as the standard tabulates them (coded here independently of `crates/fmi-export/src/state.rs`).
//!
//! Every FMU-state call (get, set, free, size and serialise, deserialise) is tried in every
//! state, with the instance's own live and freed states, states of another instance of the
//! same model, of the other interface and of another model's library, and with blobs that are
//! the instance's own, of the other interface, of another model, or corrupt.
//!
//! The default run tries 7 models x 2 interfaces x 24 sequences of up to 60 calls. The long
//! mode, `EWB_FUZZ_CALLS=1000000 cargo test --release --test fuzz -- --nocapture`, tries at
//! least that many calls and prints the count.

use ewb::ModelId;
use ewb::brake_fmu::info;
use ewb::fmi::sys::*;
use ewb_test_support::ffi::*;
use proptest::prelude::*;
use proptest::test_runner::{Config, TestRunner};
use std::sync::atomic::{AtomicUsize, Ordering};

/// The states of the standard's tables that a sequence can reach.
#[derive(Clone, Copy, Debug, PartialEq)]
enum St {
    None,
    Instantiated,
    Init,
    /// Co-Simulation.
    StepComplete,
    /// Model Exchange.
    EventMode,
    /// Model Exchange.
    ContinuousTime,
    Terminated,
    Error,
}

/// Which FMU state a state call is given.
#[derive(Clone, Copy, Debug)]
enum Which {
    /// One of the instance's own live states (the k-th, modulo how many there are).
    Own(usize),
    /// One the instance made and freed.
    Freed,
    /// A live state of another instance of the same model and interface.
    Sibling,
    /// A live state of an instance of the same model and the other interface.
    OtherInterface,
    /// A live state of another model's library.
    OtherLibrary,
    Null,
}

/// Which bytes fmi2DeSerializeFMUstate is given.
#[derive(Clone, Copy, Debug)]
enum Bytes {
    /// A blob this instance serialised (the k-th, modulo how many there are).
    Own(usize),
    Sibling,
    OtherInterface,
    OtherLibrary,
    Corrupt,
}

#[derive(Clone, Debug)]
enum Op {
    Instantiate {
        good_guid: bool,
        good_name: bool,
    },
    Setup {
        start: f64,
        stop: Option<f64>,
    },
    Enter,
    Exit,
    Terminate,
    Reset,
    SetReal {
        vrs: Vec<u32>,
        values: Vec<f64>,
        null: bool,
    },
    SetInteger {
        vrs: Vec<u32>,
        values: Vec<i32>,
    },
    GetReal {
        vrs: Vec<u32>,
        null: bool,
    },
    DoStep {
        t_offset: f64,
        h: f64,
    },
    DebugLogging {
        on: bool,
        categories: Vec<&'static str>,
    },
    LastSuccessfulTime,
    // Model Exchange
    EnterEventMode,
    NewDiscreteStates,
    EnterContinuousTime,
    CompletedIntegratorStep,
    SetTime {
        t_offset: f64,
    },
    SetStates {
        value: f64,
    },
    GetDerivatives,
    // FMU states
    GetState {
        reuse: bool,
    },
    SetState(Which),
    FreeState(Which),
    Serialize(Which),
    Deserialize {
        bytes: Bytes,
        garbage_out: bool,
    },
    Free,
}

fn value() -> impl Strategy<Value = f64> {
    prop_oneof![
        Just(0.0),
        Just(-1.0),
        Just(12.0),
        Just(0.3),
        Just(5e8),
        Just(1e-300),
        Just(1e300),
        Just(f64::NAN),
        Just(f64::INFINITY),
        Just(f64::NEG_INFINITY),
        -1e3..1e3f64,
    ]
}

fn step_size() -> impl Strategy<Value = f64> {
    prop_oneof![
        Just(1e-3),
        Just(0.0),
        Just(-1e-3),
        Just(1e-12),
        Just(1e3),
        Just(1e305),
        Just(f64::MAX),
        Just(f64::NAN),
        Just(f64::INFINITY),
        1e-6..1e-1f64,
    ]
}

fn which() -> impl Strategy<Value = Which> {
    prop_oneof![
        4 => (0usize..4).prop_map(Which::Own),
        1 => Just(Which::Freed),
        1 => Just(Which::Sibling),
        1 => Just(Which::OtherInterface),
        1 => Just(Which::OtherLibrary),
        1 => Just(Which::Null),
    ]
}

fn bytes() -> impl Strategy<Value = Bytes> {
    prop_oneof![
        4 => (0usize..4).prop_map(Bytes::Own),
        1 => Just(Bytes::Sibling),
        1 => Just(Bytes::OtherInterface),
        1 => Just(Bytes::OtherLibrary),
        1 => Just(Bytes::Corrupt),
    ]
}

fn op() -> impl Strategy<Value = Op> {
    let vrs = prop::collection::vec(0u32..34, 0..4);
    prop_oneof![
        1 => (any::<bool>(), any::<bool>()).prop_map(|(g, n)| Op::Instantiate { good_guid: g, good_name: n }),
        2 => (prop_oneof![Just(0.0), Just(f64::NAN), -1.0..1.0f64],
              prop_oneof![Just(None), Just(Some(0.05)), Just(Some(5.0)), Just(Some(-3.0))])
            .prop_map(|(start, stop)| Op::Setup { start, stop }),
        2 => Just(Op::Enter),
        2 => Just(Op::Exit),
        1 => Just(Op::Terminate),
        1 => Just(Op::Reset),
        4 => (vrs.clone(), prop::collection::vec(value(), 4), any::<bool>())
            .prop_map(|(vrs, values, null)| Op::SetReal { null: null && values[0] > 100.0, vrs, values }),
        2 => (vrs.clone(), prop::collection::vec(-2i32..20, 4)).prop_map(|(vrs, values)| Op::SetInteger { vrs, values }),
        3 => (vrs, any::<bool>()).prop_map(|(vrs, null)| Op::GetReal { vrs, null }),
        5 => (prop_oneof![Just(0.0), Just(0.0), Just(1e-3), Just(f64::NAN), Just(1e-15)], step_size())
            .prop_map(|(t_offset, h)| Op::DoStep { t_offset, h }),
        1 => (any::<bool>(), prop::sample::subsequence(vec!["logAll", "logStatusError", "bogus%s"], 0..3))
            .prop_map(|(on, categories)| Op::DebugLogging { on, categories }),
        1 => Just(Op::LastSuccessfulTime),
        1 => Just(Op::EnterEventMode),
        1 => Just(Op::NewDiscreteStates),
        2 => Just(Op::EnterContinuousTime),
        1 => Just(Op::CompletedIntegratorStep),
        2 => prop_oneof![Just(0.0), Just(1e-3), Just(10.0), Just(f64::NAN)].prop_map(|t_offset| Op::SetTime { t_offset }),
        2 => value().prop_map(|value| Op::SetStates { value }),
        2 => Just(Op::GetDerivatives),
        3 => any::<bool>().prop_map(|reuse| Op::GetState { reuse }),
        3 => which().prop_map(Op::SetState),
        2 => which().prop_map(Op::FreeState),
        2 => which().prop_map(Op::Serialize),
        2 => (bytes(), any::<bool>()).prop_map(|(bytes, garbage_out)| Op::Deserialize { bytes, garbage_out }),
        1 => Just(Op::Free),
    ]
}

/// Which calls the standard allows in each state (FMI 2.0, sections 3.2.3 and 4.2.4, as the
/// Reference FMUs mask them); a function of the other interface never.
fn allowed(st: St, op: &Op, me: bool) -> bool {
    use St::*;
    match op {
        Op::Instantiate { .. } => st == None,
        Op::Setup { .. } | Op::Enter => st == Instantiated,
        Op::Exit => st == Init,
        Op::Terminate => matches!(st, StepComplete | EventMode | ContinuousTime),
        Op::Reset | Op::DebugLogging { .. } => st != None,
        Op::GetState { .. }
        | Op::SetState(_)
        | Op::FreeState(_)
        | Op::Serialize(_)
        | Op::Deserialize { .. } => st != None,
        // FMI 2.0 section 3.2.3: in Continuous-Time Mode fmi2SetReal (of continuous inputs)
        // alone; fmi2SetInteger, fmi2SetBoolean and fmi2SetString only at events.
        Op::SetReal { .. } => {
            matches!(
                st,
                Instantiated | Init | StepComplete | EventMode | ContinuousTime
            )
        }
        Op::SetInteger { .. } => matches!(st, Instantiated | Init | StepComplete | EventMode),
        Op::GetReal { .. } => matches!(
            st,
            Init | StepComplete | EventMode | ContinuousTime | Terminated | Error
        ),
        Op::DoStep { .. } => !me && st == StepComplete,
        Op::LastSuccessfulTime => !me && matches!(st, StepComplete | Terminated),
        Op::EnterEventMode | Op::SetTime { .. } => me && matches!(st, EventMode | ContinuousTime),
        Op::NewDiscreteStates | Op::EnterContinuousTime => me && st == EventMode,
        Op::CompletedIntegratorStep | Op::SetStates { .. } => me && st == ContinuousTime,
        Op::GetDerivatives => me && matches!(st, EventMode | ContinuousTime | Terminated | Error),
        Op::Free => true,
    }
}

/// What the test knows of an FMU state: where it is, and the instance it describes.
#[derive(Clone, Copy, Debug)]
struct Saved {
    st: St,
    time: f64,
    /// stopTime and the startTime it was set with.
    stop: Option<(f64, f64)>,
}

/// States and blobs from other instances, made once per sequence.
struct Others {
    sibling: (fmi2Component, fmi2FMUstate, Vec<u8>),
    other_interface: (fmi2Component, fmi2FMUstate, Vec<u8>),
    other_library: (fmi2Component, fmi2FMUstate, Vec<u8>),
}

/// An initialised instance of `fmu` of the given interface, with one state and its blob.
fn donor(fmu: &Fmu, name: &str, me: bool) -> (fmi2Component, fmi2FMUstate, Vec<u8>) {
    let c = if me {
        fmu.instantiate_me(name)
    } else {
        fmu.instantiate(name)
    };
    fmu.initialize(c);
    let s = fmu.new_state(c);
    let blob = fmu.serialize(c, s).unwrap();
    (c, s, blob)
}

static CALLS: AtomicUsize = AtomicUsize::new(0);
static NAMES: AtomicUsize = AtomicUsize::new(0);

/// Runs one sequence, checking every return against the state machine. Returns an error
/// text for proptest to shrink on.
fn run_sequence(fmu: &Fmu, other_model: &Fmu, me: bool, ops: &[Op]) -> Result<(), TestCaseError> {
    let guid = info(fmu.id).guid;
    let n_states = fmu.id.order();
    let name = format!(
        "fuzz-{}-{}-{}",
        fmu.id.name(),
        if me { "me" } else { "cs" },
        NAMES.fetch_add(1, Ordering::Relaxed)
    );
    let others = Others {
        sibling: donor(fmu, &format!("{name}-sibling"), me),
        other_interface: donor(fmu, &format!("{name}-interface"), !me),
        other_library: donor(other_model, &format!("{name}-library"), me),
    };
    // The sibling's and deserialised sibling blobs' state: just initialised, at t = 0.
    let sibling_saved = Saved {
        st: if me { St::EventMode } else { St::StepComplete },
        time: 0.0,
        stop: None,
    };
    let mut c: fmi2Component = if me {
        fmu.instantiate_me(&name)
    } else {
        fmu.instantiate(&name)
    };
    let mut st = St::Instantiated;
    let mut time = 0.0;
    let mut stop: Option<(f64, f64)> = None;
    let mut own: Vec<(fmi2FMUstate, Saved)> = Vec::new();
    let mut freed: Option<fmi2FMUstate> = None;
    let mut blobs: Vec<(Vec<u8>, Saved)> = Vec::new();
    // A state argument, and what setting it would make of the instance (None: refused).
    let pick =
        |which: Which, own: &[(fmi2FMUstate, Saved)], freed: Option<fmi2FMUstate>| match which {
            Which::Own(k) if !own.is_empty() => {
                let (s, saved) = own[k % own.len()];
                (s, Some(saved))
            }
            Which::Own(_) | Which::Null => (std::ptr::null_mut(), None),
            Which::Freed => (freed.unwrap_or(std::ptr::null_mut()), None),
            Which::Sibling => (others.sibling.1, Some(sibling_saved)),
            Which::OtherInterface => (others.other_interface.1, None),
            Which::OtherLibrary => (others.other_library.1, None),
        };
    for op in ops {
        if let Op::Instantiate {
            good_guid,
            good_name,
        } = op
        {
            if st != St::None {
                continue; // a second instance is not this test's subject
            }
            CALLS.fetch_add(1, Ordering::Relaxed);
            let g = if *good_guid { guid.as_str() } else { "{wrong}" };
            let n = if *good_name { name.as_str() } else { "  " };
            let interface = if me {
                fmi2Type_fmi2ModelExchange
            } else {
                fmi2Type_fmi2CoSimulation
            };
            c = fmu.instantiate_with(Some(n), interface, g, Some(&callbacks()));
            prop_assert_eq!(c.is_null(), !(*good_guid && *good_name));
            if !c.is_null() {
                // The states of the freed instance went with it; the blobs are bytes.
                (st, time, stop, freed) = (St::Instantiated, 0.0, None, None);
                own.clear();
            }
            continue;
        }
        if st == St::None {
            continue; // nothing to call on (NULL components are tested in c_abi.rs)
        }
        let logged_before = message_count(&name);
        let legal = allowed(st, op, me);
        CALLS.fetch_add(1, Ordering::Relaxed);
        // What a legal call should answer, where the test knows it exactly (None: any of
        // OK, Warning, Error or, for evaluations in Model Exchange, Discard).
        let mut expected: Option<fmi2Status> = None;
        let mut after = st;
        let status: fmi2Status = match op {
            Op::Setup { start, stop: s } => {
                let status = fmu.setup_with(c, *start, *s);
                if status == OK {
                    time = *start;
                    stop = s.map(|s| (s, *start));
                }
                if legal {
                    let valid = start.is_finite() && s.is_none_or(|s| s >= *start);
                    expected = Some(if valid { OK } else { ERROR });
                }
                status
            }
            Op::Enter => {
                after = St::Init;
                expected = Some(OK);
                fmu.one("fmi2EnterInitializationMode", c)
            }
            Op::Exit => {
                after = if me { St::EventMode } else { St::StepComplete };
                fmu.one("fmi2ExitInitializationMode", c)
            }
            Op::Terminate => {
                after = St::Terminated;
                expected = Some(OK);
                fmu.one("fmi2Terminate", c)
            }
            Op::Reset => {
                let s = fmu.one("fmi2Reset", c);
                if s == OK {
                    (time, stop, after) = (0.0, None, St::Instantiated);
                }
                expected = Some(OK);
                s
            }
            Op::SetReal { vrs, values, null } => {
                if *null {
                    // SAFETY: NULL arrays with n > 0 must be refused, not read.
                    unsafe {
                        fmu.sym::<Set>("fmi2SetReal")(
                            c,
                            std::ptr::null(),
                            vrs.len().max(1),
                            std::ptr::null(),
                        )
                    }
                } else {
                    fmu.set(c, vrs, &values[..vrs.len()])
                }
            }
            Op::SetInteger { vrs, values } => fmu.set_int(c, vrs, &values[..vrs.len()]),
            Op::GetReal { vrs, null } => {
                if *null {
                    // SAFETY: as above.
                    unsafe {
                        fmu.sym::<Get>("fmi2GetReal")(
                            c,
                            std::ptr::null(),
                            vrs.len().max(1),
                            std::ptr::null_mut(),
                        )
                    }
                } else {
                    let (s, v) = fmu.get(c, vrs);
                    if s == OK {
                        for (vr, x) in vrs.iter().zip(&v) {
                            prop_assert!(
                                (*vr as usize) < info(fmu.id).variables.len(),
                                "unknown vr {} read",
                                vr
                            );
                            prop_assert!(x.is_finite(), "vr {} = {} with fmi2OK", vr, x);
                        }
                    }
                    s
                }
            }
            Op::DoStep { t_offset, h } => {
                let s = fmu.step(c, time + t_offset, *h);
                if s == OK {
                    prop_assert!(
                        stop.is_none_or(
                            |(stop, _)| time + t_offset + h <= stop + 1e-12 * stop.abs() + 1e-9 * h
                        ),
                        "a step past stopTime {:?} was taken",
                        stop
                    );
                    time = time + t_offset + h;
                }
                s
            }
            Op::DebugLogging { on, categories } => {
                let f: unsafe extern "C" fn(
                    fmi2Component,
                    i32,
                    usize,
                    *const fmi2String,
                ) -> fmi2Status = fmu.sym("fmi2SetDebugLogging");
                let c_strings: Vec<std::ffi::CString> = categories
                    .iter()
                    .map(|s| std::ffi::CString::new(*s).unwrap())
                    .collect();
                let ptrs: Vec<fmi2String> = c_strings.iter().map(|s| s.as_ptr()).collect();
                // SAFETY: valid strings for the call's duration.
                unsafe { f(c, i32::from(*on), ptrs.len(), ptrs.as_ptr()) }
            }
            Op::LastSuccessfulTime => {
                let f: unsafe extern "C" fn(fmi2Component, fmi2StatusKind, *mut f64) -> fmi2Status =
                    fmu.sym("fmi2GetRealStatus");
                let mut t = f64::NAN;
                // SAFETY: a valid pointer.
                let s = unsafe { f(c, fmi2StatusKind_fmi2LastSuccessfulTime, &mut t) };
                if s == OK {
                    prop_assert_eq!(t.to_bits(), time.to_bits(), "FMU time");
                }
                expected = Some(OK);
                s
            }
            Op::EnterEventMode => {
                after = St::EventMode;
                expected = Some(OK);
                fmu.one("fmi2EnterEventMode", c)
            }
            Op::NewDiscreteStates => {
                let nds: unsafe extern "C" fn(fmi2Component, *mut fmi2EventInfo) -> fmi2Status =
                    fmu.sym("fmi2NewDiscreteStates");
                let mut event = fmi2EventInfo::default();
                expected = Some(OK);
                // SAFETY: a valid pointer.
                unsafe { nds(c, &mut event) }
            }
            Op::EnterContinuousTime => {
                after = St::ContinuousTime;
                expected = Some(OK);
                fmu.one("fmi2EnterContinuousTimeMode", c)
            }
            Op::CompletedIntegratorStep => {
                let f: unsafe extern "C" fn(fmi2Component, i32, *mut i32, *mut i32) -> fmi2Status =
                    fmu.sym("fmi2CompletedIntegratorStep");
                let (mut event, mut terminate) = (1, 1);
                expected = Some(OK);
                // SAFETY: valid pointers.
                let s = unsafe { f(c, 1, &mut event, &mut terminate) };
                if s == OK {
                    prop_assert_eq!((event, terminate), (0, 0));
                }
                s
            }
            Op::SetTime { t_offset } => {
                let t = time + t_offset;
                let s = fmu.set_time(c, t);
                if s == OK {
                    time = t;
                }
                if legal {
                    // Past stopTime by more than the integrator's margin, 5 % of the
                    // experiment, is refused (rounding at the limit is left open).
                    let limit =
                        stop.map_or(f64::INFINITY, |(stop, start)| stop + 0.05 * (stop - start));
                    let near = (t - limit).abs() <= 1e-9 * limit.abs().max(1.0);
                    if !t.is_finite() || t > limit && !near {
                        expected = Some(ERROR);
                    } else if !near {
                        expected = Some(OK);
                    }
                }
                s
            }
            Op::SetStates { value } => {
                if legal {
                    expected = Some(if value.is_finite() { OK } else { ERROR });
                }
                fmu.set_states(c, &vec![*value; n_states])
            }
            Op::GetDerivatives => {
                let (s, dx) = fmu.derivatives(c);
                if s == OK {
                    prop_assert!(dx.iter().all(|v| v.is_finite()), "{:?} with fmi2OK", dx);
                }
                s
            }
            Op::GetState { reuse } => {
                let mut s: fmi2FMUstate = match (reuse, own.last()) {
                    (true, Some((s, _))) => *s,
                    _ => std::ptr::null_mut(),
                };
                let reused = !s.is_null();
                let status = fmu.get_state(c, &mut s);
                expected = Some(OK);
                if status == OK {
                    let saved = Saved { st, time, stop };
                    if reused {
                        prop_assert_eq!(s, own.last().unwrap().0, "a reused state moved");
                        own.last_mut().unwrap().1 = saved;
                    } else {
                        own.push((s, saved));
                        if freed == Some(s) {
                            freed = None; // the freed state's memory serves again
                        }
                    }
                }
                status
            }
            Op::SetState(which) => {
                let (s, saved) = pick(*which, &own, freed);
                let status = fmu.set_state(c, s);
                match saved {
                    Some(saved) => {
                        expected = Some(OK);
                        if status == OK {
                            (after, time, stop) = (saved.st, saved.time, saved.stop);
                        }
                    }
                    None => expected = Some(ERROR),
                }
                status
            }
            Op::FreeState(which) => {
                let (s, _) = pick(*which, &own, freed);
                let mine = own.iter().position(|(o, _)| *o == s);
                let mut arg = s;
                let status = fmu.free_state(c, &mut arg);
                // Only one's own live states are freed; a NULL *FMUstate is no state.
                expected = Some(if mine.is_some() || s.is_null() {
                    OK
                } else {
                    ERROR
                });
                if status == OK {
                    prop_assert!(arg.is_null());
                    if let Some(k) = mine {
                        own.remove(k);
                        freed = Some(s);
                    }
                }
                status
            }
            Op::Serialize(which) => {
                let (s, saved) = pick(*which, &own, freed);
                let result = fmu.serialize(c, s);
                // Any live state of this library serialises, the other interface's too.
                let live = saved.is_some() || matches!(which, Which::OtherInterface);
                expected = Some(if live { OK } else { ERROR });
                match result {
                    Ok(bytes) => {
                        if let Some(saved) = saved {
                            blobs.push((bytes, saved));
                        }
                        OK
                    }
                    Err(status) => status,
                }
            }
            Op::Deserialize { bytes, garbage_out } => {
                let (blob, saved): (Vec<u8>, Option<Saved>) = match bytes {
                    Bytes::Own(k) if !blobs.is_empty() => {
                        let (b, saved) = &blobs[k % blobs.len()];
                        (b.clone(), Some(*saved))
                    }
                    Bytes::Own(_) | Bytes::Sibling => {
                        (others.sibling.2.clone(), Some(sibling_saved))
                    }
                    Bytes::OtherInterface => (others.other_interface.2.clone(), None),
                    Bytes::OtherLibrary => (others.other_library.2.clone(), None),
                    Bytes::Corrupt => {
                        let mut b = others.sibling.2.clone();
                        let middle = b.len() / 2;
                        b[middle] ^= 0x40;
                        (b, None)
                    }
                };
                // An output argument: what it holds on entry must not matter.
                let mut out: fmi2FMUstate = if *garbage_out {
                    0x8 as fmi2FMUstate
                } else {
                    std::ptr::null_mut()
                };
                let status = fmu.deserialize(c, &blob, &mut out);
                expected = Some(if saved.is_some() { OK } else { ERROR });
                if status == OK {
                    prop_assert!(!out.is_null());
                    prop_assert!(
                        own.iter().all(|(o, _)| *o != out),
                        "a live state was reused"
                    );
                    own.push((out, saved.unwrap()));
                    if freed == Some(out) {
                        freed = None;
                    }
                }
                status
            }
            Op::Instantiate { .. } => unreachable!("handled above"),
            Op::Free => {
                fmu.free(c);
                c = std::ptr::null_mut();
                st = St::None;
                continue;
            }
        };
        prop_assert!(status <= 4, "invalid status {}", status);
        prop_assert!(status != fmi2Status_fmi2Fatal, "{:?} was fatal", op);
        if !legal {
            prop_assert_eq!(status, ERROR, "{:?} in {:?} must fail", op, st);
            prop_assert!(
                messages(&name)
                    .iter()
                    .skip(logged_before)
                    .any(|m| m.contains("illegal call in state")),
                "{:?}",
                op
            );
        } else if let Some(e) = expected {
            prop_assert_eq!(
                status,
                e,
                "{:?} in {:?}: {:?}",
                op,
                st,
                messages(&name).last()
            );
        }
        if status == fmi2Status_fmi2Discard {
            prop_assert!(me, "{:?}: Discard in Co-Simulation", op);
            prop_assert!(
                message_count(&name) > logged_before,
                "{:?}: a discard without a message",
                op
            );
            continue; // the instance is unchanged
        }
        if status == ERROR {
            prop_assert!(
                message_count(&name) > logged_before,
                "{:?}: an error without a message",
                op
            );
            st = St::Error;
            continue;
        }
        st = after;
    }
    // After fmi2Reset, a clean run equals a fresh instance's, bit for bit.
    if c.is_null() {
        c = if me {
            fmu.instantiate_me(&name)
        } else {
            fmu.instantiate(&name)
        };
    } else {
        prop_assert_eq!(fmu.one("fmi2Reset", c), OK);
    }
    let fresh_name = format!("{name}-fresh");
    let fresh = if me {
        fmu.instantiate_me(&fresh_name)
    } else {
        fmu.instantiate(&fresh_name)
    };
    prop_assert_eq!(clean_run(fmu, c, me), clean_run(fmu, fresh, me));
    fmu.free(fresh);
    fmu.free(c);
    for (donor_fmu, (dc, _, _)) in [
        (fmu, others.sibling),
        (fmu, others.other_interface),
        (other_model, others.other_library),
    ] {
        donor_fmu.free(dc);
    }
    for n in [
        name.clone(),
        fresh_name,
        format!("{name}-sibling"),
        format!("{name}-interface"),
        format!("{name}-library"),
    ] {
        forget(&n);
    }
    Ok(())
}

/// A short run from the start: F_c of 50 steps in Co-Simulation; in Model Exchange, the
/// derivatives at a few states and inputs.
fn clean_run(fmu: &Fmu, c: fmi2Component, me: bool) -> Vec<f64> {
    fmu.initialize(c);
    if !me {
        return fmu.run(c, 50);
    }
    assert_eq!(fmu.one("fmi2EnterContinuousTimeMode", c), OK);
    (0..5)
        .flat_map(|k| {
            let x: Vec<f64> = (0..fmu.id.order()).map(|j| 1e-4 * (k + j) as f64).collect();
            assert_eq!(fmu.set_states(c, &x), OK);
            assert_eq!(fmu.set(c, &[vr("V_m")], &[k as f64]), OK);
            fmu.derivatives(c).1
        })
        .collect()
}

#[test]
fn random_call_sequences_follow_the_state_machines() {
    let target: usize = std::env::var("EWB_FUZZ_CALLS")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(0);
    let fmus: Vec<Fmu> = ModelId::ALL.into_iter().map(Fmu::load).collect();
    loop {
        for (k, fmu) in fmus.iter().enumerate() {
            let other_model = &fmus[(k + 1) % fmus.len()];
            for me in [false, true] {
                let mut runner = TestRunner::new(Config {
                    cases: 24,
                    failure_persistence: None,
                    ..Config::default()
                });
                runner
                    .run(&prop::collection::vec(op(), 1..60), |ops| {
                        run_sequence(fmu, other_model, me, &ops)
                    })
                    .unwrap_or_else(|e| {
                        panic!("{} ({}): {e}", fmu.id, if me { "ME" } else { "CS" })
                    });
            }
        }
        if CALLS.load(Ordering::Relaxed) >= target {
            break;
        }
    }
    println!(
        "fuzz: {} FMI calls tried on 7 FMUs in both interfaces, 0 crashes",
        CALLS.load(Ordering::Relaxed)
    );
}
