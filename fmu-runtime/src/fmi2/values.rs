//! fmi2Get and fmi2Set of every type, and fmi2GetDirectionalDerivative: the values of an instance, for
//! both interfaces. The hot path of a co-simulation (set inputs, step, get outputs) runs through here.

use super::call::Call;
use super::common::with_instance;
use super::types::*;
use crate::core::error;
use crate::ffi::args::slice;
use crate::ffi::values::{directional_derivative, refs_and_values, Seeded};
use crate::model::{Model, Type};

/// The body of every fmi2Get{Real,Integer,Boolean}. Inlined into each (as `with_instance` and
/// `refs_and_values` are): the call, the type and the conversion are then constants there.
///
/// # Safety
/// As the function that calls this one: [the C functions' contract](crate::fmi2#the-c-functions-contract), with
/// `c` a component, `vr` an input array and `value` an output array, each of `n`.
#[inline(always)]
unsafe fn get<M: Model, T>(
    c: fmi2Component,
    call: Call,
    ty: Type,
    vr: *const fmi2ValueReference,
    n: usize,
    value: *mut T,
    convert: impl Fn(f64) -> T,
) -> fmi2Status {
    // SAFETY: the caller keeps this function's `# Safety` contract, which is what the checks of ffi/ and
    // the calls below rely on.
    unsafe {
        with_instance::<M>(c, call, |inst| {
            refs_and_values(vr, value, n, ["vr[]", "value[]"], |vrs, out| inst.get(ty, vrs, out, convert))
        })
    }
}

/// The body of every fmi2Set{Real,Integer,Boolean}, inlined into each as [`get`] is.
///
/// # Safety
/// As the function that calls this one: [the C functions' contract](crate::fmi2#the-c-functions-contract), with
/// `c` a component, `vr` and `value` input arrays of `n`.
#[inline(always)]
unsafe fn set<M: Model, T: Copy>(
    c: fmi2Component,
    call: Call,
    ty: Type,
    vr: *const fmi2ValueReference,
    n: usize,
    value: *const T,
    convert: impl Fn(T) -> f64,
) -> fmi2Status {
    // SAFETY: the caller keeps this function's `# Safety` contract, which is what the checks of ffi/ and
    // the calls below rely on.
    unsafe {
        with_instance::<M>(c, call, |inst| {
            let vrs = slice(vr, n, "vr[]")?;
            // As long as vrs (both are n): the compiler drops the bounds check of values[i], i < vrs.len().
            let values = &slice(value, n, "value[]")?[..vrs.len()];
            inst.set(ty, vrs, |i| convert(values[i]))
        })
    }
}

/// # Safety
/// [the C functions' contract](crate::fmi2#the-c-functions-contract): `c` a component; `vr` an input array and
/// `value` an output array, each of `n`.
#[inline]
pub unsafe fn get_real<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    n: usize,
    value: *mut fmi2Real,
) -> fmi2Status {
    // SAFETY: the caller keeps this function's `# Safety` contract, which is what the checks of ffi/ and
    // the calls below rely on.
    unsafe { get::<M, _>(c, Call::GetReal, Type::Real, vr, n, value, |x| x) }
}

/// # Safety
/// [the C functions' contract](crate::fmi2#the-c-functions-contract): `c` a component; `vr` an input array and
/// `value` an output array, each of `n`.
#[inline]
pub unsafe fn get_integer<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    n: usize,
    value: *mut fmi2Integer,
) -> fmi2Status {
    // SAFETY: the caller keeps this function's `# Safety` contract, which is what the checks of ffi/ and
    // the calls below rely on.
    unsafe { get::<M, _>(c, Call::GetInteger, Type::Integer, vr, n, value, |x| x as fmi2Integer) }
}

/// # Safety
/// [the C functions' contract](crate::fmi2#the-c-functions-contract): `c` a component; `vr` an input array and
/// `value` an output array, each of `n`.
#[inline]
pub unsafe fn get_boolean<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    n: usize,
    value: *mut fmi2Boolean,
) -> fmi2Status {
    // SAFETY: the caller keeps this function's `# Safety` contract, which is what the checks of ffi/ and
    // the calls below rely on.
    unsafe {
        get::<M, _>(c, Call::GetBoolean, Type::Boolean, vr, n, value, |x| if x != 0.0 { fmi2True } else { fmi2False })
    }
}

