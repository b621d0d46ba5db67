//! The exact steps of 2^k seconds of one model, made once and shared by every stepper of it
//! (issue 33): any length of time is the sum of its binary digits, so a step of a new size,
//! a piece between two ECU instants or the part of a step up to a contact switch is a sum of
//! these steps, made with no discretisation and no allocation.
//!
//! The ladders live in a [`Registry`], keyed by the model's matrices bit for bit: the
//! steppers of every instance of one design (in one library) share one ladder, and the last
//! of them to go removes it. The registry's lock is taken when a ladder is shared and when
//! its last user drops it, never on a step.

use super::Step;
use crate::numerics::discretize::{DiscretizeError, discretize_with_halvings};
use crate::shared::{Registry, Shared};
use nalgebra::{DMatrix, DVector};

/// The longest rung: 1 s. A time of 2 s or more is not composed from the ladder (it is
/// discretised on its own): over many seconds the roundings of the rungs of a barely damped
/// mode (the wedge's 50,000 rad/s) add up to 1e-10 of V_w, where one discretisation keeps
/// 1e-12 (measured over 100 s).
const TOP: i32 = 0;

/// The shortest rung: 2^-70 s (8.5e-22 s). What remains of a time below it is stepped by
/// the first-order correction of the cache's tolerance: for ROM 3's fastest mode
/// (8e12 rad/s) its error is below (8e12 * 2^-70)^2 = 5e-17 of that mode's share.
const BOTTOM: i32 = -70;

/// Where a design grows so fast that 2^TOP s overflows (a self-locking wedge), the ladder
/// starts lower, in these steps of the top exponent, down to BOTTOM.
const TOP_DROP: i32 = 8;

/// The exact steps of 2^top, 2^(top-1), ..., 2^BOTTOM s of one model.
#[derive(Debug)]
pub(super) struct Ladder {
    /// Longest first.
    pub(super) rungs: Box<[Step]>,
}

impl Ladder {
    /// Whether a time tau (> 0) is a sum of rungs: below twice the longest.
    pub(super) fn composes(&self, tau: f64) -> bool {
        self.rungs.first().is_some_and(|top| tau < 2.0 * top.h)
    }
}

/// The bits of n, A and B: two models share a ladder (and step matrices) only if these are
/// equal.
pub(crate) type Key = Vec<u64>;

pub(crate) fn key_of(a: &DMatrix<f64>, b: &DVector<f64>) -> Key {
    std::iter::once(a.nrows() as u64)
        .chain(a.iter().chain(b.iter()).map(|v| v.to_bits()))
        .collect()
}

/// The ladders in use, by model.
static LADDERS: Registry<Key, Option<Ladder>> = Registry::new();

/// A stepper's share of its model's ladder.
#[derive(Clone, Debug, PartialEq)]
pub(super) struct SharedLadder(Shared<Key, Option<Ladder>>);

impl SharedLadder {
    /// The ladder of the model (A, B): the one in use, or made now (about as long as one
    /// step size's discretisation with its halvings).
    pub(super) fn of(a: &DMatrix<f64>, b: &DVector<f64>) -> SharedLadder {
        let made: Result<_, std::convert::Infallible> = LADDERS.share(key_of(a, b), || {
            Ok(rungs(a, b).map(|rungs| Ladder { rungs }))
        });
        let Ok(shared) = made;
        SharedLadder(shared)
    }

    /// `None` if even its shortest rungs overflow (a model whose matrices are not finite).
    pub(super) fn ladder(&self) -> Option<&Ladder> {
        self.0.as_ref()
    }
}

/// The rungs from the highest top that does not overflow; each a halving of the one above,
/// all from one scaling and squaring (`discretize_with_halvings`).
fn rungs(a: &DMatrix<f64>, b: &DVector<f64>) -> Option<Box<[Step]>> {
    let mut top = TOP;
    while top >= BOTTOM {
        let h = 2f64.powi(top);
        let count = (top - BOTTOM) as usize;
        match discretize_with_halvings(a, b, h, count) {
            Ok((whole, halvings)) => {
                return Some(
                    std::iter::once(&whole)
                        .chain(&halvings)
                        .map(Step::new)
                        .collect(),
                );
            }
            Err(DiscretizeError::Overflow { .. }) => top -= TOP_DROP,
            Err(_) => return None,
        }
    }
    None
}

/// How many ladders are in use (for tests of the sharing).
pub fn ladders_in_use() -> usize {
    LADDERS.in_use()
}
