//! The FMU-state functions of FMI 2.0 (§2.1.8): get, set, free, serialize and deserialize. The snapshot
//! and its byte format are core/snapshot.rs's, the handles the importer holds ffi/handles.rs's.

use super::call::Call;
use super::common::with_instance;
use super::state_machine::can_be_in;
use super::types::*;
use crate::core::snapshot::Snapshot;
use crate::core::{error, Notice, Outcome};
use crate::ffi::args::{null, out, slice, slice_mut, Writer};
use crate::ffi::handles;
use crate::model::Model;

/// Runs `f` on the snapshot behind an FMU state handle if an instance of this model made it, under the
/// registry's lock (ffi/handles.rs: another thread's call on the same state waits). Keyed by the
/// snapshot's type, which fixes its GUID: every instance of a model in one binary has the same one.
fn with_snapshot<M: Model, R>(state: fmi2FMUstate, f: impl FnOnce(&mut Snapshot<M>) -> R) -> Result<R, Notice> {
    if state.is_null() {
        return Err(null("FMUstate"));
    }
    handles::with::<Snapshot<M>, _>(state, f).ok_or_else(not_ours)
}

#[cold]
fn not_ours() -> Notice {
    error("FMUstate was not made by an instance of this FMU, or was freed")
}

/// Hands out `fresh` as a new state made by the component `c`, or puts it in place of the state `*state`
/// names: fmi2GetFMUstate and fmi2DeSerializeFMUstate.
///
/// # Safety
/// No slice of another argument is used from this call on (`state` may point into one).
unsafe fn store<M: Model>(c: fmi2Component, state: &Writer<fmi2FMUstate>, fresh: Snapshot<M>) -> Outcome {
    // SAFETY: as this function's contract.
    let current = unsafe { state.read() };
    if current.is_null() {
        // SAFETY: as this function's contract.
        unsafe { state.write(handles::hand_out(c as usize, fresh)) };
        Ok(())
    } else {
        with_snapshot(current, |snapshot| *snapshot = fresh)
    }
}

/// # Safety
/// [the C functions' contract](crate::fmi2#the-c-functions-contract): `c` a component; `state` an out-parameter
/// (read too: NULL asks for a new state, else it names the state to overwrite).
#[inline]
pub unsafe fn get_fmu_state<M: Model>(c: fmi2Component, state: *mut fmi2FMUstate) -> fmi2Status {
    // SAFETY: the caller keeps this function's `# Safety` contract, which is what the checks of ffi/ and
    // the calls below rely on.
    unsafe {
        with_instance::<M>(c, Call::GetFMUstate, |inst| {
            let state = Writer::new(state, "FMUstate")?;
            store(c, &state, Snapshot::of(inst))
        })
    }
}

/// # Safety
/// [the C functions' contract](crate::fmi2#the-c-functions-contract): `c` a component; `state` an FMU state.
#[inline]
pub unsafe fn set_fmu_state<M: Model>(c: fmi2Component, state: fmi2FMUstate) -> fmi2Status {
    // SAFETY: the caller keeps this function's `# Safety` contract, which is what the checks of ffi/ and
    // the calls below rely on.
    unsafe {
        with_instance::<M>(c, Call::SetFMUstate, |inst| {
            with_snapshot(state, |snapshot| {
                if !can_be_in(inst.interface, snapshot.state) {
                    return Err(error(format!(
                        "FMUstate is in state {:?}, which a {:?} instance cannot be in",
                        snapshot.state, inst.interface
                    )));
                }
                snapshot.restore_into(inst);
                Ok(())
            })?
        })
    }
}

/// # Safety
/// [the C functions' contract](crate::fmi2#the-c-functions-contract): `c` a component; `state` NULL or an
/// out-parameter holding an FMU state.
#[inline]
pub unsafe fn free_fmu_state<M: Model>(c: fmi2Component, state: *mut fmi2FMUstate) -> fmi2Status {
    // SAFETY: the caller keeps this function's `# Safety` contract, which is what the checks of ffi/ and
    // the calls below rely on.
    unsafe {
        with_instance::<M>(c, Call::FreeFMUstate, |_| {
            // NULL, or a pointer to NULL: nothing to free (§2.1.8).
            if state.is_null() {
                return Ok(());
            }
            let state = out(state, "FMUstate")?;
            if state.is_null() {
                return Ok(());
            }
            if !handles::free::<Snapshot<M>>(*state) {
                return Err(not_ours());
            }
            *state = std::ptr::null_mut();
            Ok(())
        })
    }
}

/// # Safety
/// [the C functions' contract](crate::fmi2#the-c-functions-contract): `c` a component; `state` an FMU state;
/// `size` an out-parameter.
#[inline]
pub unsafe fn serialized_fmu_state_size<M: Model>(
    c: fmi2Component,
    state: fmi2FMUstate,
    size: *mut usize,
) -> fmi2Status {
    // SAFETY: the caller keeps this function's `# Safety` contract, which is what the checks of ffi/ and
    // the calls below rely on.
    unsafe {
        with_instance::<M>(c, Call::SerializedFMUstateSize, |_| {
            *out(size, "size")? = with_snapshot::<M, _>(state, |snapshot| snapshot.serialized_size())?;
            Ok(())
        })
    }
}

/// # Safety
/// [the C functions' contract](crate::fmi2#the-c-functions-contract): `c` a component; `state` an FMU state;
/// `bytes` an output array of `size`.
#[inline]
pub unsafe fn serialize_fmu_state<M: Model>(
    c: fmi2Component,
    state: fmi2FMUstate,
    bytes: *mut fmi2Byte,
    size: usize,
) -> fmi2Status {
    // SAFETY: the caller keeps this function's `# Safety` contract, which is what the checks of ffi/ and
    // the calls below rely on.
    unsafe {
        with_instance::<M>(c, Call::SerializeFMUstate, |_| {
            let blob = with_snapshot::<M, _>(state, |snapshot| snapshot.serialize())?;
            if size != blob.len() {
                return Err(error(format!("size = {size}, the serialized state takes {} bytes", blob.len())));
            }
            let target = slice_mut(bytes as *mut u8, size, "serializedState")?;
            target.copy_from_slice(&blob);
            Ok(())
        })
    }
}

/// # Safety
/// [the C functions' contract](crate::fmi2#the-c-functions-contract): `c` a component; `bytes` an input array of
/// `size`; `state` an out-parameter, read as fmi2GetFMUstate reads it.
#[inline]
pub unsafe fn deserialize_fmu_state<M: Model>(
    c: fmi2Component,
    bytes: *const fmi2Byte,
    size: usize,
    state: *mut fmi2FMUstate,
) -> fmi2Status {
    // SAFETY: the caller keeps this function's `# Safety` contract, which is what the checks of ffi/ and
    // the calls below rely on.
    unsafe {
        with_instance::<M>(c, Call::DeSerializeFMUstate, |inst| {
            // A writer: the state pointer may point into the blob, which is read to the end first.
            let state = Writer::new(state, "FMUstate")?;
            let blob = slice(bytes as *const u8, size, "serializedState")?;
            let fresh = Snapshot::<M>::deserialize(blob, &inst.guid)?;
            store(c, &state, fresh)
        })
    }
}
