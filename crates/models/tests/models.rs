//! The seven models against the paper's equations: each ROM by its defining limit, the
//! shared DC gain, the design card's eigenvalues.

use ewb_models::brake::{F_C, OUTPUTS};
use ewb_models::{ModelId, Parameters, StateSpace, Stepper};
use ewb_test_support::reference::test_designs;
use nalgebra::DMatrix;

/// All six outputs of the 12 V step response over 2 s at h = 1 ms.
fn response(id: ModelId, p: &Parameters) -> Vec<[f64; 6]> {
    let mut s = Stepper::new(id.realization(p));
    (0..2000)
        .map(|_| {
            s.step(12.0, 0.0, 1e-3).unwrap();
            s.outputs(12.0)
        })
        .collect()
}

/// Worst difference of output `out`, relative to the peak of `reference`.
fn difference(y: &[[f64; 6]], reference: &[[f64; 6]], out: usize) -> f64 {
    let peak = reference.iter().fold(0f64, |m, r| m.max(r[out].abs()));
    y.iter()
        .zip(reference)
        .map(|(a, b)| (a[out] - b[out]).abs())
        .fold(0f64, f64::max)
        / peak
}

fn assert_same_matrices(a: &StateSpace, b: &StateSpace, what: &str) {
    let close = |x: &[f64], y: &[f64]| {
        x.len() == y.len()
            && x.iter()
                .zip(y)
                .all(|(p, q)| (p - q).abs() <= 1e-15 * p.abs().max(q.abs()))
    };
    assert!(
        a.a.shape() == b.a.shape() && close(a.a.as_slice(), b.a.as_slice()),
        "{what}: A"
    );
    assert!(close(a.b.as_slice(), b.b.as_slice()), "{what}: B differs");
    assert!(close(a.c.as_slice(), b.c.as_slice()), "{what}: C differs");
    assert!(close(a.d.as_slice(), b.d.as_slice()), "{what}: D differs");
}

#[test]
fn rom2_is_the_benchmark_without_axial_damping() {
    for (design, p) in test_designs() {
        let undamped = Parameters { d_a: 0.0, ..p };
        assert_same_matrices(
            &ModelId::Rom2.state_space(&p),
            &ModelId::Benchmark.state_space(&undamped),
            design,
        );
    }
}

#[test]
fn rom4_is_rom1_without_axial_damping() {
    for (design, p) in test_designs() {
        let undamped = Parameters { d_a: 0.0, ..p };
        assert_same_matrices(
            &ModelId::Rom4.state_space(&p),
            &ModelId::Rom1.state_space(&undamped),
            design,
        );
    }
}

/// The full model's response approaches the ROM's as the parameter shrinks: by at least a
/// factor 5 per decade (the error of a singular perturbation is first order in it, once the
/// fast mode is well inside a step), down to `floor` of the peak at the smallest value.
fn assert_limit(
    full: ModelId,
    rom: ModelId,
    shrink: fn(&mut Parameters, f64),
    outputs: &[usize],
    floor: f64,
) {
    for (design, p) in test_designs() {
        let rom_y = response(rom, &p);
        let mut previous: Option<Vec<f64>> = None;
        for factor in [1e-2, 1e-3, 1e-4, 1e-5] {
            let mut q = p;
            shrink(&mut q, factor);
            let full_y = response(full, &q);
            let errors: Vec<f64> = outputs
                .iter()
                .map(|&o| difference(&full_y, &rom_y, o))
                .collect();
            println!("{design:12} {full} -> {rom}, x {factor:.0e}: {errors:?}");
            if let Some(prev) = &previous {
                for ((e, pe), o) in errors.iter().zip(prev).zip(outputs) {
                    assert!(
                        *e * 5.0 <= *pe || *e <= floor,
                        "{design} {full} -> {rom} {}: {e:e} after {pe:e}",
                        OUTPUTS[*o]
                    );
                }
            }
            previous = Some(errors);
        }
        let last = previous.unwrap();
        for (e, o) in last.iter().zip(outputs) {
            assert!(
                *e <= floor,
                "{design} {full} -> {rom} {}: {e:e}",
                OUTPUTS[*o]
            );
        }
    }
}

