//! Immutable data shared by every user of one key, and released by the last (issue 33): the
//! ladders and step matrices of a model, and the brake FMUs' designs, are each made once per
//! process however many instances use them.
//!
//! A [`Registry`] holds weak references only, so it keeps nothing alive: the last
//! [`Shared`] handle of a key removes its entry (and the registry's own allocation with its
//! last entry), and nothing is left once no user remains (memcheck's "0 bytes lost" after the
//! last instance and dlclose). Its lock is taken when a handle is made and when the last
//! handle of a key goes, never to read the data.

use std::collections::BTreeMap;
use std::sync::{Arc, Mutex, MutexGuard, PoisonError, Weak};

/// Values by key, each alive while a [`Shared`] handle of it is. A `static`.
pub struct Registry<K, V> {
    entries: Mutex<BTreeMap<K, Weak<Entry<K, V>>>>,
}

#[derive(Debug)]
struct Entry<K, V> {
    key: K,
    value: V,
}

impl<K: Ord + Clone, V> Registry<K, V> {
    pub const fn new() -> Self {
        Registry {
            entries: Mutex::new(BTreeMap::new()),
        }
    }

    fn lock(&self) -> MutexGuard<'_, BTreeMap<K, Weak<Entry<K, V>>>> {
        // Nothing under the lock leaves the map half-changed; a poisoned map is a valid map.
        self.entries.lock().unwrap_or_else(PoisonError::into_inner)
    }

    /// The value of `key`: the one in use, or `make`'s, which is then shared. `make` runs
    /// under the registry's lock, so that two users of one key never make it twice (it must
    /// not share from this same registry; other registries are fine); on its error nothing
    /// is registered.
    pub fn share<E>(
        &'static self,
        key: K,
        make: impl FnOnce() -> Result<V, E>,
    ) -> Result<Shared<K, V>, E> {
        let mut entries = self.lock();
        if let Some(entry) = entries.get(&key).and_then(Weak::upgrade) {
            return Ok(Shared {
                entry: Some(entry),
                registry: self,
            });
        }
        let entry = Arc::new(Entry {
            key: key.clone(),
            value: make()?,
        });
        entries.insert(key, Arc::downgrade(&entry));
        Ok(Shared {
            entry: Some(entry),
            registry: self,
        })
    }

    /// How many keys have a user.
    pub fn in_use(&self) -> usize {
        self.lock()
            .values()
            .filter(|w| w.strong_count() > 0)
            .count()
    }
}

impl<K: Ord + Clone, V> Default for Registry<K, V> {
    fn default() -> Self {
        Self::new()
    }
}

/// A user's handle of a shared value: reading it takes no lock.
pub struct Shared<K: Ord + Clone + 'static, V: 'static> {
    /// Always `Some` but in `drop`.
    entry: Option<Arc<Entry<K, V>>>,
    registry: &'static Registry<K, V>,
}

impl<K: Ord + Clone, V> Shared<K, V> {
    pub fn key(&self) -> &K {
        &self.entry().key
    }

    fn entry(&self) -> &Entry<K, V> {
        match &self.entry {
            Some(entry) => entry,
            // `entry` is taken in `drop` only, after which nothing can read it.
            None => unreachable!("a Shared handle read after its drop"),
        }
    }
}

impl<K: Ord + Clone, V> std::ops::Deref for Shared<K, V> {
    type Target = V;

    fn deref(&self) -> &V {
        &self.entry().value
    }
}

impl<K: Ord + Clone, V> Clone for Shared<K, V> {
    fn clone(&self) -> Self {
        Shared {
            entry: self.entry.clone(),
            registry: self.registry,
        }
    }
}

impl<K: Ord + Clone, V> PartialEq for Shared<K, V> {
    /// One key, one value.
    fn eq(&self, other: &Self) -> bool {
        self.key() == other.key()
    }
}

impl<K: Ord + Clone + std::fmt::Debug, V> std::fmt::Debug for Shared<K, V> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_tuple("Shared").field(self.key()).finish()
    }
}

impl<K: Ord + Clone, V> Drop for Shared<K, V> {
    /// The last handle of a key removes its entry (and the registry's allocation with the
    /// last entry); any other handle only counts down, without the lock.
    fn drop(&mut self) {
        let Some(entry) = self.entry.take().and_then(Arc::into_inner) else {
            return;
        };
        let mut entries = self.registry.lock();
        // Another user may have made the key anew since: only a dead entry is this one's.
        if entries
            .get(&entry.key)
            .is_some_and(|w| w.strong_count() == 0)
        {
            entries.remove(&entry.key);
        }
        if entries.is_empty() {
            *entries = BTreeMap::new();
        }
        drop(entries);
        // The value is dropped outside the lock: it may hold handles of this registry.
        drop(entry);
    }
}
