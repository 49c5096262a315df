//! What a component pointer (fmi2Component) points to: the `Slot`, holding the instance and what guards
//! it while a call runs on it, and `with_instance`, which runs one call of any standard on it: the tag
//! check, the claim, the state table's verdict, `catch_unwind` (a panic becomes a Fatal status and a log
//! line, never an abort of the host), the outcome logged under the call's name.
//!
//! What this protects (issue 24; docs/reliability.md, "The C boundary"):
//! - A pointer that is not a live slot of this model in this binary, but points to readable memory (a
//!   component of another model or another FMU, a foreign object): refused by the tag, with fmi2Error and
//!   no message (there is no logger to tell), and nothing written. NULL likewise.
//! - Two calls on one instance at once (from the logger callback, or from a second thread, which FMI
//!   forbids): the first one claims the slot by an atomic compare-exchange, so exactly one runs; the other
//!   is refused with a message naming both calls, logged through the registry's copy of the logger
//!   (instances.rs): after its claim failed it never reads the slot again.
//! - fmi2FreeInstance twice, on a pointer never handed out, through another model's functions, or while
//!   a call runs on the instance: only a listed instance that its free can claim is freed (instances.rs).
//!
//! What it cannot protect: a call on an instance after fmi2FreeInstance returned (or racing with it:
//! the FMU cannot know the memory is gone; the tag is cleared before the memory is freed, so such a call is
//! refused until the memory is reused, but reading it is already undefined), a pointer to unreadable or
//! too short memory, and a free of a stale pointer whose memory now holds a new instance of this model
//! (the address is all the FMU is given, so that free frees the new instance).

use super::handles;
use super::instances::{self, Retired};
use super::panic::take_report;
use crate::core::log::Sink;
use crate::core::{error, Instance, Interface, Notice, Outcome, State, Status};
use crate::model::Model;
use std::any::TypeId;
use std::cell::{Cell, UnsafeCell};
use std::ffi::c_void;
use std::hash::{Hash, Hasher};
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::sync::atomic::{AtomicU8, Ordering};

/// What a standard's calls that take an instance implement (fmi2/call.rs for FMI 2.0).
pub trait Call: Copy {
    /// A nonzero code for the call, kept in the slot while the call runs.
    fn code(self) -> u8;
    /// The standard's name of the call with this code, for the refusal of a call that overlaps it.
    fn name_of_code(code: u8) -> Option<String>;
    /// The standard's name of the function, for log messages.
    fn name(self) -> String;
    /// Whether the standard's state table allows this call in this state for this interface.
    fn is_allowed(self, interface: Interface, state: State) -> bool;
    /// What a refusal adds to "not allowed in state ...", where the state alone does not explain it.
    fn refusal_note(self) -> &'static str;
    /// The standard's name of a state, for the refusal of a call the state does not allow.
    fn state_name(state: State) -> &'static str;
}

/// Marks memory as a slot of one type made by this binary: the address of a static of the binary (each
/// FMU's binary has its own copy of this crate) mixed with a key of the slot's type (the model and the
/// standard's sink). One word, a constant where it is checked: one load and one compare per call.
#[derive(Clone, Copy, PartialEq, Eq)]
#[repr(transparent)]
struct Tag(u64);

static BINARY: u8 = 0;

impl Tag {
    #[inline(always)]
    fn of<T: 'static>() -> Tag {
        Tag((&BINARY as *const u8 as usize as u64) ^ type_key::<T>())
    }

    /// What `free` leaves behind: no slot's tag (that would take a type key equal to the static's address).
    const CLEARED: Tag = Tag(0);
}

/// 64 bits of the type's `TypeId`, through its `Hash`: a hasher that only folds the words in, so that
/// after inlining the key is a constant.
#[inline(always)]
fn type_key<T: 'static>() -> u64 {
    struct Fold(u64);
    impl Hasher for Fold {
        fn finish(&self) -> u64 {
            self.0
        }
        fn write(&mut self, bytes: &[u8]) {
            for &b in bytes {
                self.0 = self.0.rotate_left(8) ^ u64::from(b);
            }
        }
        fn write_u64(&mut self, word: u64) {
            self.0 = self.0.rotate_left(23) ^ word;
        }
    }
    let mut fold = Fold(0x9e37_79b9_7f4a_7c15);
    TypeId::of::<T>().hash(&mut fold);
    fold.finish()
}

