//! fmi2Get and fmi2Set of every type, and fmi2GetDirectionalDerivative: the values of an instance, for
//! both interfaces. The hot path of a co-simulation (set inputs, step, get outputs) runs through here.

use super::call::Call;
use super::common::{with_instance, Fmi2Instance};
use super::types::*;
use crate::core::{error, Outcome};
use crate::ffi::args::{overlaps, slice, slice_mut};
use crate::model::{Model, Type};
use std::borrow::Cow;

/// The body of every fmi2Get{Real,Integer,Boolean}. Inlined into each (as `with_instance` is): the call,
/// the type and the conversion are then constants there, and no codegen unit boundary of the model's
/// crate can leave the body behind a call (it did once, by chance of placement: +30 instructions a get).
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
            let vrs = slice(vr, n, "vr[]")?;
            if overlaps(vr, n, value, n) {
                return get_over_references(inst, ty, vr, n, value, convert);
            }
            let out = slice_mut(value, n, "value[]")?;
            inst.get(ty, vrs, out, convert)
        })
    }
}

/// [`get`] with the values to be written over the value references (one buffer passed twice): the
/// references are copied first, so that no `&[u32]` and `&mut [T]` share memory and each reference is
/// read before any value overwrites it. Off the hot path.
///
/// # Safety
/// As [`get`].
#[cold]
#[inline(never)]
unsafe fn get_over_references<M: Model, T>(
    inst: &mut Fmi2Instance<M>,
    ty: Type,
    vr: *const fmi2ValueReference,
    n: usize,
    value: *mut T,
    convert: impl Fn(f64) -> T,
) -> Outcome {
    // SAFETY: as this function's contract; the slice of the references is not used after the copy (nor is
    // the caller's: a slice passed in would stay borrowed for the whole call).
    let vrs = unsafe { slice(vr, n, "vr[]")? }.to_vec();
    // SAFETY: as this function's contract, and no other slice of this memory is in use any more.
    let out = unsafe { slice_mut(value, n, "value[]")? };
    inst.get(ty, &vrs, out, convert)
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
            // An input array that shares memory with dvUnknown (dvKnown in place, say) is copied before
            // the output slice is made, and so read as it was on entry.
            let unknowns = copied_if(
                slice(unknown, n_unknown, "vUnknown_ref[]")?,
                overlaps(unknown, n_unknown, dv_unknown, n_unknown),
            );
            let knowns =
                copied_if(slice(known, n_known, "vKnown_ref[]")?, overlaps(known, n_known, dv_unknown, n_unknown));
            let seed =
                copied_if(slice(dv_known, n_known, "dvKnown[]")?, overlaps(dv_known, n_known, dv_unknown, n_unknown));
            let dv_unknown = slice_mut(dv_unknown, n_unknown, "dvUnknown[]")?;
            inst.directional_derivative(&unknowns, &knowns, &seed, dv_unknown)
        })
    }
}

/// The slice itself, or a copy of it where it shares memory with an output.
fn copied_if<T: Clone>(s: &[T], copy: bool) -> Cow<'_, [T]> {
    if copy {
        Cow::Owned(s.to_vec())
    } else {
        Cow::Borrowed(s)
    }
}
