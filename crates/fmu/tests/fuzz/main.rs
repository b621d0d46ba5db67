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

mod donors;
mod ops;
mod oracle;

use donors::{Others, Saved, donor};

use ops::*;
use oracle::allowed;
use proptest::test_runner::{Config, TestRunner};
use std::sync::atomic::{AtomicUsize, Ordering};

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
        st = match check_answer(&name, op, st, me, legal, expected, status, logged_before)? {
            Some(error_or_same) => error_or_same,
            None => after,
        };
    }
    finish(fmu, other_model, me, c, &name, &others)
}

/// Checks a call's answer against the oracle: an illegal call fails with a message, a legal
/// one answers what is known of it, a Discard (Model Exchange only) or an error is logged.
/// Returns the state the instance is then in if the answer decides it (unchanged after a
/// Discard, Error after an error); `None`: the call's own next state.
#[allow(clippy::too_many_arguments)]
fn check_answer(
    name: &str,
    op: &Op,
    st: St,
    me: bool,
    legal: bool,
    expected: Option<fmi2Status>,
    status: fmi2Status,
    logged_before: usize,
) -> Result<Option<St>, TestCaseError> {
    prop_assert!(status <= 4, "invalid status {}", status);
    prop_assert!(status != fmi2Status_fmi2Fatal, "{:?} was fatal", op);
    if !legal {
        prop_assert_eq!(status, ERROR, "{:?} in {:?} must fail", op, st);
        prop_assert!(
            messages(name)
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
            messages(name).last()
        );
    }
    if status == fmi2Status_fmi2Discard {
        prop_assert!(me, "{:?}: Discard in Co-Simulation", op);
        prop_assert!(
            message_count(name) > logged_before,
            "{:?}: a discard without a message",
            op
        );
        return Ok(Some(st)); // the instance is unchanged
    }
    if status == ERROR {
        prop_assert!(
            message_count(name) > logged_before,
            "{:?}: an error without a message",
            op
        );
        return Ok(Some(St::Error));
    }
    Ok(None)
}

/// The end of a sequence: after fmi2Reset (or in a new instance, if the sequence freed its
/// own) a clean run equals a fresh instance's, bit for bit; then everything is freed.
fn finish(
    fmu: &Fmu,
    other_model: &Fmu,
    me: bool,
    mut c: fmi2Component,
    name: &str,
    others: &Others,
) -> Result<(), TestCaseError> {
    // After fmi2Reset, a clean run equals a fresh instance's, bit for bit.
    if c.is_null() {
        c = if me {
            fmu.instantiate_me(name)
        } else {
            fmu.instantiate(name)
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
        (fmu, &others.sibling),
        (fmu, &others.other_interface),
        (other_model, &others.other_library),
    ] {
        donor_fmu.free(*dc);
    }
    for n in [
        name.to_string(),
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