const ALL: [usize; 6] = [0, 1, 2, 3, 4, 5];
// With a vanishing wedge mass the full model's V_w carries its barely damped wedge
// oscillation near sqrt(K_a / M_w), whose amplitude shrinks only as sqrt(M_w) and whose
// rounding grows as M_w shrinks; V_w is checked separately below.
const ALL_BUT_V_W: [usize; 5] = [0, 1, 3, 4, 5];

#[test]
fn rom1_is_the_limit_of_the_benchmark_as_l_m_vanishes() {
    assert_limit(
        ModelId::Benchmark,
        ModelId::Rom1,
        |p, f| p.l_m *= f,
        &ALL,
        1e-5,
    );
}

#[test]
fn rom3_is_the_limit_of_the_benchmark_as_m_w_vanishes() {
    assert_limit(
        ModelId::Benchmark,
        ModelId::Rom3,
        |p, f| p.m_w *= f,
        &ALL_BUT_V_W,
        1e-10,
    );
}

#[test]
fn rom5_is_the_limit_of_rom2_as_m_w_vanishes() {
    assert_limit(
        ModelId::Rom2,
        ModelId::Rom5,
        |p, f| p.m_w *= f,
        &ALL_BUT_V_W,
        1e-10,
    );
}

#[test]
fn rom6_is_the_limit_of_rom4_as_m_w_vanishes() {
    assert_limit(
        ModelId::Rom4,
        ModelId::Rom6,
        |p, f| p.m_w *= f,
        &ALL_BUT_V_W,
        1e-10,
    );
}

#[test]
fn wedge_speed_agrees_in_the_massless_limit() {
    for (full, rom) in [
        (ModelId::Benchmark, ModelId::Rom3),
        (ModelId::Rom2, ModelId::Rom5),
        (ModelId::Rom4, ModelId::Rom6),
    ] {
        for (design, p) in test_designs() {
            let q = Parameters {
                m_w: p.m_w * 1e-4,
                ..p
            };
            let e = difference(&response(full, &q), &response(rom, &p), 2);
            assert!(e < 1e-5, "{design} {full} -> {rom} V_w: {e:e}");
        }
    }
}

#[test]
fn all_seven_share_the_dc_gain() {
    for (design, p) in test_designs() {
        let c = p.coefficients();
        // Steady state: omega_m = 0, I_m = V_m / R_m, K_t I_m = T_screw = a_3 F_m / eta
        // and F_m = a_1 a_4 X_w (eqs. 1-7 with all derivatives zero).
        let x_w = p.eta * p.k_t / (p.r_m * c.a3 * c.a1 * c.a4);
        let expected = [
            c.force_per_travel * x_w,
            x_w,
            0.0,
            f64::NAN,
            0.0,
            1.0 / p.r_m,
        ];
        for id in ModelId::ALL {
            let g = id.state_space(&p).dc_gain().unwrap();
            for out in [0, 1, 5] {
                let rel = (g[out] - expected[out]).abs() / expected[out].abs();
                assert!(
                    rel < 1e-12,
                    "{design} {id} {}: {} vs {}",
                    OUTPUTS[out],
                    g[out],
                    expected[out]
                );
            }
        }
    }
    let g = ModelId::Benchmark
        .state_space(&Parameters::default())
        .dc_gain()
        .unwrap();
    assert!((g[F_C] - 10.74e3).abs() < 0.01e3, "{}", g[F_C]);
}

