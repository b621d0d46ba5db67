//! Exactness of the discretisation and of stepping, against an independent 320-bit reference.

use ewb_models::{ModelId, OUTPUTS, Stepper, brake::F_C, discretize};
use ewb_test_support::reference::{big_step, big_step_response, test_designs, to_f64};
use nalgebra::DMatrix;

/// Worst relative error of the one-step map, each entry measured against the scale it acts
/// on: |dA_ij| s_j / s_i and |dB_i| u / s_i, where s_i is the peak of |x_i| in the 12 V step
/// response. This is the relative error a step adds to each state.
fn step_map_error(id: ModelId, p: &ewb_models::Parameters, h: f64) -> f64 {
    let ss = id.state_space(p);
    let n = ss.order();
    let u = 12.0;
    let mut s = Stepper::new(id.realization(p));
    let mut scale = vec![0f64; n];
    for _ in 0..2000 {
        s.step(u, 0.0, 1e-3).unwrap();
        for (m, x) in scale.iter_mut().zip(s.state()) {
            *m = m.max(x.abs());
        }
    }
    let ours = discretize(&ss.a, &ss.b, h).unwrap();
    let reference = big_step(&ss, h);
    let mut worst = 0f64;
    for i in 0..n {
        for j in 0..n {
            let e = (ours.a_d[(i, j)] - to_f64(&reference.a_d[i][j])).abs();
            worst = worst.max(e * scale[j] / scale[i]);
        }
        let e = (ours.b_hold[i] - to_f64(&reference.b_hold[i])).abs();
        worst = worst.max(e * u / scale[i]);
        // A ramp of slope u / h over the step reaches u at its end.
        let e = (ours.b_ramp[i] - to_f64(&reference.b_ramp[i])).abs();
        worst = worst.max(e * u / h / scale[i]);
    }
    worst
}

#[test]
fn step_matrices_are_exact_to_double_precision() {
    for (design, p) in test_designs() {
        for id in ModelId::ALL {
            for h in [1e-6, 1e-5, 1e-4, 1e-3, 1e-2, 1e-1] {
                let e = step_map_error(id, &p, h);
                println!("{design:12} {id:13} h = {h:7.0e}: step map error {e:.2e}");
                assert!(e <= 1e-14, "{design} {id} h = {h}: {e:e}");
            }
        }
    }
}

#[test]
fn every_output_of_a_12_v_step_is_exact() {
    for (design, p) in test_designs() {
        for id in ModelId::ALL {
            let ss = id.state_space(&p);
            let mut s = Stepper::new(id.realization(&p));
            let ours: Vec<[f64; 6]> = (0..2000)
                .map(|_| {
                    s.step(12.0, 0.0, 1e-3).unwrap();
                    s.outputs(12.0)
                })
                .collect();
            for (out, name) in OUTPUTS.iter().enumerate() {
                let reference = big_step_response(&ss, out, 12.0, 1e-3, 2000);
                let peak = reference.iter().fold(0f64, |m, y| m.max(y.abs()));
                let worst = ours
                    .iter()
                    .zip(&reference)
                    .map(|(y, r)| (y[out] - r).abs())
                    .fold(0f64, f64::max);
                if out == F_C {
                    println!(
                        "{design:12} {id:13} peak F_c {peak:.6e} N, worst error {:.2e} of peak",
                        worst / peak
                    );
                }
                assert!(
                    worst <= 1e-9 * peak,
                    "{design} {id} {name}: worst error {:e} of peak",
                    worst / peak
                );
                // The double-double state keeps the force to a few units of its last digit.
                if out == F_C {
                    assert!(worst <= 1e-14 * peak, "{design} {id}: {:e}", worst / peak);
                }
            }
        }
    }
}

/// The trap this method avoids: a plain double-precision Pade exponential of ROM 3.
#[test]
fn plain_double_precision_expm_loses_digits_on_rom3() {
    let p = ewb_models::Parameters::default();
    let ss = ModelId::Rom3.state_space(&p);
    let h = 1e-3;
    let reference = big_step(&ss, h);
    let plain = (&ss.a * h).exp();
    let ours = discretize(&ss.a, &ss.b, h).unwrap();
    let err = |m: &DMatrix<f64>| {
        (0..4)
            .flat_map(|i| (0..4).map(move |j| (i, j)))
            .filter(|&(i, j)| to_f64(&reference.a_d[i][j]).abs() > 1e-300)
            .map(|(i, j)| {
                let r = to_f64(&reference.a_d[i][j]);
                ((m[(i, j)] - r) / r).abs()
            })
            .fold(0f64, f64::max)
    };
    let (e_plain, e_ours) = (err(&plain), err(&ours.a_d));
    println!("ROM 3, h = 1 ms: worst entry error plain expm {e_plain:.1e}, ours {e_ours:.1e}");
    assert!(e_ours < 1e-14, "{e_ours:e}");
    assert!(
        e_plain > 1e3 * e_ours,
        "plain {e_plain:e} vs ours {e_ours:e}"
    );
}
