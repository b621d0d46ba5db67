//! Long runs through the raw C ABI: time without drift, a flat heap, finite outputs.
//! `EWB_LONG=1` runs 1e7 steps of 1 ms per model (default 1e5). The heap is measured for the
//! whole process, so this file holds one test only (cargo runs test files one at a time).

use ewb::ModelId;
use ewb::fmi::sys::*;
use ewb_test_support::fmi2::*;
use ewb_test_support::heap::heap_in_use;

type StepFn = DoStep;
type GetFn = Get;
type SetFn = Set;
type StatusFn = RealStatus;

#[test]
fn long_runs_keep_time_memory_and_outputs_in_order() {
    let steps: u64 = if std::env::var_os("EWB_LONG").is_some() {
        10_000_000
    } else {
        100_000
    };
    let h = 1e-3;
    for id in ModelId::ALL {
        let fmu = Fmu::load(id);
        let (step, get, set, status): (StepFn, GetFn, SetFn, StatusFn) = (
            fmu.sym("fmi2DoStep"),
            fmu.sym("fmi2GetReal"),
            fmu.sym("fmi2SetReal"),
            fmu.sym("fmi2GetRealStatus"),
        );
        let c = fmu.instantiate(&format!("long-{id}"));
        fmu.initialize(c);
        // Warm up (the step caches of both contact modes fill at the first lift-off and
        // re-contact, with the odd step sizes a switch cuts), then measure the heap.
        let run = |from: u64, to: u64| {
            for n in from..to {
                // The master's clock, as fmpy keeps it: t_n = start + n h.
                let t = n as f64 * h;
                let u = if (n / 5000) % 2 == 0 { 12.0 } else { -12.0 };
                let mut y = [0.0];
                let mut now = 0.0;
                // SAFETY: a live component; one-element arrays.
                unsafe {
                    assert_eq!(set(c, &vr("V_m"), 1, &u), OK);
                    assert_eq!(step(c, t, h, 1), OK, "{id} step {n}");
                    assert_eq!(get(c, &vr("F_c"), 1, y.as_mut_ptr()), OK);
                    if n % 997 == 0 || n + 1 == to {
                        assert_eq!(
                            status(c, fmi2StatusKind_fmi2LastSuccessfulTime, &mut now),
                            OK
                        );
                        // The documented rule: the FMU's time is the master's point plus h,
                        // to the last bit.
                        assert_eq!(now.to_bits(), (t + h).to_bits(), "{id} time at step {n}");
                    }
                }
                assert!(y[0].is_finite(), "{id} F_c at step {n}");
            }
        };
        run(0, 20_000);
        let heap = heap_in_use();
        run(20_000, steps);
        let grown = heap_in_use() as i64 - heap as i64;
        assert!(
            grown.abs() < 4096,
            "{id}: the heap changed by {grown} bytes over {steps} steps"
        );
        fmu.free(c);
    }
}
