//! fmi3Get and fmi3Set of every FMI 3.0 type: Float64, Int32 and Boolean, the types of the variable
//! tables, through the core; every other type answered from the declarations (no variable has it). The
//! hot path of a co-simulation (set inputs, step, get outputs) runs through here. Every variable is a
//! scalar, so nValues must equal nValueReferences. The independent variable `time`, which FMI 3.0 requires
//! declared (description/fmi3_xml.rs gives it the value reference after the table's last), is read here.

use super::call::Call;
use super::common::{with_instance, Fmi3Instance};
use super::types::*;
use crate::core::{error, Notice, Outcome};
use crate::ffi::args::slice;
use crate::ffi::values::refs_and_values;
use crate::model::{Model, Type, VariableSet};

/// The value reference of the independent variable `time`: the one after the table's last.
pub fn time_vr<M: Model>() -> u32 {
    M::Var::ALL.len() as u32
}

/// The standard's names of a get's or set's arrays, for a refusal.
const NAMES: [&str; 2] = ["valueReferences[]", "values[]"];

/// Every variable here is a scalar: one value per value reference.
#[inline(always)]
fn check_counts(n_vrs: usize, n_values: usize) -> Outcome {
    if n_values != n_vrs {
        return Err(scalar_counts(n_vrs, n_values));
    }
    Ok(())
}

#[cold]
#[inline(never)]
fn scalar_counts(n_vrs: usize, n_values: usize) -> Notice {
    error(format!("nValues = {n_values}, nValueReferences = {n_vrs}: every variable of this FMU is a scalar"))
}

/// A get of Float64 values that names `time`, which the core does not hold: taken apart; off the hot path.
#[cold]
#[inline(never)]
fn get_with_time<M: Model>(inst: &mut Fmi3Instance<M>, vrs: &[u32], out: &mut [f64], refusal: Notice) -> Outcome {
    let time = time_vr::<M>();
    if !vrs.contains(&time) {
        return Err(refusal);
    }
    let others: Vec<u32> = vrs.iter().copied().filter(|&vr| vr != time).collect();
    let mut values = vec![0.0; others.len()];
    inst.get(Type::Real, &others, &mut values, |x| x)?;
    let mut values = values.into_iter();
    for (slot, &vr) in out.iter_mut().zip(vrs) {
        *slot = if vr == time { inst.time() } else { values.next().unwrap_or(f64::NAN) };
    }
    Ok(())
}

/// The body of every fmi3Get{Float64,Int32,Boolean}, inlined into each (as `with_instance` is): the call,
/// the type and the conversion are then constants there.
///
/// # Safety
/// The arguments of those calls, as the standard defines them.
#[inline(always)]
#[allow(clippy::too_many_arguments)] // the C function's five and three constants, all folded by inlining
unsafe fn get<M: Model, T>(
    c: fmi3Instance,
    call: Call,
    ty: Type,
    vr: *const fmi3ValueReference,
    n_vrs: usize,
    value: *mut T,
    n_values: usize,
    convert: impl Fn(f64) -> T,
) -> fmi3Status {
    // SAFETY: the caller keeps this function's `# Safety` contract: `c` is NULL or a live instance of
    // this model, and every other pointer is NULL or valid for the length the standard gives it.
    unsafe {
        with_instance::<M>(c, call, |inst| {
            check_counts(n_vrs, n_values)?;
            refs_and_values(vr, value, n_vrs, NAMES, |vrs, out| inst.get(ty, vrs, out, convert))
        })
    }
}

/// The body of every fmi3Set{Float64,Int32,Boolean}, inlined into each as [`get`] is.
///
/// # Safety
/// The arguments of those calls, as the standard defines them.
#[inline(always)]
#[allow(clippy::too_many_arguments)] // the C function's five and three constants, all folded by inlining
unsafe fn set<M: Model, T: Copy>(
    c: fmi3Instance,
    call: Call,
    ty: Type,
    vr: *const fmi3ValueReference,
    n_vrs: usize,
    value: *const T,
    n_values: usize,
    convert: impl Fn(T) -> f64,
) -> fmi3Status {
    // SAFETY: the caller keeps this function's `# Safety` contract: `c` is NULL or a live instance of
    // this model, and every other pointer is NULL or valid for the length the standard gives it.
    unsafe {
        with_instance::<M>(c, call, |inst| {
            check_counts(n_vrs, n_values)?;
            let vrs = slice(vr, n_vrs, NAMES[0])?;
            // As long as vrs (both are n): the compiler drops the bounds check of values[i], i < vrs.len().
            let values = &slice(value, n_values, NAMES[1])?[..vrs.len()];
            inst.set(ty, vrs, |i| convert(values[i])).map_err(|refusal| set_time_refusal::<M>(vrs, refusal))
        })
    }
}

/// The refusal of a set that names `time`: what sets it instead; off the hot path.
#[cold]
#[inline(never)]
fn set_time_refusal<M: Model>(vrs: &[u32], refusal: Notice) -> Notice {
    if !vrs.contains(&time_vr::<M>()) {
        return refusal;
    }
    error(format!(
        "value reference {} is time, the independent variable: fmi3DoStep advances it (co-simulation), fmi3SetTime \
         sets it (model exchange)",
        time_vr::<M>()
    ))
}