/// The memory behind a component pointer. `repr(C)`, so that the tag is at its start and is the only
/// thing read of a pointer before it is known to be a slot.
#[repr(C)]
pub(crate) struct Slot<M: Model, S: Sink> {
    tag: Tag,
    /// The code of the call running on this instance, 0 for none: claimed by a compare-exchange, given
    /// back by a store when the call ends.
    claim: AtomicU8,
    instance: UnsafeCell<Instance<M, S>>,
}

/// Gives the claim back however the call ends.
struct SlotGuard<'a>(&'a AtomicU8);

impl Drop for SlotGuard<'_> {
    #[inline(always)]
    fn drop(&mut self) {
        self.0.store(0, Ordering::Release);
    }
}

/// A new instance's slot, as the component pointer handed to the importer, listed as live. Inlined
/// into each standard's instantiate.
#[inline]
pub(crate) fn into_component<M: Model, S: Sink + 'static>(instance: Instance<M, S>) -> *mut c_void {
    let logger = instance.logger.clone();
    let slot = Slot { tag: Tag::of::<Slot<M, S>>(), claim: AtomicU8::new(0), instance: UnsafeCell::new(instance) };
    let c = Box::into_raw(Box::new(slot));
    instances::register(c as usize, TypeId::of::<Slot<M, S>>(), logger);
    c.cast()
}

/// The slot behind `c` if it carries this type's tag; `None` for NULL, a misaligned pointer, or memory
/// with another tag.
///
/// # Safety
/// `c` is NULL, or points to memory readable for the size of a [`Tag`] and aligned as a slot, which is a
/// slot if it carries the tag of one: a live slot made by [`into_component`] or memory not made by it
/// (never a slot freed meanwhile: see this file's header).
#[inline(always)]
unsafe fn tagged<'a, M: Model, S: Sink + 'static>(c: *mut c_void) -> Option<&'a Slot<M, S>> {
    if c.is_null() || (c as usize) % std::mem::align_of::<Slot<M, S>>() != 0 {
        return None;
    }
    // SAFETY: readable for a tag (this function's contract); every bit pattern of a word is a Tag's.
    let tag = unsafe { c.cast::<Tag>().read() };
    // SAFETY: the tag says it is one of our slots of this type, which this function's contract makes live.
    (tag == Tag::of::<Slot<M, S>>()).then(|| unsafe { &*c.cast::<Slot<M, S>>() })
}

/// Enters a slot for one call: the tag, then the claim. `None` if `c` is no slot of this type, or (with
/// the refusal logged) if another call holds the claim.
///
/// # Safety
/// As [`tagged`].
#[inline(always)]
unsafe fn enter<'a, M: Model, S: Sink + 'static, C: Call>(
    c: *mut c_void,
    call: C,
) -> Option<(&'a Slot<M, S>, SlotGuard<'a>)> {
    // SAFETY: as this function's contract.
    let slot = unsafe { tagged::<M, S>(c) }?;
    match slot.claim.compare_exchange(0, call.code(), Ordering::Acquire, Ordering::Relaxed) {
        Ok(_) => Some((slot, SlotGuard(&slot.claim))),
        Err(other) => {
            refuse_overlap(c as usize, call, other);
            None
        }
    }
}

thread_local! {
    /// Set while this thread logs a refusal: a logger that answers every message with another call on
    /// the instance gets one refusal message, not an endless recursion. Per thread, so that refusals on
    /// other threads are each logged.
    static REFUSING: Cell<bool> = const { Cell::new(false) };
}

/// Logs the refusal of a call that overlaps another, through the registry (the slot is not read: it may
/// be freed as soon as the other call ends); off the hot path.
#[cold]
#[inline(never)]
fn refuse_overlap<C: Call>(address: usize, call: C, other: u8) {
    if REFUSING.try_with(|r| r.replace(true)).unwrap_or(true) {
        return;
    }
    // `None`: the instance was freed since (the claim was its free's); there is no one left to tell.
    if let Some(report) = instances::reporter(address) {
        let other = C::name_of_code(other).unwrap_or_else(|| "another call".to_string());
        let message = format!(
            "{}: refused while {other} is running on this instance (a call from inside the logger callback, or from a second thread)",
            call.name()
        );
        report.report(Status::Error, &message);
    }
    let _ = REFUSING.try_with(|r| r.set(false));
}

