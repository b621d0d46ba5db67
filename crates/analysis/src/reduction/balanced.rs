//! Balanced realisation by the square-root method, in double-double arithmetic: the
//! Gramians (Lyapunov equations solved as one Kronecker system), their square roots from the
//! symmetric eigenproblem, the Hankel singular values, and the balanced truncation (BT) and
//! singular perturbation approximation (SPA, balanced residualisation) of each order.
//!
//! Why double-double: the wedge's nearly undamped resonance (poles about -1.6e-4 +- 5.0e4j
//! rad/s for the paper design) makes the Lyapunov equations ill-conditioned (sep(A, -A^T) is
//! twice the resonance's damping, 3e-4 rad/s, against entries of 5e4 and more), and its two
//! Hankel singular values, 0.0226 N/V, are 1.4e6 times smaller than the largest: float64
//! libraries get them wrong by a factor of up to 8 (scipy 0.189, python-control and pyMOR
//! 0.13); here they agree with 50-digit mpmath (tests/python/test_reduction.py).

use super::dd_matrix::{Dd, dd, sqrt};
use ewb_models::numerics::double_double::reciprocal;
use nalgebra::DMatrix;
use twofloat::TwoFloat;

/// A linear model y = C x + D u with one input, in double-double.
#[derive(Clone, Debug)]
pub struct DdModel {
    pub a: Dd,
    /// n x 1.
    pub b: Dd,
    /// p x n.
    pub c: Dd,
    /// p x 1.
    pub d: Dd,
}

impl DdModel {
    pub fn from_f64(
        a: &DMatrix<f64>,
        b: &DMatrix<f64>,
        c: &DMatrix<f64>,
        d: &DMatrix<f64>,
    ) -> Self {
        DdModel {
            a: Dd::from_f64(a),
            b: Dd::from_f64(b),
            c: Dd::from_f64(c),
            d: Dd::from_f64(d),
        }
    }

    pub fn order(&self) -> usize {
        self.a.rows
    }
}

/// The balanced realisation of a model and its Hankel singular values (descending).
pub struct Balanced {
    pub model: DdModel,
    pub hsv: Vec<TwoFloat>,
}

/// The reduction methods.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Method {
    /// Balanced truncation: the first r balanced states, D kept.
    Truncation,
    /// Singular perturbation approximation: the discarded states at their steady state,
    /// which keeps the DC gain and adds a feed-through.
    Residualisation,
}

impl Method {
    pub fn name(self) -> &'static str {
        match self {
            Method::Truncation => "bt",
            Method::Residualisation => "spa",
        }
    }
}

/// X with A X + X A^T + R = 0 (R symmetric), as one n^2 x n^2 system; None if singular.
fn lyapunov(a: &Dd, r: &Dd) -> Option<Dd> {
    let n = a.rows;
    let mut m = Dd::zeros(n * n, n * n);
    let mut rhs = Dd::zeros(n * n, 1);
    for i in 0..n {
        for j in 0..n {
            let row = i * n + j;
            for k in 0..n {
                // (A X)_ij = sum_k A_ik X_kj; (X A^T)_ij = sum_k X_ik A_jk.
                m[(row, k * n + j)] += a[(i, k)];
                m[(row, i * n + k)] += a[(j, k)];
            }
            rhs[(row, 0)] = -r[(i, j)];
        }
    }
    let x = m.solve(&rhs)?;
    let mut out = Dd::zeros(n, n);
    for i in 0..n {
        for j in 0..n {
            out[(i, j)] = (x[(i * n + j, 0)] + x[(j * n + i, 0)]) * 0.5;
        }
    }
    Some(out)
}

/// A square root L (L L^T = X) of a symmetric positive semidefinite X, from its
/// eigenvectors; negative rounding of zero eigenvalues counts as zero.
fn root(x: &Dd) -> Dd {
    let (values, vectors) = x.symmetric_eigen();
    let mut l = vectors;
    for (j, v) in values.iter().enumerate() {
        let s = if *v > 0.0 { sqrt(*v) } else { dd(0.0) };
        for i in 0..l.rows {
            l[(i, j)] *= s;
        }
    }
    l
}