/// # Safety
/// Standard fmi3GetFloat64 arguments.
#[inline]
pub unsafe fn get_float64<M: Model>(
    c: fmi3Instance,
    vr: *const fmi3ValueReference,
    n_vrs: usize,
    value: *mut fmi3Float64,
    n_values: usize,
) -> fmi3Status {
    // SAFETY: as this function's contract.
    unsafe {
        with_instance::<M>(c, Call::GetFloat64, |inst| {
            check_counts(n_vrs, n_values)?;
            refs_and_values(vr, value, n_vrs, NAMES, |vrs, out| match inst.get(Type::Real, vrs, out, |x| x) {
                Ok(()) => Ok(()),
                Err(refusal) => get_with_time(inst, vrs, out, refusal),
            })
        })
    }
}

/// # Safety
/// Standard fmi3GetInt32 arguments.
#[inline]
pub unsafe fn get_int32<M: Model>(
    c: fmi3Instance,
    vr: *const fmi3ValueReference,
    n_vrs: usize,
    value: *mut fmi3Int32,
    n_values: usize,
) -> fmi3Status {
    // SAFETY: as this function's contract.
    unsafe { get::<M, _>(c, Call::GetInt32, Type::Integer, vr, n_vrs, value, n_values, |x| x as fmi3Int32) }
}

/// # Safety
/// Standard fmi3GetBoolean arguments.
#[inline]
pub unsafe fn get_boolean<M: Model>(
    c: fmi3Instance,
    vr: *const fmi3ValueReference,
    n_vrs: usize,
    value: *mut fmi3Boolean,
    n_values: usize,
) -> fmi3Status {
    // SAFETY: as this function's contract.
    unsafe { get::<M, _>(c, Call::GetBoolean, Type::Boolean, vr, n_vrs, value, n_values, |x| boolean(x != 0.0)) }
}

/// # Safety
/// Standard fmi3SetFloat64 arguments.
#[inline]
pub unsafe fn set_float64<M: Model>(
    c: fmi3Instance,
    vr: *const fmi3ValueReference,
    n_vrs: usize,
    value: *const fmi3Float64,
    n_values: usize,
) -> fmi3Status {
    // SAFETY: as this function's contract.
    unsafe { set::<M, _>(c, Call::SetFloat64, Type::Real, vr, n_vrs, value, n_values, |x| x) }
}

/// # Safety
/// Standard fmi3SetInt32 arguments.
#[inline]
pub unsafe fn set_int32<M: Model>(
    c: fmi3Instance,
    vr: *const fmi3ValueReference,
    n_vrs: usize,
    value: *const fmi3Int32,
    n_values: usize,
) -> fmi3Status {
    // SAFETY: as this function's contract.
    unsafe { set::<M, _>(c, Call::SetInt32, Type::Integer, vr, n_vrs, value, n_values, |x| x as f64) }
}

/// # Safety
/// Standard fmi3SetBoolean arguments.
#[inline]
pub unsafe fn set_boolean<M: Model>(
    c: fmi3Instance,
    vr: *const fmi3ValueReference,
    n_vrs: usize,
    value: *const fmi3Boolean,
    n_values: usize,
) -> fmi3Status {
    // SAFETY: as this function's contract.
    unsafe {
        set::<M, _>(c, Call::SetBoolean, Type::Boolean, vr, n_vrs, value, n_values, |x| {
            if x != fmi3False {
                1.0
            } else {
                0.0
            }
        })
    }
}

/// The answer to a get or set of a type no variable of this FMU has (Float32, the other integer types,
/// String, Binary): OK for no value references, else the first one named with its own type.
pub(crate) fn no_variables_of<M: Model>(vrs: &[u32], type_name: &str) -> Outcome {
    let Some(&vr) = vrs.first() else { return Ok(()) };
    if vr == time_vr::<M>() {
        return Err(error(format!("value reference {vr} is time (Float64), not {type_name}")));
    }
    let v = M::Var::from_vr(vr).ok_or_else(|| error(format!("unknown value reference {vr}")))?;
    let spec = v.spec();
    Err(error(format!(
        "value reference {vr} is {} ({}), not {type_name}: this FMU has no {type_name} variables",
        spec.name,
        spec.ty.fmi3_name()
    )))
}

/// The body of every get and set of a type no variable has: the arrays checked as for any type, then
/// `no_variables_of`.
///
/// # Safety
/// `vr` is NULL or valid for `n_vrs` reads; `values` is NULL or points at the importer's array.
#[inline]
pub unsafe fn other_type<M: Model, T>(
    c: fmi3Instance,
    call: Call,
    type_name: &'static str,
    vr: *const fmi3ValueReference,
    n_vrs: usize,
    values: *const T,
    n_values: usize,
) -> fmi3Status {
    // SAFETY: as this function's contract.
    unsafe {
        with_instance::<M>(c, call, |_| {
            check_counts(n_vrs, n_values)?;
            let vrs = slice(vr, n_vrs, NAMES[0])?;
            // Checked, never read or written: a shared slice, which may overlap valueReferences[].
            slice(values, n_values, NAMES[1])?;
            no_variables_of::<M>(vrs, type_name)
        })
    }
}
