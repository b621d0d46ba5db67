//! A linear model's response to a held input, stepped exactly in double-double: each step
//! length's e^([A B; 0 0] h) once, then x <- Phi x + Gamma u. In double precision the error of
//! an order-3 balanced model (2.4e-9 N of a 35 kN force) would drown in the rounding of the
//! force itself (its ulp is 7e-12 N, summed over 2000 steps).

use super::balanced::DdModel;
use super::dd_matrix::Dd;
use twofloat::TwoFloat;

/// The first `p` outputs at t = 0 and after each step of `lengths` [s], under the input `u`
/// held from t = 0 on, from rest: one row per output, y = C x + D u.
pub fn step_response(m: &DdModel, lengths: &[f64], u: f64, p: usize) -> Vec<Vec<TwoFloat>> {
    let n = m.order();
    let p = p.min(m.c.rows);
    let c: Vec<D2> = m.c.v.iter().map(|x| D2::of(*x)).collect();
    let du: Vec<D2> = (0..p).map(|i| D2::of(m.d[(i, 0)] * u)).collect();
    // Each step length's Phi and Gamma u (a schedule has one or two lengths).
    let mut cache: Vec<(f64, Vec<D2>, Vec<D2>)> = Vec::new();
    let mut x = vec![D2::ZERO; n];
    let mut next = vec![D2::ZERO; n];
    let mut out = vec![Vec::with_capacity(lengths.len() + 1); p];
    let sample = |x: &[D2], out: &mut Vec<Vec<TwoFloat>>| {
        for (i, row) in out.iter_mut().enumerate() {
            let y = (0..n).fold(du[i], |acc, j| acc.add(c[i * m.c.cols + j].mul(x[j])));
            row.push(TwoFloat::new_add(y.hi, y.lo));
        }
    };
    sample(&x, &mut out);
    for &h in lengths {
        if !cache.iter().any(|(len, _, _)| *len == h) {
            let mut aug = Dd::zeros(n + 1, n + 1);
            for i in 0..n {
                for j in 0..n {
                    aug[(i, j)] = m.a[(i, j)] * h;
                }
                aug[(i, n)] = m.b[(i, 0)] * h;
            }
            let e = aug.exp();
            let phi = (0..n * n).map(|k| D2::of(e[(k / n, k % n)])).collect();
            let gamma = (0..n).map(|i| D2::of(e[(i, n)] * u)).collect();
            cache.push((h, phi, gamma));
        }
        let (_, phi, gamma) = cache
            .iter()
            .find(|(len, _, _)| *len == h)
            .expect("cached above");
        for i in 0..n {
            next[i] = (0..n).fold(gamma[i], |acc, j| acc.add(phi[i * n + j].mul(x[j])));
        }
        std::mem::swap(&mut x, &mut next);
        sample(&x, &mut out);
    }
    out
}

/// A double-double of the inner loop: Dekker's exact product by splitting, with no call to
/// `fma` (twofloat's product calls it, which without the CPU feature enabled at compile time
/// is a library call: three times slower here).
#[derive(Clone, Copy)]
struct D2 {
    hi: f64,
    lo: f64,
}

impl D2 {
    const ZERO: D2 = D2 { hi: 0.0, lo: 0.0 };

    fn of(x: TwoFloat) -> D2 {
        D2 {
            hi: x.hi(),
            lo: x.lo(),
        }
    }

    #[inline]
    fn two_sum(a: f64, b: f64) -> (f64, f64) {
        let s = a + b;
        let bb = s - a;
        (s, (a - (s - bb)) + (b - bb))
    }

    #[inline]
    fn quick(a: f64, b: f64) -> D2 {
        let s = a + b;
        D2 {
            hi: s,
            lo: b - (s - a),
        }
    }

    #[inline]
    fn split(a: f64) -> (f64, f64) {
        let t = 134_217_729.0 * a;
        let hi = t - (t - a);
        (hi, a - hi)
    }

    #[inline]
    fn mul(self, o: D2) -> D2 {
        let p = self.hi * o.hi;
        let (ah, al) = D2::split(self.hi);
        let (bh, bl) = D2::split(o.hi);
        let e = ((ah * bh - p) + ah * bl + al * bh) + al * bl;
        D2::quick(p, e + (self.hi * o.lo + self.lo * o.hi))
    }

    /// The sum, with its error relative to the larger term (Dekker's: cancellation keeps it
    /// at 1e-32 of the terms, which is all a state update needs; the IEEE-style sum would
    /// keep it relative to the result at twice the cost).
    #[inline]
    fn add(self, o: D2) -> D2 {
        let (s, e) = D2::two_sum(self.hi, o.hi);
        D2::quick(s, e + self.lo + o.lo)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::DMatrix;

    /// x' = -x + u, y = x: y(t) = 1 - e^-t after 1000 steps, as the closed form in doubles.
    #[test]
    fn a_first_order_lag_follows_its_closed_form() {
        let m = DdModel::from_f64(
            &DMatrix::from_row_slice(1, 1, &[-1.0]),
            &DMatrix::from_row_slice(1, 1, &[1.0]),
            &DMatrix::from_row_slice(1, 1, &[1.0]),
            &DMatrix::from_row_slice(1, 1, &[0.0]),
        );
        let y = step_response(&m, &[1e-3; 1000], 1.0, 1);
        let exact = TwoFloat::from(1.0 - libm::exp(-1.0));
        assert!(f64::from(y[0][1000] - exact).abs() < 1e-15);
        assert_eq!(f64::from(y[0][0]), 0.0);
    }
}

#[cfg(test)]
mod kernel {
    use super::D2;
    use twofloat::TwoFloat;

    /// The inner loop's product and sum agree with twofloat's to double-double precision
    /// (the sum relative to its larger term).
    #[test]
    fn products_and_sums_are_double_double() {
        let (a, b) = (
            TwoFloat::from(1.0) / 3.0,
            TwoFloat::from(2.0f64.sqrt()) + 1e-17,
        );
        for (x, y) in [(a, b), (b, -a), (a * 1e9, b * 1e-7)] {
            let p = D2::of(x).mul(D2::of(y));
            let s = D2::of(x).add(D2::of(y));
            let (p2, s2) = (x * y, x + y);
            assert!((TwoFloat::new_add(p.hi, p.lo) - p2).abs() <= p2.abs() * 1e-31);
            let larger = x.abs().max(y.abs());
            assert!((TwoFloat::new_add(s.hi, s.lo) - s2).abs() <= larger * 1e-31);
        }
    }
}
