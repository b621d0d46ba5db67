//! Where within a step the pads touch or leave the disc: the scan of the modal form, the
//! bisection of a cell, and the crossing placed on the exact solution.

use super::{HybridError, HybridStepper, TRAVEL};
use crate::brake::parameters::Pads;
use crate::numerics::modal::Modal;
use crate::numerics::stepper::DdState;

/// The contact events of one step: crossings the scan found, and those confirmed.
#[derive(Default)]
pub(super) struct Events {
    pub(super) found: usize,
    pub(super) switches: usize,
}

/// The active mode's state advanced by h.
pub(super) struct Trial {
    pub(super) state: DdState,
    pub(super) h: f64,
}

/// The first time in (0, length] at which, on the modal form, X_w crosses to the other side
/// of the disc (below 0 from contact, to 0 or above when lifted); `None` if the scan finds
/// none. The amplitudes are stepped through the cells by one propagator (multiplications
/// only); a cell the bound cannot clear is looked into at 8 points.
pub(super) fn scan(
    modal: &Modal,
    z: &[f64],
    exact: f64,
    u: f64,
    du: f64,
    length: f64,
    pads: Pads,
) -> Option<f64> {
    let n = modal.modes();
    // Clearly on the other side at time s: beyond the modal form's rounding and its drift
    // from the exact solution since the start (a crossing within them is left to the exact
    // solution at the next step's start).
    let beyond = |s: f64, (x, noise): (f64, f64)| {
        let margin = noise + modal.drift(z, u, du, s);
        match pads {
            Pads::Contact => x < -margin,
            Pads::Lifted => x > margin,
        }
    };
    let periods = length * modal.omega_max / std::f64::consts::TAU;
    let cells = ((8.0 * periods).ceil() as usize).clamp(16, 4096);
    let dt = length / cells as f64;
    let (cell, sub) = (modal.propagator(dt), modal.propagator(dt / 8.0));
    let mut q = modal.amplitudes_array(z);
    // The modal form's rounding as a bias, taken out where it is known: at the start, where
    // the exact X_w is.
    let bias = exact - modal.travel(&q[..n]);
    let with_bias = |(x, noise): (f64, f64)| (x + bias, noise);
    for i in 0..cells {
        let t = dt * i as f64;
        let (start, u_start) = (q, u + du * t);
        modal.propagate(&mut q, &cell, u_start, du);
        let (end, noise) = modal.travel_and_noise(&q[..n]);
        // Within the cell, whether X_w (from its start's amplitudes) is clearly on the other
        // side at s (for the bisection).
        let within = |s: f64| {
            let x = modal.travel_after(&start[..n], u_start, du, s - t) + bias;
            beyond(s, (x, noise))
        };
        if beyond(t + dt, (end + bias, noise)) {
            return Some(bisect(&within, t, t + dt));
        }
        let reach = modal.reach_with(&start[..n], u_start, du, &cell);
        if !Modal::clear(modal.travel(&start[..n]) + bias, reach, pads) {
            let mut inner = start;
            for j in 1..8 {
                let tj = t + dt * f64::from(j - 1) / 8.0;
                modal.propagate(&mut inner, &sub, u + du * tj, du);
                let end = tj + dt / 8.0;
                if beyond(end, with_bias(modal.travel_and_noise(&inner[..n]))) {
                    return Some(bisect(&within, tj, end));
                }
            }
        }
    }
    None
}

/// The first time at which `other` holds, given that it does not at `lo` and does at `hi`,
/// to 2^-40 of the bracket (Newton's method on the exact solution takes it from there).
fn bisect(other: &impl Fn(f64) -> bool, lo: f64, hi: f64) -> f64 {
    let (mut lo, mut hi) = (lo, hi);
    for _ in 0..40 {
        let mid = 0.5 * (lo + hi);
        if mid <= lo || mid >= hi {
            break;
        }
        if other(mid) {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    hi
}

impl HybridStepper {
    /// Steps exactly to a crossing the modal form found at t, corrected by Newton's method
    /// on the exact X_w until the state lies on the other side. Returns the stepper there
    /// and whether the crossing is real; an unconfirmed one (the modal form's rounding near
    /// a graze) is stepped to and passed. With `close`, for a step that stops at the switch
    /// (early return), a crossing already past the root is brought back to within ulps of it;
    /// a step that goes on needs no more than the other side (and keeps its cost). The
    /// stepper's state is unchanged; the step matrices it makes on the way stay.
    pub(super) fn step_to_crossing(
        &mut self,
        u: f64,
        du: f64,
        t: f64,
        rest: f64,
        close: bool,
    ) -> Result<(Trial, bool), HybridError> {
        let leaving = self.pads == Pads::Contact;
        let on_other_side = |x: f64| if leaving { x < 0.0 } else { x >= 0.0 };
        let work = &mut self.active_mut().stepper;
        let mut at = t;
        for _ in 0..8 {
            let trial = work.state_after_part(u, du, at)?;
            let travel = work.output_of(&trial, TRAVEL, 0.0);
            let rate = work.output_derivative_of(&trial, TRAVEL, u + du * at, du);
            if on_other_side(travel) {
                // Past the root (the scan's bracket ends beyond it): one Newton step back
                // towards it, kept if the state is still on the other side, so that the switch
                // lies within ulps of the root, not up to a scan cell's resolution past it.
                let back = if close {
                    at - travel / rate + 4.0 * f64::EPSILON * at
                } else {
                    f64::NAN
                };
                if back.is_finite() && back > 0.0 && back < at && at - back <= 0.1 * at {
                    let refined = work.state_after_part(u, du, back)?;
                    if on_other_side(work.output_of(&refined, TRAVEL, 0.0)) {
                        return Ok((
                            Trial {
                                state: refined,
                                h: back,
                            },
                            true,
                        ));
                    }
                }
                return Ok((
                    Trial {
                        state: trial,
                        h: at,
                    },
                    true,
                ));
            }
            let newton = -travel / rate;
            // Past the root by a few ulps of the step, so as to land on the other side.
            let next = at + newton + 4.0 * f64::EPSILON * at;
            // Newton's method from the modal form's estimate: a correction of up to a tenth
            // of the time already travelled, within the piece.
            if !(newton.is_finite() && next > 0.0 && next <= rest && newton.abs() <= 0.1 * at) {
                // Not a crossing that Newton's method reaches: a graze.
                return Ok((
                    Trial {
                        state: trial,
                        h: at,
                    },
                    false,
                ));
            }
            at = next;
        }
        let trial = work.state_after_part(u, du, at)?;
        Ok((
            Trial {
                state: trial,
                h: at,
            },
            false,
        ))
    }
}
