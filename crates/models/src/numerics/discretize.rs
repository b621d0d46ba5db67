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
    let augmented = Augmented::new(a, b)?;
    let (s, h_scaled) = augmented.scaling(h)?;
    let mut e = augmented.taylor(h_scaled);
    for _ in 0..s {
        e = square(&e, h)?;
    }
    augmented.rounded(&e, h)
}

/// The step matrices for h and for each of its halvings h/2, h/4, ..., h/2^count: what a
/// step size's first step precomputes for contact switches (issue 26).
///
/// Scaling and squaring reaches e^{M h} through e^{M h/2^j} for every j up to its number of
/// squarings s, from the same scaled series: those halvings are their own [`discretize`] bit
/// for bit, at the cost of a rounding each. The shorter ones (j > s, ||M|| h/2^j < 1/2) are
/// Taylor series of one matrix T = M h/2^(s+1), whose powers they share: the series of
/// T/2^k is sum_i T^i 2^-ik / i!, and scaling by 2^-ik is exact, so the powers of T are
/// computed once and each halving is a weighted sum of them. Their e^{M h/2^j} - I comes from
/// the sum without its identity term (full relative precision, where the separate
/// discretisation subtracts I from e^{M h/2^j}): they agree with it to its own rounding.
pub fn discretize_with_halvings(
    a: &DMatrix<f64>,
    b: &DVector<f64>,
    h: f64,
    count: usize,
) -> Result<(Discretization, Vec<Discretization>), DiscretizeError> {
    if !(h.is_finite() && h > 0.0) {
        return Err(DiscretizeError::BadStep(h));
    }
    let augmented = Augmented::new(a, b)?;
    let (s, h_scaled) = augmented.scaling(h)?;
    // chain[i]: the series squared i times, e^{M h 2^(i - s)}.
    let mut chain = vec![augmented.taylor(h_scaled)];
    for i in 0..s as usize {
        let next = square(&chain[i], h)?;
        chain.push(next);
    }
    let whole = augmented.rounded(&chain[s as usize], h)?;
    let mut halvings = Vec::with_capacity(count);
    // The powers of T = M piece_0 for the first halving below the scaled step (piece_0).
    let mut short: Option<(f64, Vec<DdMatrix>)> = None;
    let mut piece = h;
    for _ in 0..count {
        piece *= 0.5;
        // A step near the least double has fewer halvings than `count`: the rest underflow.
        if piece == 0.0 {
            break;
        }
        let (s_j, scaled_j) = augmented.scaling(piece)?;
        let d = if scaled_j.to_bits() == h_scaled.to_bits() && s_j <= s {
            augmented.rounded(&chain[s_j as usize], piece)?
        } else if s_j == 0 {
            let (base, powers) = short.get_or_insert_with(|| (piece, augmented.powers(piece)));
            augmented.short_step(powers, *base, piece)?
        } else {
            // Not reached for a halving (s_j = s - j once s_j > 0); kept for any rounding of
            // log2 that would say otherwise: the separate discretisation.
            let mut e = augmented.taylor(scaled_j);
            for _ in 0..s_j {
                e = square(&e, piece)?;
            }
            augmented.rounded(&e, piece)?
        };
        halvings.push(d);
    }
    Ok((whole, halvings))
}

/// The balanced augmented matrix [[A, B, 0], [0, 0, 1], [0, 0, 0]] of a model, with its
/// balancing and column norm: what every step size of the model shares.
struct Augmented {
    m: DMatrix<f64>,
    d: DVector<f64>,
    column_norm: f64,
    n: usize,
}

impl Augmented {
    fn new(a: &DMatrix<f64>, b: &DVector<f64>) -> Result<Augmented, DiscretizeError> {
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
        let column_norm = (0..k)
            .map(|j| m.column(j).iter().map(|x| x.abs()).sum::<f64>())
            .fold(0.0, f64::max);
        Ok(Augmented {
            m,
            d,
            column_norm,
            n,
        })
    }

