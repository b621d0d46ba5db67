//! Dense matrices of double-doubles (about 32 digits) and the few algorithms balanced
//! reduction needs of them: products, a linear solve, the symmetric eigenproblem (cyclic
//! Jacobi) and the matrix exponential. Divisions go through `reciprocal` (twofloat's own
//! division is only as accurate as a double's); square roots through [`sqrt`].

use ewb_models::numerics::double_double::reciprocal;
use nalgebra::DMatrix;
use twofloat::TwoFloat;

/// At most this many Jacobi sweeps (a 5 x 5 matrix converges in under ten).
const JACOBI_SWEEPS: usize = 60;
/// At most this many squarings in the exponential.
const MAX_SQUARINGS: i32 = 1100;

pub fn dd(x: f64) -> TwoFloat {
    TwoFloat::from(x)
}

/// sqrt(x) to double-double precision: the double root, then one Newton step in
/// double-double (x - s^2 exact, as twofloat's product of two doubles).
pub fn sqrt(x: TwoFloat) -> TwoFloat {
    let s = x.hi().sqrt();
    if s == 0.0 || !s.is_finite() {
        return dd(s);
    }
    dd(s) + (x - TwoFloat::new_mul(s, s)) * reciprocal(dd(2.0 * s))
}

/// A dense matrix, row-major.
#[derive(Clone, Debug)]
pub struct Dd {
    pub rows: usize,
    pub cols: usize,
    pub v: Vec<TwoFloat>,
}

impl Dd {
    pub fn zeros(rows: usize, cols: usize) -> Dd {
        Dd {
            rows,
            cols,
            v: vec![dd(0.0); rows * cols],
        }
    }

    pub fn identity(n: usize) -> Dd {
        let mut m = Dd::zeros(n, n);
        for i in 0..n {
            m[(i, i)] = dd(1.0);
        }
        m
    }

    pub fn from_f64(m: &DMatrix<f64>) -> Dd {
        let mut out = Dd::zeros(m.nrows(), m.ncols());
        for i in 0..m.nrows() {
            for j in 0..m.ncols() {
                out[(i, j)] = dd(m[(i, j)]);
            }
        }
        out
    }

    pub fn to_f64(&self) -> DMatrix<f64> {
        DMatrix::from_fn(self.rows, self.cols, |i, j| f64::from(self[(i, j)]))
    }

    pub fn transpose(&self) -> Dd {
        let mut t = Dd::zeros(self.cols, self.rows);
        for i in 0..self.rows {
            for j in 0..self.cols {
                t[(j, i)] = self[(i, j)];
            }
        }
        t
    }

    pub fn mul(&self, o: &Dd) -> Dd {
        assert_eq!(self.cols, o.rows, "matrix product of mismatched shapes");
        let mut out = Dd::zeros(self.rows, o.cols);
        for i in 0..self.rows {
            for k in 0..self.cols {
                let a = self[(i, k)];
                if a == 0.0 {
                    continue;
                }
                for j in 0..o.cols {
                    out[(i, j)] += a * o[(k, j)];
                }
            }
        }
        out
    }

    pub fn sub(&self, o: &Dd) -> Dd {
        let mut out = self.clone();
        for (x, y) in out.v.iter_mut().zip(&o.v) {
            *x -= *y;
        }
        out
    }

    pub fn scale(&self, s: TwoFloat) -> Dd {
        let mut out = self.clone();
        for x in &mut out.v {
            *x *= s;
        }
        out
    }

    /// The block of rows `r` and columns `c`.
    pub fn block(&self, r: std::ops::Range<usize>, c: std::ops::Range<usize>) -> Dd {
        let mut out = Dd::zeros(r.len(), c.len());
        for (i, ri) in r.clone().enumerate() {
            for (j, cj) in c.clone().enumerate() {
                out[(i, j)] = self[(ri, cj)];
            }
        }
        out
    }

    /// The largest |entry|, in double precision.
    pub fn max_abs(&self) -> f64 {
        self.v.iter().fold(0.0, |m, x| m.max(x.hi().abs()))
    }

