//! The FMU-state calls of every standard (FMI 2.0 §2.1.8, FMI 3.0 §2.2.6 name them alike: get, set, free,
//! serialize, deserialize), on C pointers: what each standard's functions run inside `with_instance`. The
//! snapshot and its byte format are core/snapshot.rs's; the handles handed out are numbers in handles.rs's
//! registry, each snapshot used under its lock and freed with the instance that made it.

use super::args::{null, out, slice, slice_mut, Writer};
use super::handles;
use crate::core::log::Sink;
use crate::core::snapshot::Snapshot;
use crate::core::{error, Instance, Interface, Notice, Outcome, State};
use crate::model::Model;
use std::ffi::c_void;

/// Runs `f` on the snapshot behind an FMU state handle if an instance of this model and standard made it
/// (`guid`: the GUID or instantiation token of the instance asking), under the registry's lock
/// (handles.rs: another thread's call on the same state waits). Keyed by the snapshot's type, which fixes
/// the model, and checked for the token, which fixes the standard: one binary's FMI 2.0 and FMI 3.0
/// instances of a model have different ones, and neither takes the other's states.
fn with_snapshot<M: Model, R>(
    guid: &str,
    state: *mut c_void,
    f: impl FnOnce(&mut Snapshot<M>) -> R,
) -> Result<R, Notice> {
    if state.is_null() {
        return Err(null("FMUstate"));
    }
    let found = handles::with::<Snapshot<M>, _>(state, |snapshot| (snapshot.guid == guid).then(|| f(snapshot)));
    found.flatten().ok_or_else(not_ours)
}

#[cold]
fn not_ours() -> Notice {
    error("FMUstate was not made by an instance of this FMU, or was freed")
}

/// Hands out `fresh` as a new state made by the component `c`, or puts it in place of the state `*state`
/// names: Get and Deserialize.
///
/// # Safety
/// No slice of another argument is used from this call on (`state` may point into one).
unsafe fn store<M: Model>(c: *mut c_void, state: &Writer<*mut c_void>, fresh: Snapshot<M>) -> Outcome {
    let guid = fresh.guid.clone();
    // SAFETY: as this function's contract.
    let current = unsafe { state.read() };
    if current.is_null() {
        // SAFETY: as this function's contract.
        unsafe { state.write(handles::hand_out(c as usize, fresh)) };
        Ok(())
    } else {
        with_snapshot(&guid, current, |snapshot| *snapshot = fresh)
    }
}

/// Get: a new snapshot of `inst` (the instance of component `c`) handed out in `*state`, or the one
/// `*state` names overwritten.
///
/// # Safety
/// `state` is NULL, misaligned or valid for reads and writes of one pointer.
pub(crate) unsafe fn get<M: Model, S: Sink>(c: *mut c_void, inst: &Instance<M, S>, state: *mut *mut c_void) -> Outcome {
    // SAFETY: as this function's contract.
    unsafe {
        let state = Writer::new(state, "FMUstate")?;
        store(c, &state, Snapshot::of(inst))
    }
}

/// Set: the instance restored from the snapshot, if its interface can be in the snapshot's state
/// (`can_be_in`, the standard's tables; `state_name`, the standard's name of a state).
pub(crate) fn set<M: Model, S: Sink>(
    inst: &mut Instance<M, S>,
    state: *mut c_void,
    can_be_in: fn(Interface, State) -> bool,
    state_name: fn(State) -> &'static str,
) -> Outcome {
    let guid = inst.guid.clone();
    with_snapshot(&guid, state, |snapshot| {
        if !can_be_in(inst.interface, snapshot.state) {
            return Err(error(format!(
                "FMUstate is in state {}, which a {:?} instance cannot be in",
                state_name(snapshot.state),
                inst.interface
            )));
        }
        snapshot.restore_into(inst);
        Ok(())
    })?
}

/// Free: NULL, or a pointer to NULL, is nothing to free (FMI 2.0 §2.1.8); a live handle is freed and
/// `*state` set to NULL.
///
/// # Safety
/// `state` is NULL, misaligned or valid for reads and writes of one pointer.
pub(crate) unsafe fn free<M: Model, S: Sink>(inst: &Instance<M, S>, state: *mut *mut c_void) -> Outcome {
    if state.is_null() {
        return Ok(());
    }
    // SAFETY: as this function's contract.
    let state = unsafe { out(state, "FMUstate")? };
    if state.is_null() {
        return Ok(());
    }
    if !handles::free::<Snapshot<M>>(*state, |snapshot| snapshot.guid == inst.guid) {
        return Err(not_ours());
    }
    *state = std::ptr::null_mut();
    Ok(())
}

/// The serialized size of a snapshot, into `*size`.
///
/// # Safety
/// `size` is NULL, misaligned or valid for writes of one `usize`.
pub(crate) unsafe fn serialized_size<M: Model, S: Sink>(
    inst: &Instance<M, S>,
    state: *mut c_void,
    size: *mut usize,
) -> Outcome {
    // SAFETY: as this function's contract.
    let size = unsafe { out(size, "size")? };
    *size = with_snapshot::<M, _>(&inst.guid, state, |snapshot| snapshot.serialized_size())?;
    Ok(())
}

/// The snapshot's bytes, into `bytes[..size]` (`size` must be the serialized size).
///
/// # Safety
/// `bytes` is NULL, misaligned or valid for writes of `size` bytes.
pub(crate) unsafe fn serialize<M: Model, S: Sink>(
    inst: &Instance<M, S>,
    state: *mut c_void,
    bytes: *mut u8,
    size: usize,
) -> Outcome {
    let blob = with_snapshot::<M, _>(&inst.guid, state, |snapshot| snapshot.serialize())?;
    if size != blob.len() {
        return Err(error(format!("size = {size}, the serialized state takes {} bytes", blob.len())));
    }
    // SAFETY: as this function's contract.
    let target = unsafe { slice_mut(bytes, size, "serializedState")? };
    target.copy_from_slice(&blob);
    Ok(())
}

/// A snapshot read from `bytes[..size]` (untrusted), handed out in `*state` as made by component `c`, or
/// written over the one it names.
///
/// # Safety
/// `bytes` is NULL or valid for reads of `size` bytes; `state` is NULL, misaligned or valid for reads and
/// writes of one pointer (it may point into the bytes, which are read to the end first).
pub(crate) unsafe fn deserialize<M: Model, S: Sink>(
    c: *mut c_void,
    inst: &Instance<M, S>,
    bytes: *const u8,
    size: usize,
    state: *mut *mut c_void,
) -> Outcome {
    // SAFETY: as this function's contract.
    unsafe {
        // A writer: the state pointer may point into the blob.
        let state = Writer::new(state, "FMUstate")?;
        let blob = slice(bytes, size, "serializedState")?;
        let fresh = Snapshot::<M>::deserialize(blob, &inst.guid)?;
        store(c, &state, fresh)
    }
}
