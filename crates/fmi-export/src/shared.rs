//! A model's facts and table of variables, built once per library and FMI version and shared
//! by its instances (issue 33): an instance holds a reference, not a copy of some fifteen
//! kilobytes and five hundred allocations.
//!
//! The tables live in a registry of weak references, keyed by the model's type and the FMI
//! version; the last instance to go removes its table, and the registry's allocation with
//! the last entry, so that nothing is left after the last fmi2FreeInstance and the library's
//! unloading. Its lock is taken at instantiation and at an instance's free, never by the
//! calls between.

use crate::model::{Model, info_of};
use crate::variables::{BaseType, Causality, FmuInfo, Kind, ValueReference, Variability};
use std::any::TypeId;
use std::sync::{Arc, Mutex, PoisonError, Weak};

/// A model type and an FMI version (2 or 3).
type Key = (TypeId, u32);

/// A model's facts for one FMI version, with what every get and set asks of a value
/// reference decided once.
pub struct Table {
    /// The facts and variables.
    pub info: FmuInfo,
    /// Each variable's base type, by value reference (one byte each: what every get and set
    /// checks first).
    base_types: Vec<BaseType>,
    /// Whether a value reference is a continuous Real input without bounds: what fmi2SetReal
    /// of a master's input sets at every step, in any state that allows the call, checked
    /// only for being finite.
    free_input: Vec<bool>,
    /// Whether a value reference is a Real output: what fmi2GetReal of a master's outputs
    /// asks at every step, each computed by the model.
    real_output: Vec<bool>,
}

impl Table {
    fn new(info: FmuInfo) -> Table {
        let base_types = info.variables.iter().map(|v| v.kind.base_type()).collect();
        let free_input = info
            .variables
            .iter()
            .map(|v| {
                v.causality == Causality::Input
                    && v.variability == Variability::Continuous
                    && matches!(
                        v.kind,
                        Kind::Real {
                            min: None,
                            max: None,
                            ..
                        }
                    )
            })
            .collect();
        let real_output = info
            .variables
            .iter()
            .map(|v| v.causality == Causality::Output && v.kind.base_type() == BaseType::Real)
            .collect();
        Table {
            info,
            base_types,
            free_input,
            real_output,
        }
    }

    /// Whether every value reference is a variable of this base type.
    pub fn all_of(&self, vrs: &[ValueReference], base: BaseType) -> bool {
        vrs.iter()
            .all(|vr| self.base_types.get(vr.index()) == Some(&base))
    }

    /// Whether every value reference is a free input: a continuous Real input without
    /// bounds.
    pub fn all_free_inputs(&self, vrs: &[ValueReference]) -> bool {
        vrs.iter()
            .all(|vr| self.free_input.get(vr.index()) == Some(&true))
    }
}

impl Table {
    /// Whether every value reference is a Real output.
    pub fn all_real_outputs(&self, vrs: &[ValueReference]) -> bool {
        vrs.iter()
            .all(|vr| self.real_output.get(vr.index()) == Some(&true))
    }
}

/// The tables in use.
static SHARED: Mutex<Vec<(Key, Weak<Table>)>> = Mutex::new(Vec::new());

fn registry() -> std::sync::MutexGuard<'static, Vec<(Key, Weak<Table>)>> {
    // Nothing under the lock panics; a poisoned list is still a valid list.
    SHARED.lock().unwrap_or_else(PoisonError::into_inner)
}

/// An instance's share of its model's table for its FMI version. Its fields drop in their
/// order: the share first, then the entry of a table that has no user left.
pub struct SharedInfo {
    table: Arc<Table>,
    _release: Release,
}

/// Removes its key's entry from the registry once the table has no user.
struct Release(Key);

impl SharedInfo {
    /// `S`'s facts as FMI `version` serves them ([`info_of`], without the variables of FMI 3.0
    /// only for FMI 2.0): the table in use, or built now.
    pub fn of<S: Model>(version: u32) -> SharedInfo {
        let key = (TypeId::of::<S>(), version);
        let mut shared = registry();
        let live = shared
            .iter()
            .find(|(k, _)| *k == key)
            .and_then(|(_, w)| w.upgrade());
        let table = live.unwrap_or_else(|| {
            let mut info = info_of::<S>();
            if version < 3 {
                info.variables.retain(|v| !v.fmi3_only);
            }
            let table = Arc::new(Table::new(info));
            shared.retain(|(k, _)| *k != key);
            shared.push((key, Arc::downgrade(&table)));
            table
        });
        SharedInfo {
            table,
            _release: Release(key),
        }
    }

    /// The table with its per-reference facts.
    pub fn table(&self) -> &Table {
        &self.table
    }
}

impl std::ops::Deref for SharedInfo {
    type Target = FmuInfo;

    fn deref(&self) -> &FmuInfo {
        &self.table.info
    }
}

impl Drop for Release {
    /// After the share it belongs to: the entry of a table left without users goes (and the
    /// registry's allocation with its last entry). Taken at an instance's free only.
    fn drop(&mut self) {
        let mut shared = registry();
        shared.retain(|(k, w)| *k != self.0 || w.strong_count() > 0);
        if shared.is_empty() {
            *shared = Vec::new();
        }
    }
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