    /// X with self X = rhs, by Gaussian elimination with partial pivoting; None if a pivot
    /// vanishes.
    pub fn solve(&self, rhs: &Dd) -> Option<Dd> {
        let n = self.rows;
        let (mut m, mut x) = (self.clone(), rhs.clone());
        for k in 0..n {
            let p =
                (k..n).max_by(|&i, &j| m[(i, k)].hi().abs().total_cmp(&m[(j, k)].hi().abs()))?;
            if m[(p, k)] == 0.0 {
                return None;
            }
            for j in 0..n {
                m.v.swap(k * n + j, p * n + j);
            }
            for j in 0..x.cols {
                x.v.swap(k * x.cols + j, p * x.cols + j);
            }
            let inverse = reciprocal(m[(k, k)]);
            for i in k + 1..n {
                let f = m[(i, k)] * inverse;
                if f == 0.0 {
                    continue;
                }
                for j in k..n {
                    let t = m[(k, j)];
                    m[(i, j)] -= f * t;
                }
                for j in 0..x.cols {
                    let t = x[(k, j)];
                    x[(i, j)] -= f * t;
                }
            }
        }
        for k in (0..n).rev() {
            let inverse = reciprocal(m[(k, k)]);
            for j in 0..x.cols {
                let mut s = x[(k, j)];
                for i in k + 1..n {
                    s -= m[(k, i)] * x[(i, j)];
                }
                x[(k, j)] = s * inverse;
            }
        }
        Some(x)
    }

    /// The eigenvalues and eigenvectors (columns) of a symmetric matrix, by cyclic Jacobi
    /// rotations, eigenvalues descending.
    pub fn symmetric_eigen(&self) -> (Vec<TwoFloat>, Dd) {
        let n = self.rows;
        let (mut a, mut v) = (self.clone(), Dd::identity(n));
        for _ in 0..JACOBI_SWEEPS {
            let off: f64 = (0..n)
                .flat_map(|i| (0..n).filter(move |&j| j != i).map(move |j| (i, j)))
                .map(|(i, j)| a[(i, j)].hi().powi(2))
                .sum();
            let diag: f64 = (0..n).map(|i| a[(i, i)].hi().powi(2)).sum();
            if off <= 1e-64 * diag {
                break;
            }
            for p in 0..n {
                for q in p + 1..n {
                    // An entry below the diagonal's rounding is zero (dividing by it would
                    // overflow the rotation's angle).
                    let apq = a[(p, q)].hi().abs();
                    if apq <= 1e-34 * (a[(p, p)].hi().abs() + a[(q, q)].hi().abs())
                        || apq < f64::MIN_POSITIVE
                    {
                        a[(p, q)] = dd(0.0);
                        a[(q, p)] = dd(0.0);
                        continue;
                    }
                    // The rotation that zeroes a_pq (Golub and Van Loan, algorithm 8.5.1).
                    let theta = (a[(q, q)] - a[(p, p)]) * reciprocal(a[(p, q)] * 2.0);
                    let t = if !theta.hi().is_finite() || theta.hi().abs() > 1e100 {
                        reciprocal(theta * 2.0)
                    } else {
                        let t = reciprocal(theta.abs() + sqrt(theta * theta + 1.0));
                        if theta < 0.0 { -t } else { t }
                    };
                    let c = reciprocal(sqrt(t * t + 1.0));
                    let s = t * c;
                    for k in 0..n {
                        let (akp, akq) = (a[(k, p)], a[(k, q)]);
                        a[(k, p)] = c * akp - s * akq;
                        a[(k, q)] = s * akp + c * akq;
                    }
                    for k in 0..n {
                        let (apk, aqk) = (a[(p, k)], a[(q, k)]);
                        a[(p, k)] = c * apk - s * aqk;
                        a[(q, k)] = s * apk + c * aqk;
                    }
                    for k in 0..n {
                        let (vkp, vkq) = (v[(k, p)], v[(k, q)]);
                        v[(k, p)] = c * vkp - s * vkq;
                        v[(k, q)] = s * vkp + c * vkq;
                    }
                }
            }
        }
        let mut order: Vec<usize> = (0..n).collect();
        order.sort_by(|&i, &j| a[(j, j)].hi().total_cmp(&a[(i, i)].hi()));
        let values = order.iter().map(|&i| a[(i, i)]).collect();
        let mut vectors = Dd::zeros(n, n);
        for (col, &i) in order.iter().enumerate() {
            for k in 0..n {
                vectors[(k, col)] = v[(k, i)];
            }
        }
        (values, vectors)
    }

