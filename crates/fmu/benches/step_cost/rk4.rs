//! The comparison the exact step is measured against: classical RK4 at the same accuracy.

use super::*;

/// Fixed-step RK4 of dx/dt = A x + B u with m sub-steps per 1 ms: F_c after each ms of a
/// 12 V step over 2 s.
pub(super) fn rk4(
    a: &nalgebra::DMatrix<f64>,
    b: &nalgebra::DVector<f64>,
    c: &[f64],
    m: usize,
) -> Vec<f64> {
    let n = a.nrows();
    let mut am = [[0.0; 5]; 5];
    let mut bm = [0.0; 5];
    for i in 0..n {
        for j in 0..n {
            am[i][j] = a[(i, j)];
        }
        bm[i] = b[i];
    }
    let f = |x: &[f64; 5], out: &mut [f64; 5]| {
        for i in 0..n {
            let mut acc = bm[i] * 12.0;
            for j in 0..n {
                acc += am[i][j] * x[j];
            }
            out[i] = acc;
        }
    };
    let h = 1e-3 / m as f64;
    let mut x = [0.0; 5];
    let mut ys = Vec::with_capacity(2000);
    let (mut k1, mut k2, mut k3, mut k4, mut tmp) =
        ([0.0; 5], [0.0; 5], [0.0; 5], [0.0; 5], [0.0; 5]);
    for _ in 0..2000 {
        for _ in 0..m {
            f(&x, &mut k1);
            for i in 0..n {
                tmp[i] = x[i] + 0.5 * h * k1[i];
            }
            f(&tmp, &mut k2);
            for i in 0..n {
                tmp[i] = x[i] + 0.5 * h * k2[i];
            }
            f(&tmp, &mut k3);
            for i in 0..n {
                tmp[i] = x[i] + h * k3[i];
            }
            f(&tmp, &mut k4);
            for i in 0..n {
                x[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
            }
        }
        ys.push((0..n).map(|j| c[j] * x[j]).sum());
    }
    ys
}

/// RK4 at equal accuracy: the fewest sub-steps per ms (powers of two) that keep F_c within
/// 1e-6 of its peak; returns (sub-steps, ns per 1 ms step) or why not.
pub(super) fn rk4_at_equal_accuracy(id: ModelId) -> Result<(usize, f64), String> {
    let p = Parameters::default();
    let r = id.realization(&p);
    let c: Vec<f64> = (0..r.ss.order()).map(|j| r.ss.c[(0, j)]).collect();
    let mut exact = Stepper::new(r.clone());
    let reference: Vec<f64> = (0..2000)
        .map(|_| {
            exact.step(12.0, 0.0, 1e-3).unwrap();
            exact.outputs(12.0)[0]
        })
        .collect();
    let peak = reference.iter().fold(0f64, |m, y| m.max(y.abs()));
    let rho =
        r.ss.a
            .complex_eigenvalues()
            .iter()
            .map(|e| e.norm())
            .fold(0f64, f64::max);
    // RK4 is stable for |lambda h| below about 2.78 on the real axis (2.83 on the imaginary).
    let stable = (1e-3 * rho / 2.78).ceil().max(1.0) as usize;
    if stable > 1 << 22 {
        return Err(format!(
            "not run: stability needs h < {:.2e} s, i.e. {:.1e} RK4 steps per ms (|lambda| = {rho:.2e} rad/s)",
            2.78 / rho,
            stable as f64
        ));
    }
    let mut m = stable.next_power_of_two();
    loop {
        let y = rk4(&r.ss.a, &r.ss.b, &c, m);
        let err = y
            .iter()
            .zip(&reference)
            .map(|(a, b)| (a - b).abs())
            .fold(0f64, f64::max);
        if err <= 1e-6 * peak {
            let ns = ns_per(2000, || {
                black_box(rk4(&r.ss.a, &r.ss.b, &c, m));
            });
            return Ok((m, ns));
        }
        m *= 2;
        if m > 1 << 22 {
            return Err("not reached with 4e6 sub-steps per ms".into());
        }
    }
}
