//! The modal form of a model's wedge travel X_w: where, within a step, the pads may touch or
//! leave the disc.
//!
//! With A = V diag(lambda) V^-1, the modal amplitudes q = V^-1 x evolve independently:
//! for the input u + du t,
//! ```text
//! q_k(t) = e^{lambda_k t} q_k(0) + beta_k (u phi_1(lambda_k, t) + du phi_2(lambda_k, t)),
//! phi_1 = (e^{lambda t} - 1)/lambda,  phi_2 = (e^{lambda t} - 1 - lambda t)/lambda^2,
//! ```
//! with beta = V^-1 B, and X_w(t) = sum_k w_k q_k(t), w = c V (c: the X_w row of C). This
//! gives X_w at any time for the price of n complex exponentials, and a bound on how far
//! X_w can move within a step:
//! ```text
//! q_k(t) - q_k(0) = (e^{lambda t} - 1) a_k - beta_k du t/lambda,
//! a_k = q_k(0) + beta_k u/lambda + beta_k du/lambda^2,
//! |e^{lambda t} - 1| <= min(2, |lambda| t)      (Re lambda <= 0),
//! ```
//! which vanishes at an equilibrium (a = 0 there), so that a brake held at a steady force
//! is proven free of crossings with a few multiplications. The modal form is evaluated in
//! double precision and only decides where to look: every switch is confirmed and placed on
//! the exact solution by the stepper (`hybrid`).

use crate::brake::parameters::Pads;
use crate::brake::{MAX_ORDER, StateSpace};
use crate::numerics::balance::balance;
use nalgebra::{Complex, DMatrix, DVector};

/// A propagator kept for a step size serves step sizes within this relative difference of its
/// own (a master's jittered h); the bound's factor 1 + 1e-6 covers the difference.
pub const PROPAGATOR_TOLERANCE: f64 = 1e-9;

type C64 = Complex<f64>;

/// At most this many QR iterations for the eigenvalues (a 5 x 5 matrix needs a few dozen).
pub const SCHUR_ITERATIONS: usize = 10_000;

/// Below this |lambda t| the phi functions are summed as series (no cancellation).
const SERIES_BELOW: f64 = 1e-3;

/// Modal amplitudes in a fixed array (the first `Modal::modes` are used).
pub type Amplitudes = [C64; MAX_ORDER];

/// What a cell of length dt does to each mode (see [`Modal::propagator`]).
#[derive(Clone, Copy, Debug)]
pub struct Propagator {
    /// The length of the cell.
    pub dt: f64,
    e: [C64; MAX_ORDER],
    forced_hold: [C64; MAX_ORDER],
    forced_ramp: [C64; MAX_ORDER],
    /// min(2, |lambda| dt) for a decaying mode with |lambda| dt >= 1; else 0 (the other
    /// form of the bound is used).
    swing: [f64; MAX_ORDER],
    /// e^{|lambda| dt} for a mode with |lambda| dt < 1; else 0.
    grow: [f64; MAX_ORDER],
    /// Infinite for a growing fast mode, for which the bound does not hold.
    growing: bool,
}

