//! Call-sequence fuzzing of the raw C ABI: random sequences of FMI calls with random arguments,
//! checked against the FMI 2.0 Co-Simulation state machine as the standard tabulates it
//! (coded here independently of `src/fmi/instance.rs`).
//!
//! The default run tries 7 models x 48 sequences of up to 60 calls. The long mode,
//! `EWB_FUZZ_CALLS=1000000 cargo test --release --test fuzz -- --nocapture`, tries at least
//! that many calls and prints the count.
mod common;

use common::ffi::*;
use ewb::ModelId;
use ewb::brake_fmu::info;
use ewb::fmi::sys::*;
use proptest::prelude::*;
use proptest::test_runner::{Config, TestRunner};
use std::sync::atomic::{AtomicUsize, Ordering};

/// The states of the standard's table that a sequence can reach.
#[derive(Clone, Copy, Debug, PartialEq)]
enum St {
    None,
    Instantiated,
    Init,
    StepComplete,
    Terminated,
    Error,
}

#[derive(Clone, Debug)]
enum Op {
    Instantiate {
        good_guid: bool,
        good_name: bool,
    },
    Setup {
        start: f64,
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
    GetFmuState,
    LastSuccessfulTime,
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
        Just(f64::NAN),
        Just(f64::INFINITY),
        1e-6..1e-1f64,
    ]
}

fn op() -> impl Strategy<Value = Op> {
    let vrs = prop::collection::vec(0u32..30, 0..4);
    prop_oneof![
        1 => (any::<bool>(), any::<bool>()).prop_map(|(g, n)| Op::Instantiate { good_guid: g, good_name: n }),
        2 => prop_oneof![Just(0.0), Just(f64::NAN), -1.0..1.0f64].prop_map(|start| Op::Setup { start }),
        2 => Just(Op::Enter),
        2 => Just(Op::Exit),
        1 => Just(Op::Terminate),
        1 => Just(Op::Reset),
        4 => (vrs.clone(), prop::collection::vec(value(), 4), any::<bool>())
            .prop_map(|(vrs, values, null)| Op::SetReal { null: null && values[0] > 100.0, vrs, values }),
        2 => (vrs.clone(), prop::collection::vec(-2i32..20, 4)).prop_map(|(vrs, values)| Op::SetInteger { vrs, values }),
        3 => (vrs, any::<bool>()).prop_map(|(vrs, null)| Op::GetReal { vrs, null }),
        6 => (prop_oneof![Just(0.0), Just(0.0), Just(1e-3), Just(f64::NAN), Just(1e-15)], step_size())
            .prop_map(|(t_offset, h)| Op::DoStep { t_offset, h }),
        1 => (any::<bool>(), prop::sample::subsequence(vec!["logAll", "logStatusError", "bogus%s"], 0..3))
            .prop_map(|(on, categories)| Op::DebugLogging { on, categories }),
        1 => Just(Op::GetFmuState),
        1 => Just(Op::LastSuccessfulTime),
        1 => Just(Op::Free),
    ]
}

static CALLS: AtomicUsize = AtomicUsize::new(0);
static NAMES: AtomicUsize = AtomicUsize::new(0);

