//! Exact stepping of a model, with its discretisations cached per step size.
//!
//! # Rounding
//! The slow modes of the brake move little in one step: e^{Ah} is close to I, and a plain
//! recurrence x <- A_d x + B_d u rounds A_d's entries (relative 1e-16 of 1, which is a
//! relative 1e-16 / (h |lambda|) of the step's change) and adds a rounding of x at every
//! step; over 2000 steps of the paper design that leaves about 4e-14 of F_c's peak. The
//! stepper instead adds the increment (e^{Ah} - I) x + B_d u, computed from e^{Ah} - I as
//! rounded once from extended precision, to a state kept in double-double (x = hi + lo).
//! What remains is the rounding of each increment, about 1e-16 of the change it makes.

use crate::brake::{MAX_ORDER, OUTPUTS, Realization, StateSpace};
use crate::numerics::discretize::{Discretization, DiscretizeError, discretize};
use crate::numerics::double_double;
use crate::shared::{Registry, Shared};
use nalgebra::DVector;

/// How many step sizes are kept. A stepper discretises its first step size and those it is
/// asked to prepare (a declared step size); any other length is composed from the ladder.
const CACHE_SIZE: usize = 8;

/// A cached discretisation may serve a step size h that differs from its own h_c by at most
/// this relative amount.
///
/// Masters compute h as t_next - t, so the same nominal step differs in its last bits from
/// step to step (by up to one ulp of t, i.e. 2.2e-16 t). The step over h is then taken as
/// the exact step over h_c followed by the exact first-order correction
/// x(h) = x(h_c) + (h - h_c) (A x(h_c) + B u(h_c)), whose error is
/// O(((h - h_c) |lambda|)^2) for each mode still alive at the end of the step. With
/// |h - h_c| <= 1e-9 h and h |lambda| large only for modes that have decayed within the
/// step, that error stays below 1e-16 relative for every model here; the tests check it.
pub const STEP_TOLERANCE: f64 = 1e-9;

/// The step matrices in fixed-size arrays, so that a step allocates nothing.
#[derive(Clone, Debug, PartialEq)]
struct Step {
    h: f64,
    /// e^{Ah} - I
    a_d_minus_identity: [[f64; MAX_ORDER]; MAX_ORDER],
    b_hold: [f64; MAX_ORDER],
    b_ramp: [f64; MAX_ORDER],
}

impl Step {
    fn new(d: &Discretization) -> Step {
        let n = d.a_d.nrows();
        let mut s = Step {
            h: d.h,
            a_d_minus_identity: [[0.0; MAX_ORDER]; MAX_ORDER],
            b_hold: [0.0; MAX_ORDER],
            b_ramp: [0.0; MAX_ORDER],
        };
        for i in 0..n {
            for j in 0..n {
                s.a_d_minus_identity[i][j] = d.a_d_minus_identity[(i, j)];
            }
            s.b_hold[i] = d.b_hold[i];
            s.b_ramp[i] = d.b_ramp[i];
        }
        s
    }
}

/// The continuous matrices in fixed-size arrays.
#[derive(Clone, Debug, PartialEq)]
struct Continuous {
    a: [[f64; MAX_ORDER]; MAX_ORDER],
    b: [f64; MAX_ORDER],
    c: [[f64; MAX_ORDER]; OUTPUTS.len()],
    d: [f64; OUTPUTS.len()],
}

/// The step matrices of a model (the bits of its A and B, as the ladders') and a step size
/// (its bits), shared by every stepper that has discretised that size (issue 33): the
/// instances of one design in a library make them once.
type StepKey = (ladder::Key, u64);

static STEPS: Registry<StepKey, Step> = Registry::new();

/// How many step sizes of models have their matrices in use (for tests of the sharing).
pub fn steps_in_use() -> usize {
    STEPS.in_use()
}

/// A cached step size: its exact step matrices, and when the stepper last used them.
#[derive(Clone, Debug, PartialEq)]
struct Cached {
    /// The step's h, here so that the look-up of every step reads the stepper's own memory.
    h: f64,
    step: Shared<StepKey, Step>,
    last_use: u64,
}

