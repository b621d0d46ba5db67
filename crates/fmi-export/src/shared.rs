//! A model's facts and table of variables, built once per library and FMI version and shared
//! by its instances (issue 33): an instance holds a reference, not a copy of some fifteen
//! kilobytes and five hundred allocations.
//!
//! The tables live in a registry of weak references, keyed by the model's type and the FMI
//! version; the last instance to go removes its table, and the registry's allocation with
//! the last entry, so that nothing is left after the last fmi2FreeInstance and the library's
//! unloading. Its lock is taken at instantiation and when a table's last user drops it,
//! never by the calls between.

use crate::model::{Model, info_of};
use crate::variables::FmuInfo;
use std::any::TypeId;
use std::sync::{Arc, Mutex, PoisonError, Weak};

/// A model type and an FMI version (2 or 3).
type Key = (TypeId, u32);

/// The tables in use.
static SHARED: Mutex<Vec<(Key, Weak<FmuInfo>)>> = Mutex::new(Vec::new());

fn registry() -> std::sync::MutexGuard<'static, Vec<(Key, Weak<FmuInfo>)>> {
    // Nothing under the lock panics; a poisoned list is still a valid list.
    SHARED.lock().unwrap_or_else(PoisonError::into_inner)
}

/// An instance's share of its model's facts for its FMI version.
pub struct SharedInfo {
    key: Key,
    info: Option<Arc<FmuInfo>>,
}

impl SharedInfo {
    /// `S`'s facts as FMI `version` serves them ([`info_of`], without the variables of FMI 3.0
    /// only for FMI 2.0): the table in use, or built now.
    pub fn of<S: Model>(version: u32) -> SharedInfo {
        let key = (TypeId::of::<S>(), version);
        let mut shared = registry();
        if let Some(info) = shared
            .iter()
            .find(|(k, _)| *k == key)
            .and_then(|(_, w)| w.upgrade())
        {
            return SharedInfo {
                key,
                info: Some(info),
            };
        }
        let mut info = info_of::<S>();
        if version < 3 {
            info.variables.retain(|v| !v.fmi3_only);
        }
        let info = Arc::new(info);
        shared.retain(|(k, w)| *k != key && w.strong_count() > 0);
        shared.push((key, Arc::downgrade(&info)));
        SharedInfo {
            key,
            info: Some(info),
        }
    }
}

impl std::ops::Deref for SharedInfo {
    type Target = FmuInfo;

    fn deref(&self) -> &FmuInfo {
        // Some until the drop.
        self.info
            .as_deref()
            .expect("a shared table is held until it is dropped")
    }
}

impl Clone for SharedInfo {
    fn clone(&self) -> Self {
        SharedInfo {
            key: self.key,
            info: self.info.clone(),
        }
    }
}

impl Drop for SharedInfo {
    /// The last share removes the table from the registry (and the registry's allocation with
    /// its last entry); any other share only counts down, without the lock.
    fn drop(&mut self) {
        let Some(share) = self.info.take() else {
            return;
        };
        let Some(info) = Arc::into_inner(share) else {
            return;
        };
        let mut shared = registry();
        // Another instance may have built a new table of this key since: only a dead entry
        // is this one's.
        shared.retain(|(k, w)| *k != self.key || w.strong_count() > 0);
        if shared.is_empty() {
            *shared = Vec::new();
        }
        drop(shared);
        drop(info);
    }
}

/// How many tables are in use (for tests of the sharing).
pub fn tables_in_use() -> usize {
    registry()
        .iter()
        .filter(|(_, w)| w.strong_count() > 0)
        .count()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_model::Panicky;

    /// Instances of one model and version share one table; the last one's drop removes it.
    /// (Versions 98 and 99, which no other test uses: the registry is the process's.)
    #[test]
    fn one_table_per_model_and_version_released_by_its_last_user() {
        let key = (TypeId::of::<Panicky>(), 98);
        let entries = |key| registry().iter().filter(|(k, _)| *k == key).count();
        let (a, b) = (SharedInfo::of::<Panicky>(98), SharedInfo::of::<Panicky>(98));
        assert!(std::ptr::eq(&*a, &*b), "one table");
        assert_eq!(entries(key), 1);
        let c = SharedInfo::of::<Panicky>(99);
        assert!(!std::ptr::eq(&*a, &*c), "a table per version");
        assert_eq!(a.variables.len(), c.variables.len());
        drop((a, c));
        assert_eq!(entries(key), 1, "b still holds it");
        drop(b);
        assert_eq!(entries(key), 0, "no dead entry is left");
        assert_eq!(entries((TypeId::of::<Panicky>(), 99)), 0);
        // FMI 2.0's table leaves out the variables of FMI 3.0 only.
        let (two, three) = (SharedInfo::of::<Panicky>(2), SharedInfo::of::<Panicky>(3));
        assert!(two.variables.iter().all(|v| !v.fmi3_only));
        assert!(two.variables.len() <= three.variables.len());
    }
}
