//! Diagonal balancing by powers of two: the first step of the discretisation, the modal
//! form, the frequency responses and the catalog's eigenvalues.

use nalgebra::{DMatrix, DVector};

/// At most this many sweeps of the balancing (it converges in a few).
const BALANCE_SWEEPS: usize = 100;

/// Balances A in place by an exact power-of-two similarity, A_b = D^-1 A D (Parlett and
/// Reinsch), and returns the diagonal of D. Bounded: nalgebra's balance_parlett_reinsch
/// loops until it converges, which an extreme (valid) design can keep it from doing.
pub fn balance(a: &mut DMatrix<f64>) -> DVector<f64> {
    let n = a.nrows();
    let mut d = DVector::from_element(n, 1.0);
    for _ in 0..BALANCE_SWEEPS {
        let mut converged = true;
        for i in 0..n {
            let (c, r): (f64, f64) = (0..n).filter(|&j| j != i).fold((0.0, 0.0), |(c, r), j| {
                (c + a[(j, i)].abs(), r + a[(i, j)].abs())
            });
            if !(c > 0.0 && r > 0.0 && c.is_finite() && r.is_finite()) {
                continue;
            }
            // The power of two nearest to sqrt(r / c) evens the column's and row's norms.
            let f = 2f64.powi((0.5 * libm::log2(r / c)).round() as i32);
            if f != 1.0 && c * f + r / f < 0.95 * (c + r) {
                converged = false;
                d[i] *= f;
                for j in 0..n {
                    a[(j, i)] *= f;
                    a[(i, j)] /= f;
                }
            }
        }
        if converged {
            break;
        }
    }
    d
}
