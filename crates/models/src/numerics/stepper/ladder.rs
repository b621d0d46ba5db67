//! The exact steps of 2^k seconds of one model, made once and shared by every stepper of it
//! (issue 33): any length of time is the sum of its binary digits, so a step of a new size,
//! a piece between two ECU instants or the part of a step up to a contact switch is a sum of
//! these steps, made with no discretisation and no allocation.
//!
//! The ladders live in a registry of weak references, keyed by the model's matrices bit for
//! bit: the steppers of every instance of one design (in one library) share one ladder, and
//! the last of them to go removes it, so that nothing is left once no stepper needs it. The
//! registry's lock is taken when a ladder is shared and when its last user drops it, never
//! on a step.

use super::Step;
use crate::numerics::discretize::{DiscretizeError, discretize_with_halvings};
use nalgebra::{DMatrix, DVector};
use std::collections::BTreeMap;
use std::sync::{Arc, Mutex, PoisonError, Weak};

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
    key: Key,
    /// Longest first.
    pub(super) rungs: Box<[Step]>,
}

impl Ladder {
    /// Whether a time tau (> 0) is a sum of rungs: below twice the longest.
    pub(super) fn composes(&self, tau: f64) -> bool {
        self.rungs.first().is_some_and(|top| tau < 2.0 * top.h)
    }
}

/// The bits of n, A and B: two models share a ladder only if these are equal.
type Key = Vec<u64>;

fn key_of(a: &DMatrix<f64>, b: &DVector<f64>) -> Key {
    std::iter::once(a.nrows() as u64)
        .chain(a.iter().chain(b.iter()).map(|v| v.to_bits()))
        .collect()
}

/// The ladders in use, by model. Empty (and holding no allocation) when none is.
static SHARED: Mutex<BTreeMap<Key, Weak<Ladder>>> = Mutex::new(BTreeMap::new());

fn registry() -> std::sync::MutexGuard<'static, BTreeMap<Key, Weak<Ladder>>> {
    // Nothing under the lock panics; a poisoned map is still a valid map.
    SHARED.lock().unwrap_or_else(PoisonError::into_inner)
}

/// A stepper's share of its model's ladder.
#[derive(Debug)]
pub(super) struct SharedLadder(Option<Arc<Ladder>>);

impl SharedLadder {
    /// The ladder of the model (A, B): the one in use, or made now (about as long as one
    /// step size's discretisation with its halvings). `None` if even its shortest rungs
    /// overflow (a model whose matrices are not finite).
    pub(super) fn of(a: &DMatrix<f64>, b: &DVector<f64>) -> Option<SharedLadder> {
        let key = key_of(a, b);
        let mut shared = registry();
        if let Some(ladder) = shared.get(&key).and_then(Weak::upgrade) {
            return Some(SharedLadder(Some(ladder)));
        }
        let rungs = rungs(a, b)?;
        let ladder = Arc::new(Ladder {
            key: key.clone(),
            rungs,
        });
        shared.insert(key, Arc::downgrade(&ladder));
        Some(SharedLadder(Some(ladder)))
    }

    pub(super) fn ladder(&self) -> Option<&Ladder> {
        self.0.as_deref()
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
                        .map(|d| Step::new(d, 0))
                        .collect(),
                );
            }
            Err(DiscretizeError::Overflow { .. }) => top -= TOP_DROP,
            Err(_) => return None,
        }
    }
    None
}

impl Clone for SharedLadder {
    fn clone(&self) -> Self {
        SharedLadder(self.0.clone())
    }
}

impl PartialEq for SharedLadder {
    /// One model, one ladder: equal models have equal rungs.
    fn eq(&self, other: &Self) -> bool {
        match (&self.0, &other.0) {
            (Some(a), Some(b)) => a.key == b.key,
            (None, None) => true,
            _ => false,
        }
    }
}

impl Drop for SharedLadder {
    /// The last share removes the ladder from the registry (and the registry's allocation
    /// with its last entry); any other share only counts down, without the lock.
    fn drop(&mut self) {
        let Some(share) = self.0.take() else {
            return;
        };
        let Some(ladder) = Arc::into_inner(share) else {
            return;
        };
        let mut shared = registry();
        // Another stepper may have made a new ladder of this model since: only a dead entry
        // is this one's.
        if shared
            .get(&ladder.key)
            .is_some_and(|w| w.strong_count() == 0)
        {
            shared.remove(&ladder.key);
        }
        if shared.is_empty() {
            *shared = BTreeMap::new();
        }
    }
}

/// How many ladders are in use (for tests of the sharing).
pub fn ladders_in_use() -> usize {
    registry().values().filter(|w| w.strong_count() > 0).count()
}