/// Balances a stable, minimal model (square-root method: P = Lc Lc^T, Q = Lo Lo^T,
/// Lo^T Lc = U S V^T, T = Lc V S^-1/2, T^-1 = S^-1/2 U^T Lo^T).
pub fn balance(m: &DdModel) -> Result<Balanced, String> {
    let (a, b, c) = (&m.a, &m.b, &m.c);
    let p = lyapunov(a, &b.mul(&b.transpose())).ok_or(
        "the controllability Gramian's Lyapunov equation is singular (A has eigenvalues \
                summing to zero: not stable)",
    )?;
    let q = lyapunov(&a.transpose(), &c.transpose().mul(c))
        .ok_or("the observability Gramian's Lyapunov equation is singular (A is not stable)")?;
    let (lc, lo) = (root(&p), root(&q));
    let h = lo.transpose().mul(&lc);
    // The SVD of H from the eigenproblem of H^T H: squaring the condition number (1e12 here)
    // is harmless in 32 digits.
    let (s2, v) = h.transpose().mul(&h).symmetric_eigen();
    let n = m.order();
    let hsv: Vec<TwoFloat> = s2
        .iter()
        .map(|x| if *x > 0.0 { sqrt(*x) } else { dd(0.0) })
        .collect();
    if hsv[n - 1].hi() <= 1e-24 * hsv[0].hi() {
        return Err(format!(
            "the model is not minimal (a Hankel singular value of {:e} against {:e}): nothing \
             to balance",
            hsv[n - 1].hi(),
            hsv[0].hi()
        ));
    }
    let mut t = lc.mul(&v);
    let mut u = h.mul(&v);
    for j in 0..n {
        let inv = reciprocal(hsv[j]);
        let inv_root = reciprocal(sqrt(hsv[j]));
        for i in 0..n {
            t[(i, j)] *= inv_root;
            u[(i, j)] *= inv;
        }
    }
    let mut t_inv = u.transpose().mul(&lo.transpose());
    for i in 0..n {
        let inv_root = reciprocal(sqrt(hsv[i]));
        for j in 0..n {
            t_inv[(i, j)] *= inv_root;
        }
    }
    let model = DdModel {
        a: t_inv.mul(a).mul(&t),
        b: t_inv.mul(b),
        c: c.mul(&t),
        d: m.d.clone(),
    };
    Ok(Balanced { model, hsv })
}

impl Balanced {
    /// The reduced model of order r (1 <= r < n) by `method`; None if SPA's A22 is singular.
    pub fn reduce(&self, r: usize, method: Method) -> Option<DdModel> {
        let m = &self.model;
        let n = m.order();
        let p = m.c.rows;
        let (a11, b1, c1) = (
            m.a.block(0..r, 0..r),
            m.b.block(0..r, 0..1),
            m.c.block(0..p, 0..r),
        );
        match method {
            Method::Truncation => Some(DdModel {
                a: a11,
                b: b1,
                c: c1,
                d: m.d.clone(),
            }),
            Method::Residualisation => {
                let (a12, a21, a22) = (
                    m.a.block(0..r, r..n),
                    m.a.block(r..n, 0..r),
                    m.a.block(r..n, r..n),
                );
                let (b2, c2) = (m.b.block(r..n, 0..1), m.c.block(0..p, r..n));
                let xa = a22.solve(&a21)?;
                let xb = a22.solve(&b2)?;
                Some(DdModel {
                    a: a11.sub(&a12.mul(&xa)),
                    b: b1.sub(&a12.mul(&xb)),
                    c: c1.sub(&c2.mul(&xa)),
                    d: m.d.sub(&c2.mul(&xb)),
                })
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A two-state model whose Gramians are known in closed form: for A = diag(-1, -2),
    /// B = C^T = (1, 1), P = Q = [[1/2, 1/3], [1/3, 1/4]], so the HSVs are P's eigenvalues.
    #[test]
    fn the_hankel_singular_values_of_a_closed_form_case() {
        let m = DdModel::from_f64(
            &DMatrix::from_row_slice(2, 2, &[-1.0, 0.0, 0.0, -2.0]),
            &DMatrix::from_row_slice(2, 1, &[1.0, 1.0]),
            &DMatrix::from_row_slice(1, 2, &[1.0, 1.0]),
            &DMatrix::from_row_slice(1, 1, &[0.0]),
        );
        let b = balance(&m).unwrap();
        // Eigenvalues of [[1/2, 1/3], [1/3, 1/4]]: (3/4 +- sqrt(1/16 + 4/9)) / 2.
        let root = (1.0f64 / 16.0 + 4.0 / 9.0).sqrt();
        let want = [(0.75 + root) / 2.0, (0.75 - root) / 2.0];
        for (got, want) in b.hsv.iter().zip(want) {
            // The f64 closed form loses 2 digits to cancellation in the smaller one.
            assert!(
                (f64::from(*got) - want).abs() < 1e-14 * want,
                "{got:?} {want}"
            );
        }
        // Balanced: both Gramians equal diag(hsv).
        let p = lyapunov(&b.model.a, &b.model.b.mul(&b.model.b.transpose())).unwrap();
        let q = lyapunov(
            &b.model.a.transpose(),
            &b.model.c.transpose().mul(&b.model.c),
        )
        .unwrap();
        for i in 0..2 {
            for j in 0..2 {
                let want = if i == j { f64::from(b.hsv[i]) } else { 0.0 };
                assert!((f64::from(p[(i, j)]) - want).abs() < 1e-28);
                assert!((f64::from(q[(i, j)]) - want).abs() < 1e-28);
            }
        }
        // SPA keeps the DC gain: C A^-1 B = -(1 + 1/2).
        let spa = b.reduce(1, Method::Residualisation).unwrap();
        let dc = spa.d[(0, 0)] - spa.c.mul(&spa.a.solve(&spa.b).unwrap())[(0, 0)];
        assert!((f64::from(dc) - 1.5).abs() < 1e-28);
    }
}