    /// e^self, by scaling and squaring with a Taylor series to double-double precision.
    pub fn exp(&self) -> Dd {
        let n = self.rows;
        let norm: f64 = (0..n)
            .map(|i| (0..n).map(|j| self[(i, j)].hi().abs()).sum::<f64>())
            .fold(0.0, f64::max);
        // Scaled to a norm below 1/2, where 30 terms leave less than 1e-35.
        // Bounded: 1,100 squarings cover any finite norm (2^1024 > f64::MAX); an infinite
        // norm gives infinities, not a loop of 2^31 squarings.
        let squarings = if norm > 0.5 {
            ((libm::log2(norm / 0.5)).ceil() as i32).min(MAX_SQUARINGS)
        } else {
            0
        };
        let scaled = self.scale(dd(libm::exp2(-f64::from(squarings))));
        let (mut sum, mut term) = (Dd::identity(n), Dd::identity(n));
        for k in 1..=30 {
            term = term.mul(&scaled).scale(reciprocal(dd(f64::from(k))));
            for (s, t) in sum.v.iter_mut().zip(&term.v) {
                *s += *t;
            }
        }
        for _ in 0..squarings {
            sum = sum.mul(&sum);
        }
        sum
    }
}

impl std::ops::Index<(usize, usize)> for Dd {
    type Output = TwoFloat;
    fn index(&self, (i, j): (usize, usize)) -> &TwoFloat {
        &self.v[i * self.cols + j]
    }
}

impl std::ops::IndexMut<(usize, usize)> for Dd {
    fn index_mut(&mut self, (i, j): (usize, usize)) -> &mut TwoFloat {
        &mut self.v[i * self.cols + j]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sqrt_and_solve_keep_double_double_precision() {
        let r = sqrt(dd(2.0));
        assert!(f64::from(r * r - 2.0).abs() < 1e-30);
        let a = Dd::from_f64(&DMatrix::from_row_slice(
            3,
            3,
            &[4.0, 1.0, 0.5, 1.0, 3.0, 0.25, 0.5, 0.25, 2.0],
        ));
        let b = Dd::from_f64(&DMatrix::from_row_slice(3, 1, &[1.0, 2.0, 3.0]));
        let x = a.solve(&b).unwrap();
        let residual = a.mul(&x).sub(&b).max_abs();
        assert!(residual < 1e-30, "{residual:e}");
    }

    #[test]
    fn jacobi_diagonalises_a_symmetric_matrix() {
        let a = Dd::from_f64(&DMatrix::from_row_slice(
            3,
            3,
            &[4.0, 1.0, 0.5, 1.0, 3.0, 0.25, 0.5, 0.25, 2.0],
        ));
        let (values, v) = a.symmetric_eigen();
        let mut lambda = Dd::zeros(3, 3);
        for i in 0..3 {
            lambda[(i, i)] = values[i];
        }
        let back = v.mul(&lambda).mul(&v.transpose());
        assert!(back.sub(&a).max_abs() < 1e-29);
        assert!(values[0] > values[1] && values[1] > values[2]);
    }

    #[test]
    fn the_exponential_of_a_rotation_is_its_cosine_and_sine() {
        // e^[[0, w], [-w, 0]] = [[cos w, sin w], [-sin w, cos w]], w = 30 (squarings).
        let a = Dd::from_f64(&DMatrix::from_row_slice(2, 2, &[0.0, 30.0, -30.0, 0.0]));
        let e = a.exp();
        assert!((f64::from(e[(0, 0)]) - libm::cos(30.0)).abs() < 1e-14);
        assert!((f64::from(e[(0, 1)]) - libm::sin(30.0)).abs() < 1e-14);
        // Orthogonal to double-double precision.
        assert!(e.mul(&e.transpose()).sub(&Dd::identity(2)).max_abs() < 1e-28);
        // An infinite entry ends in a bounded time, with no finite result.
        let inf = Dd::from_f64(&DMatrix::from_row_slice(1, 1, &[f64::INFINITY]));
        assert!(!f64::from(inf.exp()[(0, 0)]).is_finite());
    }
}