/// The modal form of one mode (contact or lifted) of a model, for the X_w output.
#[derive(Clone, Debug, PartialEq)]
pub struct Modal {
    n: usize,
    lambda: Vec<C64>,
    /// Each mode's weight in X_w, times the number of modes it stands for (2 for a complex
    /// pair, of which only the one with Im lambda > 0 is kept).
    w: Vec<C64>,
    /// V^-1 (the rows of the kept modes), applied to the stepping state.
    v_inv: [[C64; MAX_ORDER]; MAX_ORDER],
    beta: Vec<C64>,
    /// The largest |Im lambda| [rad/s]: the fastest oscillation.
    pub omega_max: f64,
    /// |w|, |lambda|, |beta|, beta/lambda and beta/lambda^2 of each mode, for the bound.
    w_norm: Vec<f64>,
    lambda_norm: Vec<f64>,
    beta_norm: Vec<f64>,
    beta_by_lambda: Vec<C64>,
    beta_by_lambda2: Vec<C64>,
    beta_by_lambda_norm: Vec<f64>,
    /// The relative error allowed for in the bound (from the conditioning of V).
    slack: f64,
    /// The relative rounding of a modal sum (from the conditioning of V).
    noise: f64,
    /// How far the modal form's X_w drifts from the exact one, per unit of time and input:
    /// the residuals of its first two Markov parameters, |sum_k w_k beta_k lambda_k^j -
    /// c A^j b| (j = 0, 1), and of its rate per unit of each state, |sum_k w_k lambda_k
    /// V^-1_k - c A|. The scan takes the bias out at its start; these grow from there. In a
    /// stiff model (ROM 3 with a stiff screw: a mode near -1e15 rad/s) the slow modes' w and
    /// beta carry errors far above the rounding of the sum, because balancing scales c and b
    /// by factors that do not cancel in their products (see [`Modal::drift`]).
    forced_drift: [f64; 2],
    free_drift: [f64; MAX_ORDER],
}

/// |z|, without hypot's care for overflow (the amplitudes here are far from it): the bound
/// runs at every step. Only IEEE operations, so every platform gets the same bits (hypot,
/// which Complex::norm calls, is the platform's).
fn abs(z: C64) -> f64 {
    (z.re * z.re + z.im * z.im).sqrt()
}

/// e^z from the pure-Rust libm (Complex::exp calls the platform's exp, sin and cos, whose
/// last bits differ between glibc and MinGW).
fn exp(z: C64) -> C64 {
    let m = libm::exp(z.re);
    C64::new(m * libm::cos(z.im), m * libm::sin(z.im))
}

/// phi_1 and phi_2 of lambda t.
fn phi(lambda: C64, t: f64) -> (C64, C64) {
    let z = lambda * t;
    if abs(z) < SERIES_BELOW {
        // t (1 + z/2 + z^2/6 + z^3/24), t^2 (1/2 + z/6 + z^2/24 + z^3/120)
        let p1 = C64::new(t, 0.0) * (1.0 + z * (0.5 + z * (1.0 / 6.0 + z / 24.0)));
        let p2 = C64::new(t * t, 0.0) * (0.5 + z * (1.0 / 6.0 + z * (1.0 / 24.0 + z / 120.0)));
        (p1, p2)
    } else {
        let e = exp(z);
        ((e - 1.0) / lambda, (e - 1.0 - z) / (lambda * lambda))
    }
}

