//! The ladders of exact steps of 2^k s are shared by every stepper of one model and released
//! by the last one (issue 33). One test in its own process: the registry is the process's.

use ewb_models::ModelId;
use ewb_models::brake::parameters::Parameters;
use ewb_models::hybrid::{ContactLaw, HybridStepper};
use ewb_models::numerics::stepper::ladder::ladders_in_use;

fn brake(p: &Parameters) -> HybridStepper {
    let mut s = HybridStepper::new(ModelId::Benchmark, p, ContactLaw::Unilateral, 12.0).unwrap();
    s.share_ladders();
    s
}

/// A bang-bang master whose step size changes every step: the outputs after each step.
fn run(mut s: HybridStepper) -> Vec<u64> {
    let mut trace = Vec::new();
    let mut v: f64 = 12.0;
    for k in 0..3000u32 {
        let h = 1e-3 * (1.0 + 0.5 * f64::from(k % 7) / 7.0);
        if s.output(1, v) > 2e-5 {
            v = -12.0;
        } else if s.output(1, v) < -2e-5 {
            v = 12.0;
        }
        s.step(v, 0.0, h).unwrap();
        trace.extend((0..6).map(|i| s.output(i, v).to_bits()));
    }
    assert!(
        s.switches() >= 3,
        "the master lifts the pads off: {}",
        s.switches()
    );
    trace
}

#[test]
fn one_design_one_ladder_per_mode_released_by_its_last_stepper() {
    let p = Parameters::default();
    assert_eq!(ladders_in_use(), 0);
    let fleet: Vec<HybridStepper> = (0..1000).map(|_| brake(&p)).collect();
    // Contact and lifted: two models, two ladders, for a thousand brakes.
    assert_eq!(ladders_in_use(), 2);
    let other = Parameters { mu: 0.4, ..p };
    let mut third = brake(&other);
    // mu acts only through the contact: the lifted model, and its ladder, are the same.
    assert_eq!(ladders_in_use(), 3);
    drop(fleet);
    assert_eq!(ladders_in_use(), 2);
    // A changed design (a tunable mu) takes its new model's ladders and lets the old go.
    third.retarget(ModelId::Benchmark, &p).unwrap();
    assert_eq!(ladders_in_use(), 2);
    drop(third);
    assert_eq!(ladders_in_use(), 0);

    // Four threads stepping brakes of one design, sharing its ladders, at a step size that
    // changes every step (every step composed from the ladders, the switches too), give one
    // trace bit for bit, the trace of a brake alone.
    let alone = run(brake(&p));
    assert_eq!(ladders_in_use(), 0);
    let traces: Vec<Vec<u64>> = std::thread::scope(|scope| {
        let handles: Vec<_> = (0..4).map(|_| scope.spawn(|| run(brake(&p)))).collect();
        handles.into_iter().map(|h| h.join().unwrap()).collect()
    });
    for trace in &traces {
        assert!(
            trace == &alone,
            "a thread's trace differs from the brake alone"
        );
    }
    assert_eq!(ladders_in_use(), 0);
}