#[test]
fn paper_design_eigenvalues_match_the_design_card() {
    let p = Parameters::default();
    let mut ev: Vec<_> = ModelId::Benchmark
        .state_space(&p)
        .a
        .complex_eigenvalues()
        .iter()
        .copied()
        .collect();
    ev.sort_by(|a, b| {
        a.im.abs()
            .partial_cmp(&b.im.abs())
            .unwrap()
            .then(a.im.partial_cmp(&b.im).unwrap())
    });
    // The card's values, each to the digits it prints: (re, im, half a unit of the last digit).
    let expected = [
        (-20.7, 0.0, 0.05, 0.0),
        (-0.0378, -0.396, 0.00005, 0.0005),
        (-0.0378, 0.396, 0.00005, 0.0005),
        (-1.6e-4, -5.006e4, 0.05e-4, 0.0005e4),
        (-1.6e-4, 5.006e4, 0.05e-4, 0.0005e4),
    ];
    for (e, (re, im, dre, dim)) in ev.iter().zip(expected) {
        assert!(
            (e.re - re).abs() <= dre && (e.im - im).abs() <= dim,
            "{e} vs {re}{im:+}j"
        );
    }
    let fast = ModelId::Rom3
        .state_space(&p)
        .a
        .complex_eigenvalues()
        .iter()
        .map(|e| e.re)
        .fold(0f64, f64::min);
    assert!((fast / -8.06e12 - 1.0).abs() < 0.001, "{fast:e}");
}

#[test]
fn only_inductance_free_models_feed_the_voltage_through() {
    let p = Parameters::default();
    for id in ModelId::ALL {
        let d = id.state_space(&p).d;
        let feeds = id
            .neglects()
            .contains(&ewb_models::brake::Neglected::MotorInductance);
        for (out, v) in d.iter().enumerate() {
            let expected = if feeds && out == 5 { 1.0 / p.r_m } else { 0.0 };
            assert_eq!(*v, expected, "{id} {}", OUTPUTS[out]);
        }
    }
}

#[test]
fn rom3_stepping_coordinates_are_the_same_model() {
    // x = P z: A_x P = P A_z, B_x = P B_z, C_x P = C_z (except V_w, whose paper-coordinate
    // row is the cancellation the stepping coordinates avoid).
    for (design, p) in test_designs() {
        let x = ModelId::Rom3.state_space(&p);
        let r = ModelId::Rom3.realization(&p);
        let pm = r.to_state.unwrap();
        let scale = |m: &DMatrix<f64>| m.iter().fold(0f64, |a, v| a.max(v.abs()));
        let lhs = &x.a * &pm;
        let rhs = &pm * &r.ss.a;
        assert!(scale(&(&lhs - &rhs)) <= 1e-14 * scale(&lhs), "{design} A");
        assert_eq!(&pm * &r.ss.b, x.b, "{design} B");
        let cz = &x.c * &pm;
        for out in [0, 1, 3, 4, 5] {
            for j in 0..4 {
                let (a, b) = (cz[(out, j)], r.ss.c[(out, j)]);
                assert!(
                    (a - b).abs() <= 1e-15 * a.abs().max(b.abs()),
                    "{design} C {out} {j}"
                );
            }
        }
    }
}

#[test]
fn model_ids_and_descriptions() {
    for id in ModelId::ALL {
        assert_eq!(ModelId::from_name(id.name()), Some(id));
        assert_eq!(id.order(), id.state_space(&Parameters::default()).order());
        for n in id.neglects() {
            assert!(
                id.description().contains(n.parameter()),
                "{}",
                id.description()
            );
        }
    }
    assert_eq!(ModelId::from_name("EwbRom7"), None);
    let orders: Vec<_> = ModelId::ALL.iter().map(|m| m.order()).collect();
    assert_eq!(orders, [5, 4, 5, 4, 4, 3, 2]);
}

#[test]
fn rom3_needs_axial_damping() {
    let p = Parameters {
        d_a: 0.0,
        ..Parameters::default()
    };
    let e = ModelId::Rom3.validate(&p).unwrap_err();
    assert_eq!(e.name, "D_a");
    assert!(ModelId::Benchmark.validate(&p).is_ok());
}

#[test]
fn designs_that_overflow_the_matrices_are_refused() {
    // Each value within its range, together out of double precision: K_a a_3^2 overflows.
    let p = Parameters {
        n_a: 1e300,
        ..Parameters::default()
    };
    for id in ModelId::ALL {
        let e = id.validate(&p).unwrap_err();
        assert_eq!(e.name, "N_a", "{id}");
        assert!(e.to_string().contains("overflow"), "{e}");
    }
}