impl Modal {
    /// The modal form of `ss` for the output row `row` of C, or `None` if A is not safely
    /// diagonalisable (a defective or nearly defective A, which the brake designs here do
    /// not have).
    pub fn new(ss: &StateSpace, row: usize) -> Option<Modal> {
        let n = ss.order();
        // Balanced first (an exact similarity, A_b = D^-1 A D): the entries span 20 decades.
        let mut a = ss.a.clone();
        let d = balance(&mut a);
        // Bounded: nalgebra's own complex_eigenvalues iterates without limit, and an extreme
        // (valid) design can keep the QR iteration from converging.
        let mut eigenvalues =
            nalgebra::linalg::Schur::try_new(a.clone(), f64::EPSILON, SCHUR_ITERATIONS)?
                .complex_eigenvalues();
        let ac: DMatrix<C64> = a.map(|x| C64::new(x, 0.0));
        let scale = a.norm().max(f64::MIN_POSITIVE);
        // Each eigenpair refined by inverse iteration on A_b - sigma I: x = (A_b - sigma I)^-1 v
        // is v / (lambda - sigma) along the eigenvector, so lambda = sigma + (x^H v)/(x^H x).
        // QR leaves the slow eigenvalues of a stiff A an absolute error of eps ||A||; the
        // refinement makes them accurate to their own size.
        let mut v = DMatrix::<C64>::zeros(n, n);
        for k in 0..n {
            let mut x = DVector::<C64>::from_fn(n, |i, _| C64::new(1.0 + 0.1 * i as f64, 0.3));
            for _ in 0..4 {
                let l = eigenvalues[k];
                // A shift off the eigenvalue, so that A_b - sigma I is not singular (a
                // lifted brake has lambda = 0).
                let off = (abs(l) * 1e-9).max(scale * 1e-15);
                let sigma = l + C64::new(off, off);
                let m = &ac - DMatrix::<C64>::identity(n, n) * sigma;
                let y = m.lu().solve(&x)?;
                let norm = y.norm();
                if !(norm.is_finite() && norm > 0.0) {
                    return None;
                }
                eigenvalues[k] = sigma + y.dotc(&x) / y.dotc(&y);
                x = y / C64::new(norm, 0.0);
            }
            v.set_column(k, &x);
        }
        let v_inv_b = v.clone().try_inverse()?;
        // The decomposition must reproduce A_b.
        let lambda_diag = DMatrix::from_diagonal(&eigenvalues);
        let error = (&v * lambda_diag * &v_inv_b - &ac).norm() / scale;
        let condition = v.norm() * v_inv_b.norm();
        if !(error < 1e-9 && condition.is_finite() && condition < 1e10) {
            return None;
        }
        // Back to the stepping coordinates: x = D x_b, so q = V_b^-1 D^-1 x, w = c D V_b.
        let d_inv = DMatrix::from_diagonal(&d.map(|s| C64::new(1.0 / s, 0.0)));
        let dc = DMatrix::from_diagonal(&d.map(|s| C64::new(s, 0.0)));
        let v_inv = &v_inv_b * d_inv;
        let c: DMatrix<C64> = ss.c.rows(row, 1).map(|x| C64::new(x, 0.0));
        let w_all = c * dc * &v;
        let b: DVector<C64> = ss.b.map(|x| C64::new(x, 0.0));
        let beta_all = &v_inv * b;
        // Keep the real modes and one of each complex pair (the other is its conjugate).
        let tiny = 1e-12 * scale;
        let (mut lambda, mut w, mut beta, mut rows) = (vec![], vec![], vec![], vec![]);
        for k in 0..n {
            let l = eigenvalues[k];
            if l.im < -tiny {
                continue;
            }
            let pair = if l.im > tiny { 2.0 } else { 1.0 };
            lambda.push(l);
            w.push(w_all[(0, k)] * pair);
            beta.push(beta_all[k]);
            rows.push(k);
        }
        let mut v_inv_kept = [[C64::new(0.0, 0.0); MAX_ORDER]; MAX_ORDER];
        for (i, &r) in rows.iter().enumerate() {
            for j in 0..n {
                v_inv_kept[i][j] = v_inv[(r, j)];
            }
        }
        let omega_max = eigenvalues.iter().map(|l| l.im.abs()).fold(0.0, f64::max);
        let (forced_drift, free_drift) = drifts(ss, row, &lambda, &w, &beta, &v_inv_kept);
        let safe_div = |b: C64, l: C64| {
            if abs(l) > 0.0 {
                b / l
            } else {
                C64::new(0.0, 0.0)
            }
        };
        Some(Modal {
            n,
            w_norm: w.iter().map(|&w| abs(w)).collect(),
            lambda_norm: lambda.iter().map(|&l| abs(l)).collect(),
            beta_norm: beta.iter().map(|&b| abs(b)).collect(),
            beta_by_lambda: beta
                .iter()
                .zip(&lambda)
                .map(|(&b, &l)| safe_div(b, l))
                .collect(),
            beta_by_lambda_norm: beta
                .iter()
                .zip(&lambda)
                .map(|(&b, &l)| abs(safe_div(b, l)))
                .collect(),
            beta_by_lambda2: beta
                .iter()
                .zip(&lambda)
                .map(|(&b, &l)| safe_div(b, l * l))
                .collect(),
            lambda,
            w,
            v_inv: v_inv_kept,
            beta,
            omega_max,
            slack: 1e-6 + condition * 1e-14,
            noise: 1e-12 + condition * 1e-15,
            forced_drift,
            free_drift,
        })
    }

