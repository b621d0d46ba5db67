//! The frequency response of one output of a model, y/V_m = C (jwI - A)^-1 B + D, accurate
//! to double precision at every frequency.
//!
//! Why not a double-precision solve: above about 1e4 rad/s |F_c/V_m| falls like w^-4 or faster
//! (the chain motor -> screw -> wedge -> caliper), while the motor current's share of the
//! solution x = (jwI - A)^-1 B does not. An LU solve in double precision is accurate relative
//! to the largest component of x, so F_c, carried by the small components, loses digits:
//! numpy.linalg.solve is off by more than 1e-6 from 1.8e5 rad/s on and by up to 1.6e-3 near
//! 1e6 rad/s (paper design). Here the matrices are balanced (an exact power-of-two
//! similarity) and eliminated in double-double arithmetic (about 32 digits, `twofloat`), with
//! a division of our own (twofloat's is only as accurate as a double's). Rounded to doubles,
//! the results equal compare_roms.py's 30-digit mpmath solves bit for bit at all 641
//! frequencies, for all seven models on the paper and the fast-motor designs
//! (tests/python/test_compare.py asserts 1e-13).

use crate::brake::StateSpace;
use crate::numerics::double_double::DdComplex;
use nalgebra::Complex;
use twofloat::TwoFloat;

/// The response of output `row` at the angular frequencies `w` [rad/s]:
/// C_row (jwI - A)^-1 B + D_row, by Gaussian elimination with partial pivoting in
/// double-double arithmetic. A frequency at which jwI - A is singular (an undamped pole
/// exactly on the grid) gives an infinite or NaN value.
pub fn frequency_response(ss: &StateSpace, row: usize, w: &[f64]) -> Vec<Complex<f64>> {
    let n = ss.order();
    // Balanced first, by an exact similarity of powers of two: A_b = D^-1 A D, B_b = D^-1 B,
    // C_b = C D. The entries span 20 decades in SI units; balanced, the elimination's
    // rounding errors are relative to entries of like size.
    let mut a = ss.a.clone();
    let scale = crate::numerics::balance::balance(&mut a);
    let mut m = vec![DdComplex::real(0.0); n * n];
    let mut x = vec![DdComplex::real(0.0); n];
    w.iter()
        .map(|&omega| {
            for i in 0..n {
                for j in 0..n {
                    m[i * n + j] = DdComplex::real(-a[(i, j)]);
                }
                m[i * n + i].im = TwoFloat::from(omega);
                x[i] = DdComplex::real(ss.b[i] / scale[i]);
            }
            solve(&mut m, &mut x, n);
            let y = (0..n).fold(DdComplex::real(ss.d[row]), |acc, j| {
                acc + DdComplex::real(ss.c[(row, j)] * scale[j]) * x[j]
            });
            y.to_f64()
        })
        .collect()
}

/// Solves m x = b in place (b becomes x); m (row-major, n x n) is overwritten.
fn solve(m: &mut [DdComplex], b: &mut [DdComplex], n: usize) {
    for k in 0..n {
        let pivot = (k..n)
            .max_by(|&i, &j| m[i * n + k].norm_sqr().total_cmp(&m[j * n + k].norm_sqr()))
            .unwrap_or(k);
        if pivot != k {
            for j in 0..n {
                m.swap(k * n + j, pivot * n + j);
            }
            b.swap(k, pivot);
        }
        let inverse = DdComplex::real(1.0) / m[k * n + k];
        for i in k + 1..n {
            let factor = m[i * n + k] * inverse;
            for j in k + 1..n {
                m[i * n + j] = m[i * n + j] - factor * m[k * n + j];
            }
            b[i] = b[i] - factor * b[k];
        }
    }
    for k in (0..n).rev() {
        let sum = (k + 1..n).fold(b[k], |acc, j| acc - m[k * n + j] * b[j]);
        b[k] = sum / m[k * n + k];
    }
}

/// `count` frequencies spaced evenly in log10 from 10^lo to 10^hi [rad/s], as numpy's
/// `logspace(lo, hi, count)` makes them (the exponents as `linspace`: lo + k (hi - lo)/(count -
/// 1), the last exactly hi).
pub fn logspace(lo: f64, hi: f64, count: usize) -> Vec<f64> {
    let step = if count > 1 {
        (hi - lo) / (count - 1) as f64
    } else {
        0.0
    };
    (0..count)
        .map(|k| {
            let e = if k + 1 == count && count > 1 {
                hi
            } else {
                lo + k as f64 * step
            };
            libm::pow(10.0, e)
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A first-order lag 1/(1 + s tau): the exact response is known.
    #[test]
    fn first_order_lag() {
        let tau = 0.25;
        let ss = StateSpace {
            a: nalgebra::DMatrix::from_element(1, 1, -1.0 / tau),
            b: nalgebra::DVector::from_element(1, 1.0 / tau),
            c: nalgebra::DMatrix::from_element(1, 1, 1.0),
            d: nalgebra::DVector::from_element(1, 0.0),
        };
        let w = logspace(-2.0, 6.0, 33);
        for (h, &omega) in frequency_response(&ss, 0, &w).iter().zip(&w) {
            let exact = Complex::new(1.0, 0.0) / Complex::new(1.0, omega * tau);
            assert!(
                (h - exact).norm() <= 1e-15 * exact.norm(),
                "{omega}: {h} vs {exact}"
            );
        }
    }

    #[test]
    fn logspace_is_numpys() {
        let w = logspace(-2.0, 6.0, 641);
        assert_eq!((w.len(), w[0], w[640]), (641, 0.01, 1e6));
        assert!((w[80] - 0.1).abs() < 1e-16);
    }
}
