//! The FMU-state functions of FMI 2.0 (§2.1.8): get, set, free, serialize and deserialize, each the
//! standard's shell around ffi/fmu_state.rs (the snapshot and its byte format are core/snapshot.rs's,
//! the handles the importer holds ffi/handles.rs's).

use super::call::Call;
use super::common::with_instance;
use super::state_machine::can_be_in;
use super::types::*;
use crate::core::State;
use crate::ffi::fmu_state;
use crate::model::Model;

/// # Safety
/// [the C functions' contract](crate::fmi2#the-c-functions-contract): `c` a component; `state` an out-parameter
/// (read too: NULL asks for a new state, else it names the state to overwrite).
#[inline]
pub unsafe fn get_fmu_state<M: Model>(c: fmi2Component, state: *mut fmi2FMUstate) -> fmi2Status {
    // SAFETY: the caller keeps this function's `# Safety` contract, which is what the checks of ffi/ and
    // the calls below rely on.
    unsafe { with_instance::<M>(c, Call::GetFMUstate, |inst| fmu_state::get(c, inst, state)) }
}

/// # Safety
/// [the C functions' contract](crate::fmi2#the-c-functions-contract): `c` a component; `state` an FMU state.
#[inline]
pub unsafe fn set_fmu_state<M: Model>(c: fmi2Component, state: fmi2FMUstate) -> fmi2Status {
    // SAFETY: the caller keeps this function's `# Safety` contract, which is what the checks of ffi/ and
    // the calls below rely on.
    unsafe { with_instance::<M>(c, Call::SetFMUstate, |inst| fmu_state::set(inst, state, can_be_in, State::name)) }
}

/// # Safety
/// [the C functions' contract](crate::fmi2#the-c-functions-contract): `c` a component; `state` NULL or an
/// out-parameter holding an FMU state.
#[inline]
pub unsafe fn free_fmu_state<M: Model>(c: fmi2Component, state: *mut fmi2FMUstate) -> fmi2Status {
    // SAFETY: the caller keeps this function's `# Safety` contract, which is what the checks of ffi/ and
    // the calls below rely on.
    unsafe { with_instance::<M>(c, Call::FreeFMUstate, |inst| fmu_state::free(inst, state)) }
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
    unsafe { with_instance::<M>(c, Call::SerializedFMUstateSize, |inst| fmu_state::serialized_size(inst, state, size)) }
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
        with_instance::<M>(c, Call::SerializeFMUstate, |inst| fmu_state::serialize(inst, state, bytes.cast(), size))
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
            fmu_state::deserialize(c, inst, bytes.cast(), size, state)
        })
    }
}