    /// How far the modal X_w, with its bias taken out at the start, may have drifted from
    /// the exact X_w after time s from the state z with the input u + du t: twice the
    /// residuals' first-order effect (the Taylor terms of the step and ramp responses, and
    /// the rate's error times the state).
    pub fn drift(&self, z: &[f64], u: f64, du: f64, s: f64) -> f64 {
        let [r0, r1] = self.forced_drift;
        let (u, du) = (u.abs(), du.abs());
        let forced =
            r0 * (u * s + du * s * s / 2.0) + r1 * (u * s * s / 2.0 + du * s * s * s / 6.0);
        let free: f64 = self
            .free_drift
            .iter()
            .zip(z)
            .map(|(r, x)| r * x.abs())
            .sum::<f64>()
            * s;
        2.0 * (forced + free)
    }

    /// The modal amplitudes of a state in the stepping coordinates.
    fn amplitudes_into(&self, z: &[f64], q: &mut [C64; MAX_ORDER]) {
        for (qk, row) in q.iter_mut().zip(&self.v_inv).take(self.lambda.len()) {
            *qk = row
                .iter()
                .zip(z)
                .take(self.n)
                .fold(C64::new(0.0, 0.0), |acc, (v, &x)| acc + v * x);
        }
    }

    /// No crossing to the other side is possible if X_w = s cannot move by `reach` onto
    /// it (at rest at X_w = 0, in contact, the reach is 0: the pads stay).
    pub fn clear(s: f64, reach: f64, pads: Pads) -> bool {
        match pads {
            Pads::Contact => s - reach >= 0.0,
            Pads::Lifted => s + reach < 0.0,
        }
    }

    /// Whether the bound leaves a crossing possible within the propagator's dt from the
    /// stepping state z with the input u + du t (allocates nothing: it runs at every step;
    /// the propagator is the caller's, kept per step size).
    pub fn may_cross(&self, z: &[f64], u: f64, du: f64, p: &Propagator, pads: Pads) -> bool {
        let q = self.amplitudes_array(z);
        let q = &q[..self.lambda.len()];
        !Modal::clear(self.travel(q), self.reach_with(q, u, du, p), pads)
    }

    /// The propagator over dt: e^{lambda dt}, phi_1 and phi_2 of each mode, so that a scan
    /// steps the amplitudes through equal cells with multiplications only.
    pub fn propagator(&self, dt: f64) -> Propagator {
        let mut p = Propagator {
            dt,
            e: [C64::new(0.0, 0.0); MAX_ORDER],
            forced_hold: [C64::new(0.0, 0.0); MAX_ORDER],
            forced_ramp: [C64::new(0.0, 0.0); MAX_ORDER],
            swing: [0.0; MAX_ORDER],
            grow: [0.0; MAX_ORDER],
            growing: false,
        };
        for k in 0..self.lambda.len() {
            let l = self.lambda[k];
            let (p1, p2) = phi(l, dt);
            p.e[k] = exp(l * dt);
            p.forced_hold[k] = self.beta[k] * p1;
            p.forced_ramp[k] = self.beta[k] * p2;
            let lh = abs(l) * dt;
            if lh < 1.0 {
                p.grow[k] = libm::exp(lh);
            } else if l.re <= 0.0 {
                p.swing[k] = lh.min(2.0);
            } else {
                p.growing = true;
            }
        }
        p
    }

    /// Steps amplitudes by a propagator's dt, for the input u + du t from the cell's start.
    pub fn propagate(&self, q: &mut Amplitudes, p: &Propagator, u: f64, du: f64) {
        for (k, qk) in q.iter_mut().enumerate().take(self.lambda.len()) {
            *qk = p.e[k] * *qk + p.forced_hold[k] * u + p.forced_ramp[k] * du;
        }
    }

    /// The amplitudes of a state in a fixed array.
    pub fn amplitudes_array(&self, z: &[f64]) -> Amplitudes {
        let mut q = [C64::new(0.0, 0.0); MAX_ORDER];
        self.amplitudes_into(z, &mut q);
        q
    }

    /// The number of modes kept (a complex pair counts once).
    pub fn modes(&self) -> usize {
        self.lambda.len()
    }

