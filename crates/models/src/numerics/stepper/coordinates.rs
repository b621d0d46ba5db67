//! A stepper's state carried between stepping coordinates: to a changed design's (a tunable
//! parameter) and to the other contact mode's (part of `stepper`: an `impl Stepper` block).

use super::*;

impl Stepper {
    /// Continues with a changed design (a tunable parameter): the model's own state x is
    /// kept, the step matrices are computed anew. Between stepping coordinates z = P^-1 x the
    /// state is carried as z + P_new^-1 (P_old - P_new) z, which keeps its digits when the
    /// coordinates barely change.
    pub fn retarget(&mut self, realization: Realization) {
        let n = self.n;
        assert_eq!(realization.ss.order(), n, "a retarget keeps the model");
        let identity = nalgebra::DMatrix::<f64>::identity(n, n);
        let p_old = self
            .to_state
            .as_deref()
            .cloned()
            .unwrap_or_else(|| identity.clone());
        let p_new = realization
            .to_state
            .clone()
            .unwrap_or_else(|| identity.clone());
        if p_old != p_new {
            let correction = p_new
                .clone()
                .lu()
                .solve(&(p_old - &p_new))
                .expect("P is invertible");
            let z = DVector::from_row_slice(&self.x[..n]);
            let dz = correction * z;
            for (x, d) in self.x.iter_mut().zip(dz.iter()) {
                *x += d;
            }
        }
        let (x, x_lo, shares) = (self.x, self.x_lo, self.ladder.is_some());
        *self = Stepper::new(realization);
        self.x = x;
        self.x_lo = x_lo;
        if shares {
            self.share_ladder();
        }
    }

    /// Takes over the state of `other`, a stepper of the same model in other stepping
    /// coordinates (the other contact mode): z = z_o + P^-1 (P_o - P) z_o, which keeps every
    /// digit (hi and lo) when the coordinates are the same and nearly all when they are close.
    pub fn carry_state_from(&mut self, other: &Stepper) {
        self.x = other.x;
        self.x_lo = other.x_lo;
        if let Some(correction) = self.correction_from(other) {
            self.correct_by(&correction, &other.x);
        }
    }

    /// As [`carry_state_from`](Self::carry_state_from) for `other`, the stepper of the other
    /// contact mode that [`expect_states_from`](Self::expect_states_from) was given: with
    /// the correction made there, so that a switch neither factorises nor allocates.
    pub fn switch_from(&mut self, other: &Stepper) {
        self.x = other.x;
        self.x_lo = other.x_lo;
        // None where the coordinates are the same (or P is singular), as `correction_from`.
        // A copy, not a clone of the shared Arc: no count touched on a switch.
        if let Some(correction) = self.carry.as_deref().copied() {
            self.correct_by(&correction, &other.x);
        }
    }

    /// Makes the correction [`switch_from`](Self::switch_from) applies to states of `other`
    /// (the other contact mode's stepper) once, here.
    pub fn expect_states_from(&mut self, other: &Stepper) {
        self.carry = self.correction_from(other).map(std::sync::Arc::new);
    }

    /// x += correction z: dz summed in the column order of a matrix-vector product.
    fn correct_by(&mut self, correction: &[[f64; MAX_ORDER]; MAX_ORDER], z: &[f64; MAX_ORDER]) {
        for (r, x) in self.x.iter_mut().enumerate().take(self.n) {
            let mut dz = correction[r][0] * z[0];
            for j in 1..self.n {
                dz += correction[r][j] * z[j];
            }
            *x += dz;
        }
    }

    /// P^-1 (P_o - P) between `other`'s stepping coordinates and these; `None` when they are
    /// the same, or when P is singular (then the state is taken over as it is).
    fn correction_from(&self, other: &Stepper) -> Option<[[f64; MAX_ORDER]; MAX_ORDER]> {
        let n = self.n;
        if self.to_state == other.to_state {
            return None;
        }
        let p = |s: &Stepper| {
            s.to_state
                .as_deref()
                .cloned()
                .unwrap_or_else(|| nalgebra::DMatrix::identity(n, n))
        };
        let (p_other, p_self) = (p(other), p(self));
        let c = p_self.clone().lu().solve(&(p_other - &p_self))?;
        let mut correction = [[0.0; MAX_ORDER]; MAX_ORDER];
        for (r, row) in correction.iter_mut().enumerate().take(n) {
            for (j, v) in row.iter_mut().enumerate().take(n) {
                *v = c[(r, j)];
            }
        }
        Some(correction)
    }
}
