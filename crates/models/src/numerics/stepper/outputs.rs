//! The outputs y = C x + D u of a stepper's state and their time derivatives (part of
//! `stepper`: an `impl Stepper` block).

use super::*;

impl Stepper {
    /// Output `i` (in the order of `OUTPUTS`) for the current state and input u.
    pub fn output(&self, i: usize, u: f64) -> f64 {
        self.output_of(&self.dd_state(), i, u)
    }

    /// Output `i` for the state `s` (of this stepper's model) and input u.
    pub fn output_of(&self, s: &DdState, i: usize, u: f64) -> f64 {
        let c = &self.continuous;
        let mut acc = c.d[i] * u;
        for j in 0..self.n {
            acc += c.c[i][j] * s.hi[j] + c.c[i][j] * s.lo[j];
        }
        acc
    }

    /// The time derivative of output `i` for the state `s`: C_i (A x + B u) + D_i du.
    pub fn output_derivative_of(&self, s: &DdState, i: usize, u: f64, du: f64) -> f64 {
        self.output_rate(i, &self.rate(&s.hi, u), du)
    }

    /// The outputs y = C x + D u for the current state and input u.
    pub fn outputs(&self, u: f64) -> [f64; OUTPUTS.len()] {
        std::array::from_fn(|i| self.output(i, u))
    }

    /// The time derivative of output `i`: C_i (A x + B u) + D_i du.
    pub fn output_derivative(&self, i: usize, u: f64, du: f64) -> f64 {
        self.output_derivative_of(&self.dd_state(), i, u, du)
    }

    /// The time derivatives dy/dt = C (A x + B u) + D du of the outputs.
    pub fn output_derivatives(&self, u: f64, du: f64) -> [f64; OUTPUTS.len()] {
        let dx = self.rate(&self.x, u);
        std::array::from_fn(|i| self.output_rate(i, &dx, du))
    }

    /// dx/dt = A x + B u for a state x in the stepping coordinates.
    pub(super) fn rate(&self, x: &[f64; MAX_ORDER], u: f64) -> [f64; MAX_ORDER] {
        let c = &self.continuous;
        let mut dx = [0.0; MAX_ORDER];
        for (r, out) in dx.iter_mut().enumerate().take(self.n) {
            let mut acc = c.b[r] * u;
            for (a, x) in c.a[r].iter().zip(x).take(self.n) {
                acc += a * x;
            }
            *out = acc;
        }
        dx
    }

    /// dy_i/dt = C_i dx/dt + D_i du.
    fn output_rate(&self, i: usize, dx: &[f64; MAX_ORDER], du: f64) -> f64 {
        let c = &self.continuous;
        let mut acc = c.d[i] * du;
        for (cij, v) in c.c[i].iter().zip(dx).take(self.n) {
            acc += cij * v;
        }
        acc
    }
}