    /// X_w t after amplitudes q, for the input u + du t (allocates nothing).
    pub fn travel_after(&self, q: &[C64], u: f64, du: f64, t: f64) -> f64 {
        q.iter()
            .enumerate()
            .map(|(k, &qk)| {
                let (p1, p2) = phi(self.lambda[k], t);
                let qt = exp(self.lambda[k] * t) * qk + self.beta[k] * (p1 * u + p2 * du);
                (qt * self.w[k]).re
            })
            .sum()
    }

    /// X_w for modal amplitudes q.
    pub fn travel(&self, q: &[C64]) -> f64 {
        q.iter().zip(&self.w).map(|(q, w)| (q * w).re).sum()
    }

    /// X_w for modal amplitudes q, and how far from the exact X_w it may be: the rounding of
    /// the modal sum, whose terms can be far larger than their sum.
    pub fn travel_and_noise(&self, q: &[C64]) -> (f64, f64) {
        let (mut sum, mut size) = (0.0, 0.0);
        for (q, w) in q.iter().zip(&self.w) {
            let term = q * w;
            sum += term.re;
            size += abs(term);
        }
        (sum, size * self.noise)
    }

    /// A bound on |X_w(t) - X_w(0)| for t in [0, p.dt], starting from amplitudes q with the
    /// input u + du t; infinite where the modal bound does not hold (a growing mode). The
    /// propagator holds the bound's factors for its dt, computed once.
    pub fn reach_with(&self, q: &[C64], u: f64, du: f64, p: &Propagator) -> f64 {
        if p.growing {
            return f64::INFINITY;
        }
        let h = p.dt;
        let mut bound = 0.0;
        let mut size = 0.0;
        for (k, qk) in q.iter().enumerate() {
            let weight = self.w_norm[k];
            let qn = abs(*qk);
            size += weight * qn;
            let move_k = if p.swing[k] == 0.0 {
                // |e^{lt} - 1| <= |l| t e^{|l| t}, |phi_1| <= t e^{|l| t}, |phi_2| <= t^2 e^{|l| t}/2
                let lh = self.lambda_norm[k] * h;
                p.grow[k] * self.beta_norm[k] * (h * u.abs() + 0.5 * h * h * du.abs())
                    + p.grow[k] * lh * qn
            } else {
                let a = qk + self.beta_by_lambda[k] * u + self.beta_by_lambda2[k] * du;
                p.swing[k] * abs(a) + self.beta_by_lambda_norm[k] * du.abs() * h
            };
            bound += weight * move_k;
        }
        bound * (1.0 + 1e-6) + self.slack * size
    }
}

/// The modal form's residuals for [`Modal::drift`]: its first two Markov parameters of X_w
/// against c b and c A b, and its rate row against c A (all in the stepping coordinates;
/// c b is exact where c and b do not overlap, c A's own rounding counts once more).
fn drifts(
    ss: &StateSpace,
    row: usize,
    lambda: &[C64],
    w: &[C64],
    beta: &[C64],
    v_inv: &[[C64; MAX_ORDER]; MAX_ORDER],
) -> ([f64; 2], [f64; MAX_ORDER]) {
    let n = ss.order();
    let c = ss.c.row(row);
    let ca = c * &ss.a;
    let exact = [(c * &ss.b)[0], (&ca * &ss.b)[0]];
    let mut forced = [0.0; 2];
    for (j, (f, e)) in forced.iter_mut().zip(exact).enumerate() {
        let modal: f64 = (0..lambda.len())
            .map(|k| (w[k] * beta[k] * lambda[k].powu(j as u32)).re)
            .sum();
        *f = (modal - e).abs();
    }
    let mut free = [0.0; MAX_ORDER];
    for (i, f) in free.iter_mut().enumerate().take(n) {
        let modal: f64 = (0..lambda.len())
            .map(|k| (w[k] * lambda[k] * v_inv[k][i]).re)
            .sum();
        *f = (modal - ca[i]).abs();
    }
    (forced, free)
}
