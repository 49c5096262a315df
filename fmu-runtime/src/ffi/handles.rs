//! The registry of FMU-state handles: what the importer holds for each snapshot is a number, not an
//! address, and the snapshots stay here, each with the instance that made it (issue 24, items 1 and 6):
//!
//! - A handle is never reused: a stale one (freed) is refused even when a new state exists, and one of
//!   another binary (each has its own registry, its handles salted by the binary) is not found.
//! - A snapshot is keyed by its type ([`Any`]): it is only ever handed out as the type it was made as.
//! - The registry's lock is held while a snapshot is read or changed ([`with`]), so instances on several
//!   threads may share states (FMI allows it for instances of one FMU): no state is read while another
//!   thread overwrites or frees it, and no two threads hold it mutably.
//! - fmi2FreeInstance frees the states its instance made ([`free_owned_by`]); a handle to one of them is
//!   refused from then on.
//!
//! The lock is one for all states: FMU-state calls are short (a copy of the values, or their bytes), and
//! no code that logs or calls back into the FMU runs under it.

use std::any::Any;
use std::collections::BTreeMap;
use std::ffi::c_void;
use std::sync::{Mutex, MutexGuard};

struct Entry {
    /// The component that made the state (its address while it lives).
    owner: usize,
    snapshot: Box<dyn Any + Send>,
}

struct Registry {
    /// How many handles were handed out: the next one's number.
    made: u64,
    live: BTreeMap<usize, Entry>,
}

static REGISTRY: Mutex<Registry> = Mutex::new(Registry { made: 0, live: BTreeMap::new() });

fn registry() -> MutexGuard<'static, Registry> {
    // A panic under the lock cannot leave a snapshot half-changed: the closures run under it replace one
    // whole, restore from it or read it.
    REGISTRY.lock().unwrap_or_else(|poisoned| poisoned.into_inner())
}

/// The handle of the `made`-th state: distinct for every `made` (an odd multiplier is a bijection), never
/// NULL, and salted with the address of a static of this binary so that the handles of two FMUs' binaries
/// in one process differ.
fn handle_of(made: u64) -> usize {
    static SALT: u8 = 0;
    let salt = (&SALT as *const u8 as usize as u64).rotate_left(29);
    let handle = (made.wrapping_mul(0x9e37_79b9_7f4a_7c15) ^ salt) as usize;
    if handle == 0 {
        1
    } else {
        handle
    }
}

/// Keeps the snapshot and gives the importer a new handle for it; `owner` is the component that made it.
pub(crate) fn hand_out<T: Any + Send>(owner: usize, snapshot: T) -> *mut c_void {
    let mut registry = registry();
    let handle = loop {
        registry.made += 1;
        let handle = handle_of(registry.made);
        // Only after 2^64 states could a number come round again; skipping a live one keeps them apart.
        if !registry.live.contains_key(&handle) {
            break handle;
        }
    };
    registry.live.insert(handle, Entry { owner, snapshot: Box::new(snapshot) });
    handle as *mut c_void
}

/// Runs `f` on the snapshot behind `handle`, under the registry's lock, if it is a live state of type
/// `T`; `None` otherwise (NULL, freed, another type's, or no handle at all). `f` must not call back into
/// the FMU or log (it would wait for the lock).
pub(crate) fn with<T: Any, R>(handle: *mut c_void, f: impl FnOnce(&mut T) -> R) -> Option<R> {
    let mut registry = registry();
    let snapshot = registry.live.get_mut(&(handle as usize))?.snapshot.downcast_mut::<T>()?;
    Some(f(snapshot))
}

/// Frees the state behind `handle` if it is a live one of type `T` that `ours` accepts; `false` (and
/// nothing freed) otherwise. `ours` runs under the lock, as `with`'s closure does.
pub(crate) fn free<T: Any>(handle: *mut c_void, ours: impl FnOnce(&T) -> bool) -> bool {
    let mut registry = registry();
    let key = handle as usize;
    if !registry.live.get(&key).and_then(|entry| entry.snapshot.downcast_ref::<T>()).is_some_and(ours) {
        return false;
    }
    registry.live.remove(&key);
    true
}

/// Frees every state the component at `owner` made: called when it is freed.
pub(crate) fn free_owned_by(owner: usize) {
    registry().live.retain(|_, entry| entry.owner != owner);
}