/// Runs one sequence, checking every return against the state machine. Returns an error
/// text for proptest to shrink on.
fn run_sequence(fmu: &Fmu, ops: &[Op]) -> Result<(), TestCaseError> {
    let guid = info(fmu.id).guid;
    let name = format!(
        "fuzz-{}-{}",
        fmu.id.name(),
        NAMES.fetch_add(1, Ordering::Relaxed)
    );
    // Most sequences should reach deep states: each starts with a good instance.
    let mut c: fmi2Component = fmu.instantiate(&name);
    let mut st = St::Instantiated;
    let mut time = 0.0;
    for op in ops {
        let logged_before = message_count(&name);
        // Which calls the standard allows in each state (FMI 2.0, section 4.2.4).
        let allowed = |st: St, op: &Op| -> bool {
            use St::*;
            match op {
                Op::Instantiate { .. } => st == None,
                Op::Setup { .. } => st == Instantiated,
                Op::Enter => st == Instantiated,
                Op::Exit => st == Init,
                Op::Terminate => st == StepComplete,
                Op::Reset | Op::Free | Op::DebugLogging { .. } | Op::GetFmuState => st != None,
                Op::SetReal { .. } | Op::SetInteger { .. } => {
                    matches!(st, Instantiated | Init | StepComplete)
                }
                Op::GetReal { .. } => matches!(st, Init | StepComplete | Terminated | Error),
                Op::DoStep { .. } => st == StepComplete,
                Op::LastSuccessfulTime => matches!(st, StepComplete | Terminated),
            }
        };
        if st == St::None && !matches!(op, Op::Instantiate { .. }) {
            continue; // nothing to call on (NULL components are tested in c_abi.rs)
        }
        CALLS.fetch_add(1, Ordering::Relaxed);
        let status: fmi2Status = match op {
            Op::Instantiate {
                good_guid,
                good_name,
            } => {
                if st != St::None {
                    continue; // a second instance is not this test's subject
                }
                let g = if *good_guid {
                    guid.clone()
                } else {
                    "{wrong}".to_string()
                };
                let n = if *good_name {
                    Some(name.as_str())
                } else {
                    Some("")
                };
                c = fmu.instantiate_with(n, fmi2Type_fmi2CoSimulation, &g, Some(&callbacks()));
                prop_assert_eq!(c.is_null(), !(*good_guid && *good_name));
                if !c.is_null() {
                    st = St::Instantiated;
                    time = 0.0;
                }
                continue;
            }
            Op::Setup { start } => {
                let f: unsafe extern "C" fn(fmi2Component, i32, f64, f64, i32, f64) -> fmi2Status =
                    fmu.sym("fmi2SetupExperiment");
                // SAFETY: a live component.
                let s = unsafe { f(c, 0, 0.0, *start, 0, 0.0) };
                if s == OK {
                    time = *start;
                }
                s
            }
            Op::Enter => fmu.one("fmi2EnterInitializationMode", c),
            Op::Exit => fmu.one("fmi2ExitInitializationMode", c),
            Op::Terminate => fmu.one("fmi2Terminate", c),
            Op::Reset => {
                let s = fmu.one("fmi2Reset", c);
                if s == OK {
                    time = 0.0;
                }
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
                            prop_assert!(x.is_finite(), "vr {} = {}", vr, x);
                        }
                    }
                    s
                }
            }
            Op::DoStep { t_offset, h } => {
                let s = fmu.step(c, time + t_offset, *h);
                if s == OK {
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
            Op::GetFmuState => {
                // Get, set back and free: a round trip that must leave everything as it was.
                let get: unsafe extern "C" fn(fmi2Component, *mut fmi2FMUstate) -> fmi2Status =
                    fmu.sym("fmi2GetFMUstate");
                let set: unsafe extern "C" fn(fmi2Component, fmi2FMUstate) -> fmi2Status =
                    fmu.sym("fmi2SetFMUstate");
                let free: unsafe extern "C" fn(fmi2Component, *mut fmi2FMUstate) -> fmi2Status =
                    fmu.sym("fmi2FreeFMUstate");
                let mut state: fmi2FMUstate = std::ptr::null_mut();
                // SAFETY: valid pointers; the state is freed here.
                unsafe {
                    let s = get(c, &mut state);
                    if s == OK {
                        prop_assert_eq!(set(c, state), OK);
                        prop_assert_eq!(free(c, &mut state), OK);
                        prop_assert!(state.is_null());
                    }
                    s
                }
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
                s
            }
            Op::Free => {
                fmu.free(c);
                c = std::ptr::null_mut();
                st = St::None;
                continue;
            }
        };
        prop_assert!(status <= 4, "invalid status {}", status);
        prop_assert!(status != fmi2Status_fmi2Fatal, "{:?} was fatal", op);
        let legal = allowed(st, op);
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
        st = match (op, st) {
            (Op::Enter, _) => St::Init,
            (Op::Exit, _) => St::StepComplete,
            (Op::Terminate, _) => St::Terminated,
            (Op::Reset, _) => St::Instantiated,
            (_, s) => s,
        };
    }
    // After fmi2Reset, a clean run equals a fresh instance's, bit for bit.
    if c.is_null() {
        c = fmu.instantiate(&name);
    } else {
        prop_assert_eq!(fmu.one("fmi2Reset", c), OK);
    }
    fmu.initialize(c);
    let after_reset = fmu.run(c, 50);
    fmu.free(c);
    let fresh = fmu.instantiate(&format!("{name}-fresh"));
    fmu.initialize(fresh);
    prop_assert_eq!(after_reset, fmu.run(fresh, 50));
    fmu.free(fresh);
    forget(&name);
    forget(&format!("{name}-fresh"));
    Ok(())
}

#[test]
fn random_call_sequences_follow_the_state_machine() {
    let target: usize = std::env::var("EWB_FUZZ_CALLS")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(0);
    let fmus: Vec<Fmu> = ModelId::ALL.into_iter().map(Fmu::load).collect();
    loop {
        for fmu in &fmus {
            let mut runner = TestRunner::new(Config {
                cases: 48,
                failure_persistence: None,
                ..Config::default()
            });
            runner
                .run(&prop::collection::vec(op(), 1..60), |ops| {
                    run_sequence(fmu, &ops)
                })
                .unwrap_or_else(|e| panic!("{}: {e}", fmu.id));
        }
        if CALLS.load(Ordering::Relaxed) >= target {
            break;
        }
    }
    println!(
        "fuzz: {} FMI calls tried on 7 FMUs, 0 crashes",
        CALLS.load(Ordering::Relaxed)
    );
}
