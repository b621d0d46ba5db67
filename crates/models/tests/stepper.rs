//! Stepping: the step-size cache, its tolerance, and errors that leave the state alone.

use ewb_models::numerics::stepper::STEP_TOLERANCE;
use ewb_models::{DiscretizeError, ModelId, Stepper, discretize};
use ewb_test_support::reference::test_designs;
use std::collections::HashMap;

/// A master that computes h = t_{k+1} - t_k far from t = 0 gives step sizes that differ in
/// their last bits. The cached step with its first-order correction must equal the exact
/// step for each h, without a new discretisation per step.
#[test]
fn jittered_step_sizes_reuse_one_discretisation_exactly() {
    for (design, p) in test_designs() {
        for id in ModelId::ALL {
            let r = id.realization(&p);
            let (a, b) = (r.ss.a.clone(), r.ss.b.clone());
            let mut s = Stepper::new(r);
            let mut exact = vec![0.0; a.nrows()];
            let mut cache: HashMap<u64, ewb_models::Discretization> = HashMap::new();
            let t0 = 1000.0;
            let mut worst = 0f64;
            let mut peak = 0f64;
            for k in 0..2000u32 {
                let t = t0 + f64::from(k) * 1e-3;
                let h = (t0 + f64::from(k + 1) * 1e-3) - t;
                let u = if k % 300 < 150 { 12.0 } else { -5.0 };
                assert!((h - 1e-3).abs() <= STEP_TOLERANCE * 1e-3);
                s.step(u, 0.0, h).unwrap();
                let d = cache
                    .entry(h.to_bits())
                    .or_insert_with(|| discretize(&a, &b, h).unwrap());
                exact = (0..exact.len())
                    .map(|i| {
                        d.b_hold[i] * u
                            + (0..exact.len())
                                .map(|j| d.a_d[(i, j)] * exact[j])
                                .sum::<f64>()
                    })
                    .collect();
                for (x, e) in s.stepping_state().iter().zip(&exact) {
                    worst = worst.max((x - e).abs());
                    peak = peak.max(e.abs());
                }
            }
            assert!(cache.len() > 1, "the test must jitter h");
            assert_eq!(s.discretizations(), 1, "{design} {id}");
            // The state with the largest magnitude sets the scale of the rounding.
            assert!(worst <= 1e-13 * peak, "{design} {id}: {:e}", worst / peak);
        }
    }
}

#[test]
fn a_failed_step_leaves_the_state_as_it_was() {
    let p = ewb_models::Parameters::default();
    let mut s = Stepper::new(ModelId::Benchmark.realization(&p));
    s.step(12.0, 0.0, 1e-3).unwrap();
    let before = s.stepping_state().to_vec();
    for h in [0.0, -1e-3, f64::NAN, f64::INFINITY] {
        assert!(matches!(
            s.step(12.0, 0.0, h),
            Err(DiscretizeError::BadStep(_))
        ));
        assert_eq!(s.stepping_state(), &before[..]);
    }
    // A self-locking design grows without bound: a long step overflows and is refused.
    let locking = ewb_models::Parameters { mu: 0.6, ..p };
    let mut s = Stepper::new(ModelId::Rom6.realization(&locking));
    s.step(12.0, 0.0, 1e-3).unwrap();
    let before = s.stepping_state().to_vec();
    assert!(matches!(
        s.step(12.0, 0.0, 1e4),
        Err(DiscretizeError::Overflow { .. })
    ));
    assert_eq!(s.stepping_state(), &before[..]);
}

#[test]
fn the_cache_keeps_recent_step_sizes() {
    let p = ewb_models::Parameters::default();
    let mut s = Stepper::new(ModelId::Rom5.realization(&p));
    for _ in 0..3 {
        s.step(1.0, 0.0, 1e-3).unwrap();
        s.step(1.0, 0.0, 2.5e-4).unwrap();
    }
    assert_eq!(s.discretizations(), 2);
    for k in 1..=20 {
        s.step(1.0, 0.0, 1e-5 * f64::from(k)).unwrap();
    }
    assert_eq!(s.discretizations(), 22);
    // The eight most recent sizes are kept: 2e-4 is among them, 1e-3 is not.
    s.step(1.0, 0.0, 2e-4).unwrap();
    assert_eq!(s.discretizations(), 22);
    s.step(1.0, 0.0, 1e-3).unwrap();
    assert_eq!(s.discretizations(), 23);
}