/// A state in double-double, x = hi + lo: what a trial step returns without changing the
/// stepper (the search for a switch tries several).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DdState {
    hi: [f64; MAX_ORDER],
    lo: [f64; MAX_ORDER],
}

/// A model's state, stepped exactly for inputs held (or ramped) over each step.
#[derive(Clone, Debug, PartialEq)]
pub struct Stepper {
    /// Shared by copies (a hybrid step copies the stepper to try a crossing).
    model: std::sync::Arc<StateSpace>,
    to_state: Option<std::sync::Arc<nalgebra::DMatrix<f64>>>,
    /// Shared by copies, as the model: every instance of a design steps a copy of one
    /// stepper, so that a fleet's steps read one copy of these from the cache.
    continuous: std::sync::Arc<Continuous>,
    n: usize,
    /// The state in double-double: x = x + x_lo, |x_lo| <= ulp(x) / 2.
    x: [f64; MAX_ORDER],
    x_lo: [f64; MAX_ORDER],
    /// At most CACHE_SIZE entries; it grows at a new step size's first step only (not
    /// reserved at construction: most instances use one or two step sizes, and 8 entries of
    /// both modes would be 5 KiB of each instance).
    cache: Vec<Cached>,
    uses: u64,
    discretizations: u64,
    /// The exact steps of 2^k s of this model, shared by every stepper of it (see
    /// [`ladder`]): a length that is not cached is stepped as the sum of its binary digits.
    ladder: Option<ladder::SharedLadder>,
    /// P^-1 (P_o - P) for the other contact mode's stepping coordinates P_o where they
    /// differ from these (ROM 3): made once, so that a switch carries the state over without
    /// a factorisation (or an allocation).
    carry: Option<std::sync::Arc<[[f64; MAX_ORDER]; MAX_ORDER]>>,
}

impl Stepper {
    /// Starts at x = 0 (the brake released and at rest).
    pub fn new(realization: Realization) -> Stepper {
        let Realization {
            ss: model,
            to_state,
        } = realization;
        let n = model.order();
        assert!(n <= MAX_ORDER, "model order {n} exceeds {MAX_ORDER}");
        let mut c = Continuous {
            a: [[0.0; MAX_ORDER]; MAX_ORDER],
            b: [0.0; MAX_ORDER],
            c: [[0.0; MAX_ORDER]; OUTPUTS.len()],
            d: [0.0; OUTPUTS.len()],
        };
        for i in 0..n {
            for j in 0..n {
                c.a[i][j] = model.a[(i, j)];
            }
            c.b[i] = model.b[i];
        }
        for (i, row) in c.c.iter_mut().enumerate() {
            for (j, v) in row.iter_mut().enumerate().take(n) {
                *v = model.c[(i, j)];
            }
            c.d[i] = model.d[i];
        }
        Stepper {
            model: std::sync::Arc::new(model),
            to_state: to_state.map(std::sync::Arc::new),
            continuous: std::sync::Arc::new(c),
            n,
            x: [0.0; MAX_ORDER],
            x_lo: [0.0; MAX_ORDER],
            cache: Vec::new(),
            uses: 0,
            discretizations: 0,
            ladder: None,
            carry: None,
        }
    }

    /// Takes its model's ladder (shared, or made now: see [`ladder`]), so that from now on
    /// a step of a size that is not cached, after the first, is composed from it rather than
    /// discretised: no step after the first allocates. Without it (the default, for the
    /// analyses, which step at one size) every new size is discretised. A model whose every
    /// rung overflows keeps discretising.
    pub fn share_ladder(&mut self) {
        if self.ladder.is_none() {
            self.ladder = Some(ladder::SharedLadder::of(&self.model.a, &self.model.b));
        }
    }

    /// Whether the stepper composes lengths from a shared ladder.
    pub fn has_ladder(&self) -> bool {
        self.ladder.is_some()
    }

    /// The model in its stepping coordinates.
    pub fn model(&self) -> &StateSpace {
        &self.model
    }

    /// The model's own state x (the paper's state vector).
    pub fn state(&self) -> Vec<f64> {
        let z = DVector::from_row_slice(self.stepping_state());
        match &self.to_state {
            None => z.as_slice().to_vec(),
            Some(p) => (&**p * z).as_slice().to_vec(),
        }
    }

