//! An independent extended-precision reference (320-bit floats, matrix exponential by
//! plain Taylor series) and the test designs.
// Dense matrix arithmetic reads best with index loops.
#![allow(clippy::needless_range_loop)]

use dashu_float::FBig;
use dashu_float::round::mode::HalfEven;
use ewb_models::{Actuation, Parameters, StateSpace};

pub type Big = FBig<HalfEven>;

/// Working precision of the reference: 320 bits, about 96 significant digits.
pub const BITS: usize = 320;

pub fn big(x: f64) -> Big {
    Big::try_from(x)
        .expect("finite")
        .with_precision(BITS)
        .value()
}

pub fn to_f64(x: &Big) -> f64 {
    x.to_f64().value()
}

/// A dense square matrix of 320-bit floats.
#[derive(Clone)]
pub struct BigMatrix {
    pub n: usize,
    pub v: Vec<Big>,
}

impl BigMatrix {
    pub fn zeros(n: usize) -> Self {
        BigMatrix {
            n,
            v: vec![big(0.0); n * n],
        }
    }
    pub fn identity(n: usize) -> Self {
        let mut m = Self::zeros(n);
        for i in 0..n {
            m.v[i * n + i] = big(1.0);
        }
        m
    }
    pub fn at(&self, i: usize, j: usize) -> &Big {
        &self.v[i * self.n + j]
    }
    pub fn mul(&self, o: &BigMatrix) -> BigMatrix {
        let n = self.n;
        let mut r = Self::zeros(n);
        for i in 0..n {
            for j in 0..n {
                let mut acc = big(0.0);
                for k in 0..n {
                    acc += &self.v[i * n + k] * &o.v[k * n + j];
                }
                r.v[i * n + j] = acc;
            }
        }
        r
    }
    fn max_abs_col_sum(&self) -> f64 {
        (0..self.n)
            .map(|j| {
                (0..self.n)
                    .map(|i| to_f64(self.at(i, j)).abs())
                    .sum::<f64>()
            })
            .fold(0.0, f64::max)
    }
}

/// e^M by a plain Taylor series with scaling and squaring, all in 320-bit arithmetic
/// (no balancing, no shortcuts): a slow, simple method, independent of `ewb::discretize`.
pub fn expm(m: &BigMatrix) -> BigMatrix {
    let norm = m.max_abs_col_sum();
    let s = if norm > 0.25 {
        (norm / 0.25).log2().ceil() as i32
    } else {
        0
    };
    let scale = big(2f64.powi(-s));
    let t = BigMatrix {
        n: m.n,
        v: m.v.iter().map(|x| x * &scale).collect(),
    };
    // sum_{j <= 80} T^j / j!: the remainder is below 0.25^81 / 81! ~ 1e-170.
    let mut e = BigMatrix::identity(m.n);
    let mut term = BigMatrix::identity(m.n);
    for j in 1..=80 {
        term = term.mul(&t);
        let inv = big(1.0) / big(f64::from(j));
        for x in &mut term.v {
            *x = &*x * &inv;
        }
        for (a, b) in e.v.iter_mut().zip(&term.v) {
            *a = &*a + b;
        }
    }
    for _ in 0..s {
        e = e.mul(&e);
    }
    e
}

/// The exact step matrices (A_d, B_hold, B_ramp) of a model in 320-bit arithmetic, from the
/// same f64 matrices the library uses.
pub struct BigStep {
    pub n: usize,
    pub a_d: Vec<Vec<Big>>,
    pub b_hold: Vec<Big>,
    pub b_ramp: Vec<Big>,
}

pub fn big_step(ss: &StateSpace, h: f64) -> BigStep {
    let n = ss.order();
    let k = n + 2;
    let hb = big(h);
    let mut m = BigMatrix::zeros(k);
    for i in 0..n {
        for j in 0..n {
            m.v[i * k + j] = big(ss.a[(i, j)]) * &hb;
        }
        m.v[i * k + n] = big(ss.b[i]) * &hb;
    }
    m.v[n * k + n + 1] = hb.clone();
    let e = expm(&m);
    BigStep {
        n,
        a_d: (0..n)
            .map(|i| (0..n).map(|j| e.at(i, j).clone()).collect())
            .collect(),
        b_hold: (0..n).map(|i| e.at(i, n).clone()).collect(),
        b_ramp: (0..n).map(|i| e.at(i, n + 1).clone()).collect(),
    }
}

impl BigStep {
    /// One exact step in 320 bits: A_d x + B_hold u + B_ramp du.
    pub fn advance(&self, x: &[Big], u: f64, du: f64) -> Vec<Big> {
        let (u, du) = (big(u), big(du));
        (0..self.n)
            .map(|i| {
                let mut acc = &self.b_hold[i] * &u + &self.b_ramp[i] * &du;
                for (a, xj) in self.a_d[i].iter().zip(x) {
                    acc += a * xj;
                }
                acc
            })
            .collect()
    }
}

/// Output `out` (without feed-through) of a state, rounded from 320 bits.
pub fn big_output(ss: &StateSpace, out: usize, x: &[Big]) -> f64 {
    to_f64(
        &x.iter()
            .enumerate()
            .fold(big(0.0), |acc, (j, xj)| acc + big(ss.c[(out, j)]) * xj),
    )
}

/// Output `out` of the response to the voltage u held from t = 0 (x(0) = 0), sampled after
/// each of `steps` steps of h, computed with 320-bit state.
pub fn big_step_response(ss: &StateSpace, out: usize, u: f64, h: f64, steps: usize) -> Vec<f64> {
    let s = big_step(ss, h);
    let mut x = vec![big(0.0); s.n];
    (0..steps)
        .map(|_| {
            x = s.advance(&x, u, 0.0);
            // The feed-through D u, added in 320 bits too.
            let y = x
                .iter()
                .enumerate()
                .fold(big(ss.d[out]) * big(u), |acc, (j, xj)| {
                    acc + big(ss.c[(out, j)]) * xj
                });
            to_f64(&y)
        })
        .collect()
}

/// Designs beside the paper's, chosen to move the models' weak points.
pub fn test_designs() -> Vec<(&'static str, Parameters)> {
    let paper = Parameters::default();
    // Tangential actuation with real axial damping and a heavier wedge.
    let tangential = Parameters {
        actuation: Actuation::Tangential,
        d_a: 2e3,
        m_w: 0.8,
        ..paper
    };
    // A light, fast motor on a softer caliper with a flatter wedge.
    let light_motor = Parameters {
        l_m: 1e-3,
        j_m: 2e-4,
        r_m: 0.2,
        k_cal: 2e7,
        alpha: 20f64.to_radians(),
        mu: 0.3,
        ..paper
    };
    vec![
        ("paper", paper),
        ("tangential", tangential),
        ("light-motor", light_motor),
    ]
}