#[test]
fn every_step_size_from_10_ns_to_10_s_works() {
    for (design, p) in test_designs() {
        for id in ModelId::ALL {
            let mut s = Stepper::new(id.realization(&p));
            for h in [1e-8, 1e-7, 1e-6, 1e-5, 1e-4, 1e-3, 1e-2, 1e-1, 1.0, 10.0] {
                s.step(12.0, 0.0, h)
                    .unwrap_or_else(|e| panic!("{design} {id} h = {h}: {e}"));
                assert!(s.outputs(12.0).iter().all(|y| y.is_finite()));
            }
        }
    }
}

#[test]
fn stepping_coordinates_are_always_invertible() {
    // Stepper::set_state and retarget solve with P (x = P z) and `expect` it invertible: a
    // claim for every design. P is unit upper triangular by construction (ROM 3: z = [e,
    // theta_m, omega_m, I_m], X_w = e + q_1 theta_m + q_2 omega_m); checked here over the
    // test designs and 200 others spread over decades of every parameter, with a round trip.
    let mut designs: Vec<ewb_models::Parameters> =
        test_designs().into_iter().map(|(_, p)| p).collect();
    let base = ewb_models::Parameters::default();
    for k in 0..200u32 {
        let scale = |j: u32| 10f64.powf(f64::from((k * 7 + j * 13) % 41) / 10.0 - 2.0);
        let mut p = base;
        p.k_a *= scale(1);
        p.d_a *= scale(2);
        p.l_a *= scale(3);
        p.k_cal *= scale(4);
        p.j_m *= scale(5);
        p.m_w *= scale(6);
        if ModelId::Rom3.validate(&p).is_ok() {
            designs.push(p);
        }
    }
    assert!(designs.len() > 100, "{} valid designs", designs.len());
    for p in &designs {
        for id in ModelId::ALL {
            let Some(to_state) = id.realization(p).to_state else {
                continue;
            };
            let n = to_state.nrows();
            for i in 0..n {
                assert_eq!(to_state[(i, i)], 1.0, "{id}");
                for j in 0..i {
                    assert_eq!(to_state[(i, j)], 0.0, "{id}");
                }
            }
            let mut stepper = Stepper::new(id.realization(p));
            let x: Vec<f64> = (0..n).map(|k| 1e-4 * (k as f64 + 1.0)).collect();
            stepper.set_state(&x);
            let back = stepper.state();
            for (a, b) in x.iter().zip(&back) {
                assert!(
                    (a - b).abs() <= 1e-12 * a.abs().max(1e-300),
                    "{id}: {x:?} -> {back:?}"
                );
            }
        }
    }
}

/// A part of a step stepped by the halvings of h (the binary digits of tau/h) equals the
/// step over tau by its own discretisation, and the two parts of a step equal the step.
#[test]
fn a_part_step_by_halvings_is_the_exact_step() {
    for (_, p) in test_designs() {
        for id in ModelId::ALL {
            let h = 1e-3;
            let mut warm = Stepper::new(id.realization(&p));
            for _ in 0..300 {
                warm.step(12.0, 0.0, h).unwrap();
            }
            for tau in [0.37 * h, h / 3.0, 1e-7, h * (1.0 - 1e-6)] {
                let (mut direct, mut halves) = (warm.clone(), warm.clone());
                direct.step(-6.0, 2000.0, tau).unwrap();
                halves.step_part(-6.0, 2000.0, tau).unwrap();
                let (a, b) = (direct.outputs(0.0), halves.outputs(0.0));
                // Each output against its own size (the warm state's).
                let scale = warm.outputs(0.0);
                for (i, (x, y)) in a.iter().zip(&b).enumerate() {
                    let size = scale[i].abs().max(x.abs());
                    assert!((x - y).abs() <= 2e-11 * size, "{id} {tau} {i}: {x} {y}");
                }
                let mut whole = warm.clone();
                whole.step(-6.0, 0.0, h).unwrap();
                halves = warm.clone();
                halves.step_part(-6.0, 0.0, tau).unwrap();
                halves.step_part(-6.0, 0.0, h - tau).unwrap();
                // (V_w of the models with wedge mass carries the rounding of its barely damped
                // 50,000 rad/s mode at about 1e-11 of itself; see the README.)
                for (i, (x, y)) in whole
                    .outputs(0.0)
                    .iter()
                    .zip(halves.outputs(0.0))
                    .enumerate()
                {
                    let size = scale[i].abs().max(x.abs());
                    assert!((x - y).abs() <= 2e-11 * size, "{id} {tau} {i}: {x} {y}");
                }
            }
        }
    }
}