    /// The state in the stepping coordinates (equal to `state` for most models), rounded to
    /// f64 from the double-double the stepper keeps.
    pub fn stepping_state(&self) -> &[f64] {
        // |x_lo| <= ulp(x) / 2 after every step: x alone is the correctly rounded state.
        &self.x[..self.n]
    }

    /// Starts from the model's own state x (the paper's state vector).
    pub fn set_state(&mut self, x: &[f64]) {
        let x = DVector::from_row_slice(x);
        let z = match &self.to_state {
            None => x,
            Some(p) => (**p).clone().lu().solve(&x).expect("P is invertible"),
        };
        self.x[..self.n].copy_from_slice(z.as_slice());
        self.x_lo = [0.0; MAX_ORDER];
    }

    /// The exact stepping state, hi and lo parts (2 n numbers): what to save and restore to
    /// continue bit for bit.
    pub fn save(&self) -> Vec<f64> {
        self.x[..self.n]
            .iter()
            .chain(&self.x_lo[..self.n])
            .copied()
            .collect()
    }

    /// Restores a state from `save`; refuses one of another length, with a part that is not
    /// finite, or whose low parts are not below half an ulp of their high parts (a state
    /// `step` cannot have made).
    pub fn restore(&mut self, saved: &[f64]) -> Result<(), String> {
        let n = self.n;
        if saved.len() != 2 * n {
            return Err(format!(
                "a saved state of this model has {} numbers (the {n} states, high and low \
                 parts), not {}",
                2 * n,
                saved.len()
            ));
        }
        if let Some(k) = saved.iter().position(|v| !v.is_finite()) {
            return Err(format!(
                "number {k} of the saved state is {}: it must be finite",
                saved[k]
            ));
        }
        let (hi, lo) = saved.split_at(n);
        if let Some(k) = (0..n).find(|&k| hi[k] + lo[k] != hi[k]) {
            return Err(format!(
                "state {k} of the saved state, {:e} + {:e}, is not a normalised double-double \
                 (the low part must be below half an ulp of the high part)",
                hi[k], lo[k]
            ));
        }
        self.x[..n].copy_from_slice(hi);
        self.x_lo[..n].copy_from_slice(lo);
        Ok(())
    }

    /// The state in double-double.
    pub fn dd_state(&self) -> DdState {
        DdState {
            hi: self.x,
            lo: self.x_lo,
        }
    }

    /// Continues from a state `dd_state` or `state_after_part` gave.
    pub fn set_dd_state(&mut self, s: DdState) {
        self.x = s.hi;
        self.x_lo = s.lo;
    }

    /// How many discretisations have been computed (cache misses).
    pub fn discretizations(&self) -> u64 {
        self.discretizations
    }

    /// The cached step size that serves h (within [`STEP_TOLERANCE`]), marked as used.
    fn cached(&mut self, h: f64) -> Option<usize> {
        self.uses += 1;
        let i = self
            .cache
            .iter()
            .position(|c| (h - c.h).abs() <= STEP_TOLERANCE * c.h)?;
        self.cache[i].last_use = self.uses;
        Some(i)
    }

    /// Makes sure the step matrices for h are cached, computing them if needed, and returns
    /// the index of the cached entry. Nothing changes on error.
    fn prepare(&mut self, h: f64) -> Result<usize, DiscretizeError> {
        if !(h.is_finite() && h > 0.0) {
            return Err(DiscretizeError::BadStep(h));
        }
        if let Some(i) = self.cached(h) {
            return Ok(i);
        }
        // Exactly h's bits: a size within the tolerance of another's would step other bits
        // than the stepper's own discretisation, depending on which instances came first.
        let (a, b) = (&self.model.a, &self.model.b);
        let step = STEPS.share((ladder::key_of(a, b), h.to_bits()), || {
            discretize(a, b, h).map(|d| Step::new(&d))
        })?;
        self.discretizations += 1;
        let entry = Cached {
            h: step.h,
            step,
            last_use: self.uses,
        };
        if self.cache.len() < CACHE_SIZE {
            self.cache.push(entry);
            Ok(self.cache.len() - 1)
        } else {
            let (i, _) = self
                .cache
                .iter()
                .enumerate()
                .min_by_key(|(_, c)| c.last_use)
                .expect("the cache is full, so not empty");
            self.cache[i] = entry;
            Ok(i)
        }
    }

