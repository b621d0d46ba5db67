//! Exact discretisation of a linear model for inputs held (or ramped) over a step.
//!
//! For dx/dt = A x + B u with u(t_k + s) = u_k + s du_k (0 <= s <= h), the state at the end of
//! the step is exactly x_{k+1} = A_d x_k + B_hold u_k + B_ramp du_k with
//! A_d = e^{A h}, B_hold = int_0^h e^{A (h - s)} B ds, B_ramp = int_0^h e^{A (h - s)} B s ds.
//! All three are blocks of one matrix exponential (Van Loan, 1978):
//! exp([[A, B, 0], [0, 0, 1], [0, 0, 0]] h) = [[A_d, B_hold, B_ramp], [0, 1, h], [0, 0, 1]].
//!
//! # Why not a plain double-precision `expm`
//! Scaling and squaring computes e^{M} as (e^{M / 2^s})^{2^s} with 2^s ~ ||M||. Rounding in the
//! first factor is relative to ||M / 2^s|| ~ 1, so a slow mode whose share of M / 2^s is only
//! |lambda_slow| / ||M|| keeps about 16 - log10(||M|| / |lambda_slow|) digits. ROM 3 of the
//! paper design has eigenvalues from -8e12 to -4e-2 rad/s: with h = 1 ms, ||M h|| ~ 1e10 and a
//! double-precision Pade (nalgebra's `exp`, scipy's `expm`) keeps only about 8 digits.
//!
//! # What is done instead
//! 1. M is balanced by an exact diagonal similarity of powers of two (Parlett-Reinsch), which
//!    removes the spread caused by units (e.g. K_a ~ 1e9 N/m beside a_3 ~ 2e-5 m/rad) and
//!    leaves only the intrinsic spread of the eigenvalues.
//! 2. Scaling, a Taylor series (evaluated by Paterson-Stockmeyer) and the squarings are
//!    computed in double-double arithmetic (about 32 significant digits, the `twofloat`
//!    crate), with the Taylor degree chosen so
//!    that the truncation error is below 2^-110 of the scaled norm. Losing even 14 digits to
//!    the stiffness leaves about 18, more than the 16 that the f64 result can hold.
//! 3. The result is rounded once to f64.
//!
//! The tests compare against an independent 320-bit computation (`crates/models/tests/accuracy.rs`).

use crate::numerics::double_double::{DdMatrix, quotient};
use nalgebra::{DMatrix, DVector};
use std::fmt;
use twofloat::TwoFloat;

/// The most squarings a step can need: log2 of (the largest finite norm times the largest
/// finite step) is below 2 * 1024 + 1.
const MAX_SQUARINGS: i32 = 2050;

/// The exact step matrices for one step size.
#[derive(Clone, Debug, PartialEq)]
pub struct Discretization {
    /// The step size h [s].
    pub h: f64,
    /// e^{A h}
    pub a_d: DMatrix<f64>,
    /// e^{A h} - I, rounded once from the extended-precision result: for the slow modes
    /// e^{A h} is close to I, and this keeps the full relative precision of the difference.
    pub a_d_minus_identity: DMatrix<f64>,
    /// int_0^h e^{A (h - s)} B ds: the response to an input held over the step.
    pub b_hold: DVector<f64>,
    /// int_0^h e^{A (h - s)} B s ds: the response to an input ramp of unit slope.
    pub b_ramp: DVector<f64>,
}

/// Why a discretisation could not be computed.
#[derive(Clone, Debug, PartialEq)]
pub enum DiscretizeError {
    /// h is not a finite positive number.
    BadStep(f64),
    /// A or B holds a NaN or infinity.
    NonFiniteModel,
    /// The exact step overflows double precision (an unstable design over a long step, or a
    /// step near f64::MAX).
    Overflow { h: f64 },
}

impl fmt::Display for DiscretizeError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            DiscretizeError::BadStep(h) => {
                write!(
                    f,
                    "step size h = {h:e} s is not allowed: it must be finite and > 0"
                )
            }
            DiscretizeError::NonFiniteModel => f.write_str("the model matrices are not finite"),
            DiscretizeError::Overflow { h } => write!(
                f,
                "the state transition over h = {h:e} s overflows double precision: take \
                 shorter steps (an unstable design grows without bound over a long step, and \
                 beyond about 1e300 s the response to the input ramp, or the rounding of a \
                 barely damped mode over so many periods, does too)"
            ),
        }
    }
}

impl std::error::Error for DiscretizeError {}

