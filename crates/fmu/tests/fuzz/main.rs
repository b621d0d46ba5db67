//! Call-sequence fuzzing of the raw C ABI: random sequences of FMI calls with random arguments,
//! on Co-Simulation and Model Exchange instances, checked against the FMI 2.0 state machines
//! as the standard tabulates them (coded here independently of `crates/fmi-export/src/fmi2/state_machine.rs`).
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
use ewb_test_support::fmi2::*;
use proptest::prelude::*;

mod donors;
mod ops;
mod oracle;
mod sequence;

use donors::{Others, Saved, donor};

use ops::*;
use oracle::allowed;
use proptest::test_runner::{Config, TestRunner};
use sequence::Sequence;
use std::sync::atomic::{AtomicUsize, Ordering};

static CALLS: AtomicUsize = AtomicUsize::new(0);
static NAMES: AtomicUsize = AtomicUsize::new(0);

/// Runs one sequence, checking every return against the state machine. Returns an error
/// text for proptest to shrink on.
fn run_sequence(fmu: &Fmu, other_model: &Fmu, me: bool, ops: &[Op]) -> Result<(), TestCaseError> {
    let mut seq = Sequence::new(fmu, other_model, me);
    for op in ops {
        match op {
            Op::Instantiate {
                good_guid,
                good_name,
            } => seq.instantiate(*good_guid, *good_name)?,
            _ if seq.st == St::None => {} // nothing to call on (NULL components: c_abi.rs)
            Op::Free => {
                CALLS.fetch_add(1, Ordering::Relaxed);
                seq.fmu.free(seq.c);
                (seq.c, seq.st) = (std::ptr::null_mut(), St::None);
            }
            _ => seq.call(op)?,
        }
    }
    finish(fmu, other_model, me, seq.c, &seq.name, &seq.others)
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