    /// The step sizes it has discretised, least recently used first: with the state, what
    /// the bits of its later steps depend on (a cached size is one exact step, any other a
    /// sum of the ladder's), so a saved state carries them.
    pub fn cached_sizes(&self) -> Vec<f64> {
        let mut entries: Vec<&Cached> = self.cache.iter().collect();
        entries.sort_by_key(|c| c.last_use);
        entries.iter().map(|c| c.h).collect()
    }

    /// Discretises the sizes [`cached_sizes`](Self::cached_sizes) gave, in their order (a
    /// restored state then steps on bit for bit); at most the cache's size of them.
    pub fn prepare_sizes(&mut self, sizes: &[f64]) -> Result<(), DiscretizeError> {
        for &h in sizes.iter().take(CACHE_SIZE) {
            self.prepare(h)?;
        }
        Ok(())
    }

    /// How many step sizes a stepper keeps discretised.
    pub const CACHED_SIZES: usize = CACHE_SIZE;

    /// Makes the step matrices of h now, as a first step of h would (a declared step size:
    /// its steps are then single exact steps, not sums of the ladder's).
    pub fn prepare_step(&mut self, h: f64) -> Result<(), DiscretizeError> {
        self.prepare(h).map(|_| ())
    }

    /// Advances the state over h for the input u + du (t - t_k): a zero-order hold when
    /// du = 0, a first-order hold otherwise. A cached size is one exact step; the first step
    /// of a stepper discretises its size; any other size is composed from the shared ladder
    /// where the stepper has one (see [`Stepper::share_ladder`]), else discretised. On error
    /// the state is unchanged.
    pub fn step(&mut self, u: f64, du: f64, h: f64) -> Result<(), DiscretizeError> {
        if !(h.is_finite() && h > 0.0) {
            return Err(DiscretizeError::BadStep(h));
        }
        let (hi, lo) = match self.cached(h) {
            Some(i) => self.advanced_state(&self.cache[i].step, u, du, h)?,
            None if self.cache.is_empty() || !self.composes(h) => {
                let i = self.prepare(h)?;
                self.advanced_state(&self.cache[i].step, u, du, h)?
            }
            // Looked up once: not again through `step_part`.
            None => self.composed_state(u, du, h)?,
        };
        self.x = hi;
        self.x_lo = lo;
        Ok(())
    }

    /// Whether the shared ladder composes a length tau.
    fn composes(&self, tau: f64) -> bool {
        self.ladder
            .as_ref()
            .and_then(ladder::SharedLadder::ladder)
            .is_some_and(|l| l.composes(tau))
    }

    /// Advances the state over tau, a part of a step (up to a contact switch, or between two
    /// ECU instants): one exact step where tau is a cached size, else the sum of the exact
    /// steps of tau's binary digits from the shared ladder (taken now if the stepper has none
    /// yet), else (a time of 2 s or more, or a model without a ladder) its own
    /// discretisation. Exact for any tau, at the cost of a few dozen multiplications of the
    /// state. On error the state is unchanged.
    pub fn step_part(&mut self, u: f64, du: f64, tau: f64) -> Result<(), DiscretizeError> {
        if !(tau.is_finite() && tau > 0.0) {
            return Err(DiscretizeError::BadStep(tau));
        }
        self.share_ladder();
        let (hi, lo) = match self.cached(tau) {
            Some(i) => self.advanced_state(&self.cache[i].step, u, du, tau)?,
            None if self.composes(tau) => self.composed_state(u, du, tau)?,
            None => {
                let i = self.prepare(tau)?;
                self.advanced_state(&self.cache[i].step, u, du, tau)?
            }
        };
        self.x = hi;
        self.x_lo = lo;
        Ok(())
    }