/// The step matrices of dx/dt = A x + B u for the step size h.
pub fn discretize(
    a: &DMatrix<f64>,
    b: &DVector<f64>,
    h: f64,
) -> Result<Discretization, DiscretizeError> {
    if !(h.is_finite() && h > 0.0) {
        return Err(DiscretizeError::BadStep(h));
    }
    if a.iter().chain(b.iter()).any(|v| !v.is_finite()) {
        return Err(DiscretizeError::NonFiniteModel);
    }
    let n = a.nrows();
    let k = n + 2;
    let mut m = DMatrix::<f64>::zeros(k, k);
    m.view_mut((0, 0), (n, n)).copy_from(a);
    m.view_mut((0, n), (n, 1)).copy_from(b);
    m[(n, n + 1)] = 1.0;

    // 1. Exact balancing: m <- D^-1 m D with D diagonal, powers of two; bounded (nalgebra's
    // balance_parlett_reinsch loops forever once a column's squared norm overflows).
    let d = crate::numerics::balance::balance(&mut m);

    // 2. M h in double-double (each product is exact), then scaled by 2^-s (exact).
    let column_norm = (0..k)
        .map(|j| m.column(j).iter().map(|x| x.abs()).sum::<f64>())
        .fold(0.0, f64::max);
    if !column_norm.is_finite() {
        return Err(DiscretizeError::Overflow { h });
    }
    // Scale to a norm of at most 1/2: s = ceil(log2(||M|| h / 0.5)). Where ||M|| h overflows
    // (h near f64::MAX), from the logarithms of the factors. Either way s <= 2100, since
    // both factors are finite: every loop below is bounded.
    let twice_norm = column_norm * h / 0.5;
    let s = if !twice_norm.is_finite() {
        (libm::log2(column_norm) + libm::log2(h) + 1.0).ceil() as i32
    } else if twice_norm > 1.0 {
        libm::log2(twice_norm).ceil() as i32
    } else {
        0
    };
    if s > MAX_SQUARINGS {
        return Err(DiscretizeError::Overflow { h });
    }
    // h 2^-s, exact: 2^-s alone may underflow, the product does not (it is about 0.5 / ||M||).
    let h_scaled = times_power_of_two(h, -s);
    let theta = column_norm * h_scaled;
    let step = TwoFloat::from(h_scaled);
    let mut t = DdMatrix {
        n: k,
        v: vec![TwoFloat::from(0.0); k * k],
    };
    for i in 0..k {
        for j in 0..k {
            t.v[i * k + j] = TwoFloat::from(m[(i, j)]) * step;
        }
    }

    // Taylor degree: the remainder sum_{j > q} theta^j / j! < 2^-110 (theta <= 1/2).
    let mut q = 1usize;
    let mut term = theta;
    while term > 2f64.powi(-110) * (1.0 - theta) && q < 60 {
        q += 1;
        term *= theta / q as f64;
    }

    // sum_{i <= q} T^i / i! by Paterson-Stockmeyer: with the powers T^0 ... T^b at hand, Horner
    // in T^b over blocks of b terms needs about q/b + b products instead of q.
    let mut coefficients = vec![TwoFloat::from(1.0)];
    for i in 1..=q {
        let c = coefficients[i - 1] * quotient(1.0, i as f64);
        coefficients.push(c);
    }
    let b = ((q + 1) as f64).sqrt().ceil() as usize;
    let mut powers = vec![DdMatrix::identity(k), t];
    for i in 2..=b {
        let next = powers[i - 1].mul(&powers[1]);
        powers.push(next);
    }
    // B_j(T) = sum_{i < b} c_{jb + i} T^i (the last block may be shorter).
    let block = |j: usize| -> DdMatrix {
        let mut m = DdMatrix {
            n: k,
            v: vec![TwoFloat::from(0.0); k * k],
        };
        for (i, c) in coefficients.iter().enumerate().skip(j * b).take(b) {
            for (x, p) in m.v.iter_mut().zip(&powers[i - j * b].v) {
                *x += *c * *p;
            }
        }
        m
    };
    let blocks = q / b;
    let mut e = block(blocks);
    for j in (0..blocks).rev() {
        e = e.mul(&powers[b]);
        for (x, y) in e.v.iter_mut().zip(block(j).v) {
            *x += y;
        }
    }
    for _ in 0..s {
        e = e.mul(&e);
        // An unstable design over a long step: stop as soon as it overflows.
        if e.v.iter().any(|x| !x.hi().is_finite()) {
            return Err(DiscretizeError::Overflow { h });
        }
    }

    // 3. Undo the balancing (exact) and round to f64.
    let entry = |i: usize, j: usize| -> f64 { f64::from(e.v[i * k + j]) * (d[i] / d[j]) };
    let a_d = DMatrix::from_fn(n, n, entry);
    let a_d_minus_identity = DMatrix::from_fn(n, n, |i, j| {
        let x = e.v[i * k + j] - if i == j { 1.0 } else { 0.0 };
        f64::from(x) * (d[i] / d[j])
    });
    let b_hold = DVector::from_fn(n, |i, _| entry(i, n));
    let b_ramp = DVector::from_fn(n, |i, _| entry(i, n + 1));
    if a_d
        .iter()
        .chain(&b_hold)
        .chain(&b_ramp)
        .any(|v| !v.is_finite())
    {
        return Err(DiscretizeError::Overflow { h });
    }
    Ok(Discretization {
        h,
        a_d,
        a_d_minus_identity,
        b_hold,
        b_ramp,
    })
}