/// # Safety
/// [the C functions' contract](crate::fmi2#the-c-functions-contract): `c` a component; `vr` an input array and
/// `value` an output array, each of `n` (the models here have no String variables: nothing is written).
#[inline]
pub unsafe fn get_string<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    n: usize,
    value: *mut fmi2String,
) -> fmi2Status {
    // SAFETY: the caller keeps this function's `# Safety` contract, which is what the checks of ffi/ and
    // the calls below rely on.
    unsafe {
        with_instance::<M>(c, Call::GetString, |_| {
            let vrs = slice(vr, n, "vr[]")?;
            // Checked, never written: a shared slice, which may overlap vr[].
            slice(value as *const fmi2String, n, "value[]")?;
            match vrs.first() {
                Some(vr) => Err(error(format!("value reference {vr}: this model has no String variables"))),
                None => Ok(()),
            }
        })
    }
}

/// # Safety
/// [the C functions' contract](crate::fmi2#the-c-functions-contract): `c` a component; `vr` and `value` input
/// arrays of `n`.
#[inline]
pub unsafe fn set_real<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    n: usize,
    value: *const fmi2Real,
) -> fmi2Status {
    // SAFETY: the caller keeps this function's `# Safety` contract, which is what the checks of ffi/ and
    // the calls below rely on.
    unsafe { set::<M, _>(c, Call::SetReal, Type::Real, vr, n, value, |x| x) }
}

/// # Safety
/// [the C functions' contract](crate::fmi2#the-c-functions-contract): `c` a component; `vr` and `value` input
/// arrays of `n`.
#[inline]
pub unsafe fn set_integer<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    n: usize,
    value: *const fmi2Integer,
) -> fmi2Status {
    // SAFETY: the caller keeps this function's `# Safety` contract, which is what the checks of ffi/ and
    // the calls below rely on.
    unsafe { set::<M, _>(c, Call::SetInteger, Type::Integer, vr, n, value, |x| x as f64) }
}

/// # Safety
/// [the C functions' contract](crate::fmi2#the-c-functions-contract): `c` a component; `vr` and `value` input
/// arrays of `n`.
#[inline]
pub unsafe fn set_boolean<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    n: usize,
    value: *const fmi2Boolean,
) -> fmi2Status {
    // SAFETY: the caller keeps this function's `# Safety` contract, which is what the checks of ffi/ and
    // the calls below rely on.
    unsafe { set::<M, _>(c, Call::SetBoolean, Type::Boolean, vr, n, value, |x| if x != fmi2False { 1.0 } else { 0.0 }) }
}

/// # Safety
/// [the C functions' contract](crate::fmi2#the-c-functions-contract): `c` a component; `vr` and `value` input
/// arrays of `n` (the models here have no String variables: the strings are not read).
#[inline]
pub unsafe fn set_string<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    n: usize,
    value: *const fmi2String,
) -> fmi2Status {
    // SAFETY: the caller keeps this function's `# Safety` contract, which is what the checks of ffi/ and
    // the calls below rely on.
    unsafe {
        with_instance::<M>(c, Call::SetString, |_| {
            let vrs = slice(vr, n, "vr[]")?;
            slice(value, n, "value[]")?;
            match vrs.first() {
                Some(vr) => Err(error(format!("value reference {vr}: this model has no String variables"))),
                None => Ok(()),
            }
        })
    }
}

/// # Safety
/// [the C functions' contract](crate::fmi2#the-c-functions-contract): `c` a component; `unknown` an input array
/// of `n_unknown`, `known` and `dv_known` input arrays of `n_known`, `dv_unknown` an output array of `n_unknown`.
#[inline]
pub unsafe fn get_directional_derivative<M: Model>(
    c: fmi2Component,
    unknown: *const fmi2ValueReference,
    n_unknown: usize,
    known: *const fmi2ValueReference,
    n_known: usize,
    dv_known: *const fmi2Real,
    dv_unknown: *mut fmi2Real,
) -> fmi2Status {
    // SAFETY: the caller keeps this function's `# Safety` contract, which is what the checks of ffi/ and
    // the calls below rely on.
    unsafe {
        with_instance::<M>(c, Call::GetDirectionalDerivative, |inst| {
            let names = ["vUnknown_ref[]", "vKnown_ref[]", "dvKnown[]", "dvUnknown[]"];
            let (knowns, seed, sensitivity) = (known, dv_known, dv_unknown);
            let a = Seeded {
                unknowns: unknown,
                n_unknowns: n_unknown,
                knowns,
                n_knowns: n_known,
                seed,
                sensitivity,
                names,
            };
            directional_derivative(inst, a)
        })
    }
}
