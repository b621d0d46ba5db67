//! Double-double arithmetic (about 32 significant digits): `twofloat`'s numbers, with the
//! accurate division twofloat 0.8 lacks, complex numbers and square matrices of them, and the
//! two-sum that keeps the steppers' states as hi + lo.
//!
//! twofloat 0.8's division of two TwoFloats computes its residual 1 - d q without a fused
//! multiply-add, which rounds it to 0: its quotients are only as accurate as a double's.
//! [`quotient`] (of two doubles) and [`reciprocal`] (of a double-double) are accurate to
//! double-double; nothing here divides by `/`.

use nalgebra::Complex;
use std::ops::{Add, Div, Mul, Sub};
use twofloat::TwoFloat;

/// a / b to double-double precision, for doubles a and b (twofloat's exact `new_div`).
pub fn quotient(a: f64, b: f64) -> TwoFloat {
    TwoFloat::new_div(a, b)
}

/// (hi, lo) + d in double-double: a two-sum, then renormalised so that |lo| <= ulp(hi) / 2.
#[inline]
pub fn add(hi: f64, lo: f64, d: f64) -> (f64, f64) {
    let s = hi + d;
    let b = s - hi;
    let err = (hi - (s - b)) + (d - b);
    let l = lo + err;
    let h = s + l;
    (h, l - (h - s))
}

/// A dense square matrix of double-doubles, row-major.
pub struct DdMatrix {
    pub n: usize,
    pub v: Vec<TwoFloat>,
}

impl DdMatrix {
    pub fn identity(n: usize) -> Self {
        let mut v = vec![TwoFloat::from(0.0); n * n];
        for i in 0..n {
            v[i * n + i] = TwoFloat::from(1.0);
        }
        DdMatrix { n, v }
    }

    pub fn mul(&self, other: &DdMatrix) -> DdMatrix {
        let n = self.n;
        let mut v = vec![TwoFloat::from(0.0); n * n];
        for i in 0..n {
            for k in 0..n {
                let a = self.v[i * n + k];
                if a == 0.0 {
                    continue;
                }
                for j in 0..n {
                    v[i * n + j] += a * other.v[k * n + j];
                }
            }
        }
        DdMatrix { n, v }
    }
}

/// A complex number in double-double arithmetic.
#[derive(Clone, Copy, Debug)]
pub struct DdComplex {
    pub re: TwoFloat,
    pub im: TwoFloat,
}

impl DdComplex {
    pub fn real(x: f64) -> Self {
        DdComplex {
            re: TwoFloat::from(x),
            im: TwoFloat::from(0.0),
        }
    }

    /// |z|^2 in double precision: enough to choose a pivot.
    pub fn norm_sqr(self) -> f64 {
        let (re, im) = (f64::from(self.re), f64::from(self.im));
        re * re + im * im
    }

    pub fn to_f64(self) -> Complex<f64> {
        Complex::new(f64::from(self.re), f64::from(self.im))
    }
}

impl Add for DdComplex {
    type Output = Self;
    fn add(self, o: Self) -> Self {
        DdComplex {
            re: self.re + o.re,
            im: self.im + o.im,
        }
    }
}

impl Sub for DdComplex {
    type Output = Self;
    fn sub(self, o: Self) -> Self {
        DdComplex {
            re: self.re - o.re,
            im: self.im - o.im,
        }
    }
}

impl Mul for DdComplex {
    type Output = Self;
    fn mul(self, o: Self) -> Self {
        DdComplex {
            re: self.re * o.re - self.im * o.im,
            im: self.re * o.im + self.im * o.re,
        }
    }
}

impl Div for DdComplex {
    type Output = Self;
    fn div(self, o: Self) -> Self {
        let r = reciprocal(o.re * o.re + o.im * o.im);
        DdComplex {
            re: (self.re * o.re + self.im * o.im) * r,
            im: (self.im * o.re - self.re * o.im) * r,
        }
    }
}

/// 1/d to double-double precision: one Newton step q + q (1 - d q) from the double
/// reciprocal q.
pub fn reciprocal(d: TwoFloat) -> TwoFloat {
    let q = TwoFloat::from(1.0 / d.hi());
    q + q * (TwoFloat::from(1.0) - d * q)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The reciprocal, and so the division, and the quotient keep double-double precision.
    #[test]
    fn reciprocal_is_double_double() {
        for d in [3.0, 7.0, 1e-9 / 3.0, 2.5e9] {
            let d = TwoFloat::from(d);
            let residual = f64::from(reciprocal(d) * d - TwoFloat::from(1.0));
            assert!(residual.abs() < 1e-30, "{d:?}: {residual:e}");
        }
    }

    #[test]
    fn quotient_is_double_double() {
        for (a, b) in [(1.0, 3.0), (1.0, 7.0), (2.0, 1e-9 / 3.0)] {
            let residual = f64::from(quotient(a, b) * TwoFloat::from(b) - TwoFloat::from(a));
            assert!(residual.abs() < 1e-30 * a, "{a} / {b}: {residual:e}");
        }
    }

    /// The two-sum loses nothing: hi + lo is the exact sum while it is representable.
    #[test]
    fn add_is_exact() {
        let (hi, lo) = add(1.0, 0.0, 1e-20);
        assert_eq!((hi, lo), (1.0, 1e-20));
        let (hi, lo) = add(hi, lo, -1.0);
        assert_eq!((hi, lo), (1e-20, 0.0));
        let (hi, lo) = add(3.0, 2f64.powi(-60), 2f64.powi(-53));
        assert_eq!(hi, 3.0);
        assert_eq!(lo, 2f64.powi(-53) + 2f64.powi(-60));
    }
}