/// x 2^e, exact unless the result itself under- or overflows (2^e alone may be out of
/// range: |e| here reaches 2100). At most three multiplications for such e.
fn times_power_of_two(x: f64, e: i32) -> f64 {
    let (mut x, mut e) = (x, e);
    while e != 0 {
        let part = e.clamp(-1000, 1000);
        x *= 2f64.powi(part);
        e -= part;
    }
    x
}

#[cfg(test)]
mod tests {
    use super::*;

    /// An entry whose square overflows (1e200) kept nalgebra's balancing looping forever;
    /// the bounded balancing returns, and so does the step (with matrices or an error).
    #[test]
    fn an_extreme_matrix_is_discretised_in_bounded_time() {
        let (done, finished) = std::sync::mpsc::channel();
        std::thread::spawn(move || {
            let a = DMatrix::from_row_slice(2, 2, &[-1e200, 1.0, 1.0, -1.0]);
            let r = discretize(&a, &DVector::from_element(2, 1.0), 1e-3);
            done.send(r.is_ok()).unwrap();
        });
        let returned = finished.recv_timeout(std::time::Duration::from_secs(20));
        assert!(returned.is_ok(), "discretize did not return within 20 s");
    }

    #[test]
    fn scalar_decay_and_integrator() {
        // dx/dt = -2 x + u: A_d = e^{-2h}, B_hold = (1 - e^{-2h})/2,
        // B_ramp = int_0^h e^{-2(h-s)} s ds = h/2 - (1 - e^{-2h})/4.
        let h = 0.3;
        let r = discretize(
            &DMatrix::from_element(1, 1, -2.0),
            &DVector::from_element(1, 1.0),
            h,
        )
        .unwrap();
        let e = (-2.0 * h).exp();
        assert!((r.a_d[0] - e).abs() <= 1e-16);
        assert!((r.b_hold[0] - (1.0 - e) / 2.0).abs() <= 1e-16);
        assert!((r.b_ramp[0] - (h / 2.0 - (1.0 - e) / 4.0)).abs() <= 1e-16);
    }

    #[test]
    fn the_longest_steps_reach_the_steady_state() {
        // dx/dt = -2 x + u over any long step: A_d = 0, B_hold = 1/2, B_ramp = h/2 - 1/4.
        let (a, b) = (
            DMatrix::from_element(1, 1, -2.0),
            DVector::from_element(1, 1.0),
        );
        for h in [1e3, 1e300, 1e306, f64::MAX / 2.0] {
            let r = discretize(&a, &b, h).unwrap();
            assert_eq!((r.a_d[0], r.b_hold[0]), (0.0, 0.5), "h = {h:e}");
            assert!((r.b_ramp[0] - (h / 2.0 - 0.25)).abs() <= 1e-15 * h / 2.0);
        }
        // An integrator over f64::MAX: B_ramp = h^2 / 2 overflows, which is an error.
        let integrator = DMatrix::from_element(1, 1, 0.0);
        assert_eq!(
            discretize(&integrator, &b, f64::MAX),
            Err(DiscretizeError::Overflow { h: f64::MAX })
        );
    }

    #[test]
    fn scaling_by_powers_of_two_is_exact_beyond_the_range_of_2_to_the_e() {
        assert_eq!(
            times_power_of_two(f64::MAX, -2047),
            f64::MAX * 2f64.powi(-1023) * 2f64.powi(-1024)
        );
        assert_eq!(times_power_of_two(3.0, -1100), 0.0);
        assert_eq!(times_power_of_two(2f64.powi(1000), -2000), 2f64.powi(-1000));
        assert_eq!(times_power_of_two(1.5, 0), 1.5);
    }

    #[test]
    fn bad_steps_and_models_are_errors() {
        let a = DMatrix::from_element(1, 1, -1.0);
        let b = DVector::from_element(1, 1.0);
        for h in [0.0, -1.0, f64::NAN, f64::INFINITY] {
            assert!(matches!(
                discretize(&a, &b, h),
                Err(DiscretizeError::BadStep(_))
            ));
        }
        let bad = DMatrix::from_element(1, 1, f64::NAN);
        assert_eq!(
            discretize(&bad, &b, 1.0),
            Err(DiscretizeError::NonFiniteModel)
        );
        let unstable = DMatrix::from_element(1, 1, 1e3);
        assert_eq!(
            discretize(&unstable, &b, 10.0),
            Err(DiscretizeError::Overflow { h: 10.0 })
        );
    }
}