    /// The state after tau (below twice the ladder's top) as the sum of the ladder's rungs
    /// of tau's binary digits, longest first: tau - (the rungs taken so far) is exact at
    /// every rung, and what is left below the shortest rung is stepped by the first-order
    /// correction of the shortest. The stepper is unchanged.
    fn composed_state(
        &self,
        u: f64,
        du: f64,
        tau: f64,
    ) -> Result<([f64; MAX_ORDER], [f64; MAX_ORDER]), DiscretizeError> {
        let Some(ladder) = self.ladder.as_ref().and_then(ladder::SharedLadder::ladder) else {
            return Err(DiscretizeError::BadStep(tau));
        };
        let mut state = (self.x, self.x_lo);
        let (mut rest, mut at) = (tau, 0.0);
        for rung in &ladder.rungs {
            if rest >= rung.h {
                state = self.advanced_from(state, rung, u + du * at, du, rung.h)?;
                rest -= rung.h;
                at += rung.h;
            }
        }
        if let Some(shortest) = ladder.rungs.last().filter(|_| rest > 0.0) {
            // Below 2^-70 s: the shortest rung, corrected to the rest (dh = rest - its h).
            state = self.advanced_from(state, shortest, u + du * at, du, rest)?;
        }
        Ok(state)
    }

    /// The state after the cached step `s` serves a step of h (within the cache's tolerance
    /// of its own), in double-double; the stepper is unchanged.
    #[inline]
    fn advanced_state(
        &self,
        s: &Step,
        u: f64,
        du: f64,
        h: f64,
    ) -> Result<([f64; MAX_ORDER], [f64; MAX_ORDER]), DiscretizeError> {
        self.advanced_from((self.x, self.x_lo), s, u, du, h)
    }

    /// The state (hi, lo) after the step `s` serves a step of h from it.
    #[inline]
    fn advanced_from(
        &self,
        (x, x_lo): ([f64; MAX_ORDER], [f64; MAX_ORDER]),
        s: &Step,
        u: f64,
        du: f64,
        h: f64,
    ) -> Result<([f64; MAX_ORDER], [f64; MAX_ORDER]), DiscretizeError> {
        let n = self.n;
        // The increment over the cached step h_c: (e^{A h_c} - I) x + B_hold u + B_ramp du.
        let mut delta = [0.0; MAX_ORDER];
        for (r, out) in delta.iter_mut().enumerate().take(n) {
            let mut acc = s.b_hold[r] * u + s.b_ramp[r] * du;
            for (a, xj) in s.a_d_minus_identity[r].iter().zip(&x).take(n) {
                // x_lo's share (below half an ulp of x) is below this sum's own rounding.
                acc += a * xj;
            }
            *out = acc;
        }
        let dh = h - s.h;
        if dh != 0.0 {
            // Exact first-order correction for the small difference in step size: the
            // derivative of the exact step with respect to h is dx/dt at the step's end.
            let mut end = x;
            for (x, d) in end.iter_mut().zip(&delta).take(n) {
                *x += d;
            }
            let dx = self.rate(&end, u + du * s.h);
            for (d, v) in delta.iter_mut().zip(dx).take(n) {
                *d += dh * v;
            }
        }
        let (mut hi, mut lo) = (x, x_lo);
        for r in 0..n {
            (hi[r], lo[r]) = double_double::add(hi[r], lo[r], delta[r]);
        }
        if hi[..n].iter().chain(&lo[..n]).any(|v| !v.is_finite()) {
            return Err(DiscretizeError::Overflow { h });
        }
        Ok((hi, lo))
    }

    /// The state after a part of a step over tau (see [`Stepper::step_part`]), leaving this
    /// stepper's state as it is (but keeping the step matrices it made).
    pub fn state_after_part(
        &mut self,
        u: f64,
        du: f64,
        tau: f64,
    ) -> Result<DdState, DiscretizeError> {
        let before = self.dd_state();
        let stepped = self.step_part(u, du, tau).map(|()| self.dd_state());
        self.set_dd_state(before);
        stepped
    }
}

// The outputs and their rates of the stepper's state, and its change of coordinates (a new
// design, the other contact mode's): `impl Stepper` blocks of their own.
mod coordinates;
mod outputs;

pub mod ladder;
