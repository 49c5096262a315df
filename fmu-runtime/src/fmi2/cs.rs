//! The functions only FMI 2.0 co-simulation has (§4.2): the input and output derivatives
//! (core/time_derivatives.rs), the step, its cancellation and status.

use super::call::Call;
use super::common::with_instance;
use super::types::*;
use crate::core::{error, Notice};
use crate::ffi::args::{out, slice};
use crate::ffi::values::output_derivatives;
use crate::model::Model;
use std::ffi::c_int;

/// # Safety
/// [the C functions' contract](crate::fmi2#the-c-functions-contract): `c` a component (the arrays are not read:
/// the call is refused).
#[inline]
pub unsafe fn set_real_input_derivatives<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    n: usize,
    order: *const fmi2Integer,
    value: *const fmi2Real,
) -> fmi2Status {
    // SAFETY: the caller keeps this function's `# Safety` contract, which is what the checks of ffi/ and
    // the calls below rely on.
    unsafe {
        with_instance::<M>(c, Call::SetRealInputDerivatives, |inst| {
            let vrs = slice(vr, n, "vr[]")?;
            let orders = slice(order, n, "order[]")?;
            let values = slice(value, n, "value[]")?;
            inst.set_input_derivatives(vrs, orders, values)
        })
    }
}

/// # Safety
/// [the C functions' contract](crate::fmi2#the-c-functions-contract): `c` a component; `vr` and `order`
/// input arrays and `value` an output array, each of `n`.
#[inline]
pub unsafe fn get_real_output_derivatives<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    n: usize,
    order: *const fmi2Integer,
    value: *mut fmi2Real,
) -> fmi2Status {
    // SAFETY: the caller keeps this function's `# Safety` contract, which is what the checks of ffi/ and
    // the calls below rely on.
    unsafe {
        with_instance::<M>(c, Call::GetRealOutputDerivatives, |inst| {
            output_derivatives(inst, vr, order, value, n, ["vr[]", "order[]", "value[]"])
        })
    }
}

/// # Safety
/// [the C functions' contract](crate::fmi2#the-c-functions-contract): `c` a component.
#[inline]
pub unsafe fn do_step<M: Model>(
    c: fmi2Component,
    current_communication_point: fmi2Real,
    communication_step_size: fmi2Real,
    _no_set_fmu_state_prior: fmi2Boolean,
) -> fmi2Status {
    // SAFETY: the caller keeps this function's `# Safety` contract, which is what the checks of ffi/ and
    // the calls below rely on.
    unsafe {
        with_instance::<M>(c, Call::DoStep, |inst| inst.do_step(current_communication_point, communication_step_size))
    }
}

/// # Safety
/// [the C functions' contract](crate::fmi2#the-c-functions-contract): `c` a component.
#[inline]
pub unsafe fn cancel_step<M: Model>(c: fmi2Component) -> fmi2Status {
    // SAFETY: the caller keeps this function's `# Safety` contract, which is what the checks of ffi/ and
    // the calls below rely on.
    unsafe { with_instance::<M>(c, Call::CancelStep, |_| Ok(())) }
}

fn unsupported_status(kind: c_int, type_name: &str) -> Notice {
    error(format!("status kind {kind} is not available as {type_name}"))
}

/// # Safety
/// [the C functions' contract](crate::fmi2#the-c-functions-contract): `c` a component; `value` an out-parameter.
#[inline]
pub unsafe fn get_status<M: Model>(c: fmi2Component, kind: c_int, value: *mut fmi2Status) -> fmi2Status {
    // SAFETY: the caller keeps this function's `# Safety` contract, which is what the checks of ffi/ and
    // the calls below rely on.
    unsafe {
        with_instance::<M>(c, Call::GetStatus, |_| {
            out(value, "value")?;
            // fmi2DoStepStatus and fmi2PendingStatus are only defined while an asynchronous step is pending.
            Err(unsupported_status(kind, "fmi2Status (no asynchronous step is pending)"))
        })
    }
}

/// # Safety
/// [the C functions' contract](crate::fmi2#the-c-functions-contract): `c` a component; `value` an out-parameter.
#[inline]
pub unsafe fn get_real_status<M: Model>(c: fmi2Component, kind: c_int, value: *mut fmi2Real) -> fmi2Status {
    // SAFETY: the caller keeps this function's `# Safety` contract, which is what the checks of ffi/ and
    // the calls below rely on.
    unsafe {
        with_instance::<M>(c, Call::GetRealStatus, |inst| {
            let value = out(value, "value")?;
            if kind != status_kind::LAST_SUCCESSFUL_TIME {
                return Err(unsupported_status(kind, "Real"));
            }
            *value = inst.time();
            Ok(())
        })
    }
}

/// # Safety
/// [the C functions' contract](crate::fmi2#the-c-functions-contract): `c` a component; `value` an out-parameter.
#[inline]
pub unsafe fn get_integer_status<M: Model>(c: fmi2Component, kind: c_int, value: *mut fmi2Integer) -> fmi2Status {
    // SAFETY: the caller keeps this function's `# Safety` contract, which is what the checks of ffi/ and
    // the calls below rely on.
    unsafe {
        with_instance::<M>(c, Call::GetIntegerStatus, |_| {
            out(value, "value")?;
            Err(unsupported_status(kind, "Integer"))
        })
    }
}

/// # Safety
/// [the C functions' contract](crate::fmi2#the-c-functions-contract): `c` a component; `value` an out-parameter.
#[inline]
pub unsafe fn get_boolean_status<M: Model>(c: fmi2Component, kind: c_int, value: *mut fmi2Boolean) -> fmi2Status {
    // SAFETY: the caller keeps this function's `# Safety` contract, which is what the checks of ffi/ and
    // the calls below rely on.
    unsafe {
        with_instance::<M>(c, Call::GetBooleanStatus, |inst| {
            let value = out(value, "value")?;
            if kind != status_kind::TERMINATED {
                return Err(unsupported_status(kind, "Boolean"));
            }
            *value = if inst.is_terminated() { fmi2True } else { fmi2False };
            Ok(())
        })
    }
}

/// # Safety
/// [the C functions' contract](crate::fmi2#the-c-functions-contract): `c` a component; `value` an out-parameter.
#[inline]
pub unsafe fn get_string_status<M: Model>(c: fmi2Component, kind: c_int, value: *mut fmi2String) -> fmi2Status {
    // SAFETY: the caller keeps this function's `# Safety` contract, which is what the checks of ffi/ and
    // the calls below rely on.
    unsafe {
        with_instance::<M>(c, Call::GetStringStatus, |_| {
            out(value, "value")?;
            Err(unsupported_status(kind, "String (no asynchronous step is pending)"))
        })
    }
}