    /// 2. The number of squarings s and the scaled step h 2^-s for h.
    fn scaling(&self, h: f64) -> Result<(i32, f64), DiscretizeError> {
        if !(h.is_finite() && h > 0.0) {
            return Err(DiscretizeError::BadStep(h));
        }
        let column_norm = self.column_norm;
        if !column_norm.is_finite() {
            return Err(DiscretizeError::Overflow { h });
        }
        // Scale to a norm of at most 1/2: s = ceil(log2(||M|| h / 0.5)). Where ||M|| h
        // overflows (h near f64::MAX), from the logarithms of the factors. Either way
        // s <= 2100, since both factors are finite: every loop below is bounded.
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
        // h 2^-s, exact: 2^-s alone may underflow, the product does not (it is about
        // 0.5 / ||M||).
        Ok((s, times_power_of_two(h, -s)))
    }

    /// M h in double-double (each product exact).
    fn times(&self, h: f64) -> DdMatrix {
        let k = self.n + 2;
        let step = TwoFloat::from(h);
        let mut t = DdMatrix {
            n: k,
            v: vec![TwoFloat::from(0.0); k * k],
        };
        for i in 0..k {
            for j in 0..k {
                t.v[i * k + j] = TwoFloat::from(self.m[(i, j)]) * step;
            }
        }
        t
    }

    /// e^{M h_scaled} in double-double, by its Taylor series (||M|| h_scaled <= 1/2).
    fn taylor(&self, h_scaled: f64) -> DdMatrix {
        let k = self.n + 2;
        let theta = self.column_norm * h_scaled;
        let t = self.times(h_scaled);

        let q = Self::degree(theta);

        // sum_{i <= q} T^i / i! by Paterson-Stockmeyer: with the powers T^0 ... T^b at hand,
        // Horner in T^b over blocks of b terms needs about q/b + b products instead of q.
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
        e
    }

    /// The series' degree for a scaled norm theta = ||M|| h <= 1/2: the remainder
    /// sum_{j > q} theta^j / j! < 2^-110.
    fn degree(theta: f64) -> usize {
        let mut q = 1usize;
        let mut term = theta;
        while term > 2f64.powi(-110) * (1.0 - theta) && q < 60 {
            q += 1;
            term *= theta / q as f64;
        }
        q
    }

    /// T^1 ... T^q for T = M h (||M|| h <= 1/2), q the degree at h.
    fn powers(&self, h: f64) -> Vec<DdMatrix> {
        let t = self.times(h);
        let q = Self::degree(self.column_norm * h);
        let mut powers = vec![t];
        for i in 1..q {
            let next = powers[i - 1].mul(&powers[0]);
            powers.push(next);
        }
        powers
    }

    /// The step matrices for h = base 2^-k from the powers of M base: e^{M h} - I =
    /// sum_{i >= 1} (M base)^i 2^-ik / i!, to the degree h needs.
    fn short_step(
        &self,
        powers: &[DdMatrix],
        base: f64,
        h: f64,
    ) -> Result<Discretization, DiscretizeError> {
        let kk = self.n + 2;
        let q = Self::degree(self.column_norm * h).min(powers.len());
        // h / base = 2^-k exactly (both are halvings of one step).
        let ratio = h / base;
        let mut increment = vec![TwoFloat::from(0.0); kk * kk];
        let (mut scale, mut factorial) = (TwoFloat::from(1.0), TwoFloat::from(1.0));
        for (i, power) in powers.iter().enumerate().take(q) {
            // ratio^(i+1) / (i+1)!, exact in its power of two (it may underflow to 0 for the
            // last terms of the shortest halvings, which are below 2^-110 of the sum then).
            scale *= ratio;
            factorial *= (i + 1) as f64;
            let c = scale / factorial;
            for (x, p) in increment.iter_mut().zip(&power.v) {
                *x += c * *p;
            }
        }
        self.rounded_increment(&increment, h)
    }

    /// 3. Undoes the balancing (exact) and rounds e = e^{M h} to f64.
    fn rounded(&self, e: &DdMatrix, h: f64) -> Result<Discretization, DiscretizeError> {
        let k = self.n + 2;
        let mut increment = e.v.clone();
        for i in 0..k {
            increment[i * k + i] -= 1.0;
        }
        self.rounded_parts(&e.v, &increment, h)
    }

