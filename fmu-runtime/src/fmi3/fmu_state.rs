//! The FMU-state functions of FMI 3.0 (§2.2.6) and its partial derivatives (§2.2.11): each the standard's
//! shell around the core (ffi/fmu_state.rs for FMU states, core/derivatives.rs for the Jacobian).

use super::call::Call;
use super::common::with_instance;
use super::state_machine::{can_be_in, state_name};
use super::types::*;
use crate::core::{error, Outcome};
use crate::ffi::fmu_state;
use crate::ffi::values::{directional_derivative, Seeded as Arrays};
use crate::model::Model;

/// # Safety
/// Standard fmi3GetFMUState arguments.
#[inline]
pub unsafe fn get_fmu_state<M: Model>(c: fmi3Instance, state: *mut fmi3FMUState) -> fmi3Status {
    // SAFETY: as this function's contract.
    unsafe { with_instance::<M>(c, Call::GetFMUState, |inst| fmu_state::get(c, inst, state)) }
}

/// # Safety
/// Standard fmi3SetFMUState arguments.
#[inline]
pub unsafe fn set_fmu_state<M: Model>(c: fmi3Instance, state: fmi3FMUState) -> fmi3Status {
    // SAFETY: as this function's contract.
    unsafe { with_instance::<M>(c, Call::SetFMUState, |inst| fmu_state::set(inst, state, can_be_in, state_name)) }
}

/// # Safety
/// Standard fmi3FreeFMUState arguments.
#[inline]
pub unsafe fn free_fmu_state<M: Model>(c: fmi3Instance, state: *mut fmi3FMUState) -> fmi3Status {
    // SAFETY: as this function's contract.
    unsafe { with_instance::<M>(c, Call::FreeFMUState, |inst| fmu_state::free(inst, state)) }
}

/// # Safety
/// Standard fmi3SerializedFMUStateSize arguments.
#[inline]
pub unsafe fn serialized_fmu_state_size<M: Model>(
    c: fmi3Instance,
    state: fmi3FMUState,
    size: *mut usize,
) -> fmi3Status {
    // SAFETY: as this function's contract.
    unsafe { with_instance::<M>(c, Call::SerializedFMUStateSize, |inst| fmu_state::serialized_size(inst, state, size)) }
}

/// # Safety
/// Standard fmi3SerializeFMUState arguments.
#[inline]
pub unsafe fn serialize_fmu_state<M: Model>(
    c: fmi3Instance,
    state: fmi3FMUState,
    bytes: *mut fmi3Byte,
    size: usize,
) -> fmi3Status {
    // SAFETY: as this function's contract.
    unsafe { with_instance::<M>(c, Call::SerializeFMUState, |inst| fmu_state::serialize(inst, state, bytes, size)) }
}

/// # Safety
/// Standard fmi3DeserializeFMUState arguments.
#[inline]
pub unsafe fn deserialize_fmu_state<M: Model>(
    c: fmi3Instance,
    bytes: *const fmi3Byte,
    size: usize,
    state: *mut fmi3FMUState,
) -> fmi3Status {
    // SAFETY: as this function's contract.
    unsafe {
        with_instance::<M>(c, Call::DeserializeFMUState, |inst| fmu_state::deserialize(c, inst, bytes, size, state))
    }
}

/// Every variable is a scalar: one seed per known, one sensitivity per unknown.
fn check_lengths(n_knowns: usize, n_seed: usize, n_unknowns: usize, n_sensitivity: usize) -> Outcome {
    if n_seed != n_knowns {
        return Err(error(format!("nSeed = {n_seed}, nKnowns = {n_knowns}: every variable of this FMU is a scalar")));
    }
    if n_sensitivity != n_unknowns {
        return Err(error(format!(
            "nSensitivity = {n_sensitivity}, nUnknowns = {n_unknowns}: every variable of this FMU is a scalar"
        )));
    }
    Ok(())
}

/// The arrays of fmi3GetDirectionalDerivative (and of fmi3GetAdjointDerivative, which has the same).
pub struct Seeded {
    pub unknowns: *const fmi3ValueReference,
    pub n_unknowns: usize,
    pub knowns: *const fmi3ValueReference,
    pub n_knowns: usize,
    pub seed: *const fmi3Float64,
    pub n_seed: usize,
    pub sensitivity: *mut fmi3Float64,
    pub n_sensitivity: usize,
}

/// fmi3GetDirectionalDerivative: sensitivity = J seed, the core's (as fmi2GetDirectionalDerivative's).
///
/// # Safety
/// `c` is NULL or a live instance of this model; each array is NULL or valid for its length.
#[inline]
pub unsafe fn get_directional_derivative<M: Model>(c: fmi3Instance, a: Seeded) -> fmi3Status {
    // SAFETY: as this function's contract.
    unsafe {
        with_instance::<M>(c, Call::GetDirectionalDerivative, |inst| {
            check_lengths(a.n_knowns, a.n_seed, a.n_unknowns, a.n_sensitivity)?;
            let names = ["unknowns[]", "knowns[]", "seed[]", "sensitivity[]"];
            let arrays = Arrays {
                unknowns: a.unknowns,
                n_unknowns: a.n_unknowns,
                knowns: a.knowns,
                n_knowns: a.n_knowns,
                seed: a.seed,
                sensitivity: a.sensitivity,
                names,
            };
            directional_derivative(inst, arrays)
        })
    }
}

/// fmi3GetAdjointDerivative: not provided (providesAdjointDerivatives = false).
///
/// # Safety
/// `c` is NULL or a live instance of this model.
#[inline]
pub unsafe fn get_adjoint_derivative<M: Model>(c: fmi3Instance, _a: Seeded) -> fmi3Status {
    // SAFETY: as this function's contract.
    unsafe {
        with_instance::<M>(c, Call::GetAdjointDerivative, |_| {
            Err(error("not provided (providesAdjointDerivatives = false): fmi3GetDirectionalDerivative is"))
        })
    }
}