/// Runs one call on an instance: the tag, the claim, the state check, the call itself, logging of its
/// outcome. Inlined into every C function, so the state check is one table lookup and the call's body is
/// not behind a pointer. A component that is not a slot of this model is refused with Error (there is no
/// logger to tell).
///
/// # Safety
/// `c` is NULL, or points to readable memory aligned as a slot and at least as large as its tag, which
/// is either a live component of this model made by [`into_component`] or not made by it at all (a
/// component whose fmi2FreeInstance has returned or is running is neither).
#[inline(always)]
pub(crate) unsafe fn with_instance<M: Model, S: Sink + 'static, C: Call>(
    c: *mut c_void,
    call: C,
    body: impl FnOnce(&mut Instance<M, S>) -> Outcome,
) -> Status {
    // SAFETY: as this function's contract.
    let Some((slot, _guard)) = (unsafe { enter::<M, S, C>(c, call) }) else { return Status::Error };
    // SAFETY: the claim admits one call at a time (a call arriving meanwhile is refused without reading
    // the instance), so this is the only reference to the instance while `body` runs.
    let instance = unsafe { &mut *slot.instance.get() };
    let state = instance.state;
    if !call.is_allowed(instance.interface, state) {
        let why = format!("not allowed in state {}{}", C::state_name(state), call.refusal_note());
        return refused(&instance.logger, call, error(why));
    }
    match catch_unwind(AssertUnwindSafe(|| body(&mut *instance))) {
        Ok(Ok(())) => Status::Ok,
        Ok(Err(notice)) => refused(&instance.logger, call, notice),
        Err(payload) => {
            instance.state = State::Fatal;
            let notice = Notice::new(Status::Fatal, format!("internal error: {}", take_report(payload.as_ref())));
            refused(&instance.logger, call, notice)
        }
    }
}

/// Logs a call's notice under the function's name and returns its status; out of line, off the hot path.
#[cold]
#[inline(never)]
fn refused<S: Sink, C: Call>(logger: &crate::core::log::Logger<S>, call: C, notice: Notice) -> Status {
    let (status, message) = notice.into_parts();
    logger.log(status, &format!("{}: {message}", call.name()));
    status
}

/// Frees an instance's slot and the FMU states it made, if it is a live slot of this model, no call
/// runs on it and the state table allows `call` (its free function) there. A call running on it makes
/// this a logged refusal; anything else that is not a live slot of this model is left alone.
///
/// Safe for any pointer: `c` is read only if the registry lists it as a live slot of this model.
pub(crate) fn free<M: Model, S: Sink + 'static, C: Call>(c: *mut c_void, call: C) {
    let claim = || {
        // SAFETY: listed as a live slot of this type (`retire` checked it under its lock, which every free
        // takes, so it stays live until the lock is let go).
        let slot = unsafe { &*c.cast::<Slot<M, S>>() };
        slot.claim.compare_exchange(0, call.code(), Ordering::Acquire, Ordering::Relaxed)?;
        // SAFETY: claimed, so no other call has the instance.
        let instance = unsafe { &*slot.instance.get() };
        if call.is_allowed(instance.interface, instance.state) {
            Ok(())
        } else {
            slot.claim.store(0, Ordering::Release);
            Err(0)
        }
    };
    match instances::retire(c as usize, TypeId::of::<Slot<M, S>>(), claim) {
        Retired::Yes => {}
        Retired::Refused(0) | Retired::NotLive => return,
        Retired::Refused(other) => return refuse_overlap(c as usize, call, other),
    }
    handles::free_owned_by(c as usize);
    let slot = c.cast::<Slot<M, S>>();
    // SAFETY: retired, so no call can reach the slot any more; a stale call that reads the tag before the
    // memory is reused finds it cleared.
    unsafe { std::ptr::addr_of_mut!((*slot).tag).write(Tag::CLEARED) };
    // SAFETY: made by `into_component` as a `Box<Slot<M, S>>`, and retired above, so freed once.
    let _ = catch_unwind(AssertUnwindSafe(|| drop(unsafe { Box::from_raw(slot) })));
}