    /// As `rounded`, from e^{M h} - I.
    fn rounded_increment(
        &self,
        increment: &[TwoFloat],
        h: f64,
    ) -> Result<Discretization, DiscretizeError> {
        let k = self.n + 2;
        let mut e = increment.to_vec();
        for i in 0..k {
            e[i * k + i] += 1.0;
        }
        self.rounded_parts(&e, increment, h)
    }

    /// The step matrices from e^{M h} and e^{M h} - I, balancing undone, rounded to f64.
    fn rounded_parts(
        &self,
        e: &[TwoFloat],
        increment: &[TwoFloat],
        h: f64,
    ) -> Result<Discretization, DiscretizeError> {
        let (n, k, d) = (self.n, self.n + 2, &self.d);
        let entry = |i: usize, j: usize| -> f64 { f64::from(e[i * k + j]) * (d[i] / d[j]) };
        let a_d = DMatrix::from_fn(n, n, entry);
        let a_d_minus_identity =
            DMatrix::from_fn(n, n, |i, j| f64::from(increment[i * k + j]) * (d[i] / d[j]));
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
}

/// One squaring of the scaling and squaring; an unstable design over a long step stops as
/// soon as it overflows.
fn square(e: &DdMatrix, h: f64) -> Result<DdMatrix, DiscretizeError> {
    let e = e.mul(e);
    if e.v.iter().any(|x| !x.hi().is_finite()) {
        return Err(DiscretizeError::Overflow { h });
    }
    Ok(e)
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

    /// The halvings from the squaring chain are their own discretisations bit for bit; the
    /// shorter ones, from the shared powers, agree with theirs entry by entry to 1e-13 (the
    /// separate discretisation's own rounding of e^{M h} - I near I, about 2^-106 / ||M h||,
    /// is what limits it), for a stiff model (eigenvalues from -1e9 to -1) and steps whose
    /// chains serve none, some and most of the 64 halvings.
    #[test]
    fn the_halvings_are_their_own_discretisations() {
        let a = DMatrix::from_row_slice(3, 3, &[-1e9, 2e3, 0.0, 1.0, -1e3, 5.0, 0.0, 1.0, -1.0]);
        let b = DVector::from_row_slice(&[0.0, 1.0, 2e2]);
        let augmented = Augmented::new(&a, &b).unwrap();
        for h in [1e-12, 1e-3, 0.7, 1e4] {
            let (whole, halvings) = discretize_with_halvings(&a, &b, h, 64).unwrap();
            assert_eq!(whole, discretize(&a, &b, h).unwrap(), "h = {h}");
            let s = augmented.scaling(h).unwrap().0;
            let mut piece = h;
            for (j, d) in halvings.iter().enumerate() {
                piece *= 0.5;
                let own = discretize(&a, &b, piece).unwrap();
                if (j as i32) < s {
                    assert_eq!(*d, own, "h = {h}, halving {j}");
                    continue;
                }
                assert_eq!(d.h, own.h);
                let close = |x: &DMatrix<f64>, y: &DMatrix<f64>| {
                    x.iter()
                        .zip(y.iter())
                        .all(|(p, q)| (p - q).abs() <= 1e-13 * q.abs().max(1e-300) || p == q)
                };
                assert!(
                    close(&d.a_d_minus_identity, &own.a_d_minus_identity)
                        && close(&d.a_d, &own.a_d),
                    "h = {h}, halving {j}: {} against {}",
                    d.a_d_minus_identity,
                    own.a_d_minus_identity
                );
                for (p, q) in d
                    .b_hold
                    .iter()
                    .chain(&d.b_ramp)
                    .zip(own.b_hold.iter().chain(&own.b_ramp))
                {
                    assert!(
                        (p - q).abs() <= 1e-13 * q.abs() || p == q,
                        "h = {h}, halving {j}: {p} against {q}"
                    );
                }
            }
        }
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