/// With its model's ladder, a stepper steps any length after its first step as the sum of
/// the exact steps of the length's binary digits, with no discretisation: the result equals
/// the exact step of that length (320-bit arithmetic) to the roundings of the sum, as does
/// the step by the length's own discretisation, for lengths from below the ladder's shortest
/// rung (2^-70 s) to beyond its longest (1 s; 100 s is discretised).
#[test]
fn a_length_composed_from_the_ladder_is_the_exact_step() {
    use ewb_test_support::reference::{big, big_output, big_step};
    let (mut worst, mut worst_direct) = (0f64, 0f64);
    for (design, p) in test_designs() {
        for id in ModelId::ALL {
            let mut warm = Stepper::new(id.realization(&p));
            warm.share_ladder();
            assert!(warm.has_ladder(), "{design} {id}");
            // Each output's scale: its peak in the first 0.3 s of the paper's 12 V step.
            let mut scale = [0f64; ewb_models::brake::OUTPUTS.len()];
            for _ in 0..300 {
                warm.step(12.0, 0.0, 1e-3).unwrap();
                for (s, y) in scale.iter_mut().zip(warm.outputs(12.0)) {
                    *s = s.max(y.abs());
                }
            }
            assert_eq!(warm.discretizations(), 1);
            let model = warm.model().clone();
            let saved = warm.save();
            let n = model.order();
            // The warm state exactly, hi + lo.
            let z: Vec<_> = (0..n).map(|i| big(saved[i]) + big(saved[n + i])).collect();
            for tau in [
                3.7e-4,
                1e-3 * (1.0 + 1e-6),
                0.37,
                1e-9,
                3e-20,
                1e-25,
                1.9,
                100.0,
            ] {
                let (u, du) = (-6.0, if tau < 1.0 { 2000.0 } else { 0.0 });
                let (mut composed, mut direct) = (warm.clone(), Stepper::new(id.realization(&p)));
                composed.step(u, du, tau).unwrap();
                assert_eq!(
                    composed.discretizations(),
                    1 + u64::from(tau >= 2.0),
                    "{id} {tau}"
                );
                direct.restore(&saved).unwrap();
                direct.step(u, du, tau).unwrap();
                let exact = big_step(&model, tau).advance(&z, u, du);
                for (i, (x, y)) in composed
                    .outputs(0.0)
                    .iter()
                    .zip(direct.outputs(0.0))
                    .enumerate()
                {
                    let reference = big_output(&model, i, &exact);
                    let size = scale[i].abs().max(reference.abs());
                    let (err, err_direct) =
                        ((x - reference).abs() / size, (y - reference).abs() / size);
                    worst = worst.max(err);
                    worst_direct = worst_direct.max(err_direct);
                    // (V_w of the models with wedge mass carries the rounding of its barely
                    // damped 50,000 rad/s mode at about 1e-11 of itself, see the README.)
                    assert!(
                        err <= 2e-11,
                        "{design} {id} tau = {tau} output {i}: {x} against {reference} \
                         (its own discretisation: {y})"
                    );
                }
            }
        }
    }
    eprintln!(
        "worst relative error: composed {worst:e}, by the length's own discretisation \
         {worst_direct:e}"
    );
}
