//! The registry of live instances: every slot this binary handed out and has not freed, with what a
//! refusal needs to be logged without touching the slot. Consulted by the rare calls only (instantiate,
//! free, a refusal), never on the hot path.
//!
//! It closes two holes of the C boundary (issue 24, item 3): a second fmi2FreeInstance of one pointer, or
//! a free of any pointer this binary did not hand out, finds no entry and changes nothing; and a call
//! refused because another call runs on its instance logs through the entry's copy of the logger (kept
//! alive by its `Arc`), so it never reads the slot after its claim failed, and the slot may be freed
//! meanwhile.

use crate::core::log::{Logger, Sink};
use crate::core::Status;
use std::any::TypeId;
use std::collections::BTreeMap;
use std::sync::{Arc, Mutex, MutexGuard};

/// What refusals of calls on one instance are logged through: a copy of its logger, made at
/// instantiation (error messages ignore the debug-logging settings, so the copy's settings do not matter).
pub(crate) trait Report: Send + Sync {
    fn report(&self, status: Status, message: &str);
}

/// A logger shared by the threads whose calls on one instance are refused.
struct Shared<S: Sink>(Logger<S>);

// SAFETY: `Logger::log` only reads the logger (no interior mutability), so sharing it between threads
// races on nothing of ours. What it calls is the importer's logger callback, from the thread whose call is
// being refused: the thread the importer itself called the FMU from, as for every other message.
unsafe impl<S: Sink> Send for Shared<S> {}
// SAFETY: as for Send.
unsafe impl<S: Sink> Sync for Shared<S> {}

impl<S: Sink> Report for Shared<S> {
    fn report(&self, status: Status, message: &str) {
        self.0.log(status, message);
    }
}

struct Entry {
    /// The slot's type: a free through another model's functions is refused.
    ty: TypeId,
    report: Arc<dyn Report>,
}

static LIVE: Mutex<BTreeMap<usize, Entry>> = Mutex::new(BTreeMap::new());

fn live() -> MutexGuard<'static, BTreeMap<usize, Entry>> {
    // No code that can panic runs under the lock but the map's own insert and remove (an allocation
    // failure aborts), so a poisoned map is whole.
    LIVE.lock().unwrap_or_else(|poisoned| poisoned.into_inner())
}

/// Lists a new slot of type `ty` at `address`, with the logger its refusals go to.
pub(crate) fn register<S: Sink + 'static>(address: usize, ty: TypeId, logger: Logger<S>) {
    live().insert(address, Entry { ty, report: Arc::new(Shared(logger)) });
}

/// The logger of the live instance at `address`, for a refusal; `None` if it was freed meanwhile.
pub(crate) fn reporter(address: usize) -> Option<Arc<dyn Report>> {
    live().get(&address).map(|entry| entry.report.clone())
}

/// What [`retire`] did.
pub(crate) enum Retired {
    /// Unlisted: the caller frees the slot, which no other call can reach any more.
    Yes,
    /// Not a live instance of this type (freed already, another model's, never one): nothing done.
    NotLive,
    /// `claim` refused (with this value): a call runs on the instance, or its state forbids the free.
    Refused(u8),
}

/// Unlists the slot at `address` if it is a live one of type `ty` and `claim` (which takes the slot
/// for the free) succeeds. The lock is held throughout, so of two frees of one instance, on any threads,
/// exactly one retires it and the other finds it gone before it reads the slot.
pub(crate) fn retire(address: usize, ty: TypeId, claim: impl FnOnce() -> Result<(), u8>) -> Retired {
    let mut live = live();
    if !live.get(&address).is_some_and(|entry| entry.ty == ty) {
        return Retired::NotLive;
    }
    match claim() {
        Ok(()) => {
            live.remove(&address);
            Retired::Yes
        }
        Err(code) => Retired::Refused(code),
    }
}
