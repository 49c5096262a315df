//! The value arrays of every standard's gets, directional derivative and output derivatives, on C
//! pointers: value references in, values out, where the importer may pass one buffer for both (args.rs,
//! item 5). What fmi2Get*, fmi3Get*, fmi2GetDirectionalDerivative, fmi3GetDirectionalDerivative,
//! fmi2GetRealOutputDerivatives and fmi3GetOutputDerivatives run inside `with_instance`; the hot path of a co-simulation's gets runs through [`refs_and_values`].

use super::args::{overlaps, slice, slice_mut};
use crate::core::log::Sink;
use crate::core::{Instance, Outcome};
use crate::model::Model;
use std::borrow::Cow;

/// `body` on `n` value references in and `n` values out, named `what` (`["vr[]", "value[]"]`) in a
/// refusal. Inlined into each get (as `with_instance` is): no codegen unit boundary of the model's crate
/// can leave the body behind a call (it did once, by chance of placement: +30 instructions a get).
///
/// # Safety
/// `vr` is an input array and `value` an output array of `n`, as the standard's contract says (NULL or
/// misaligned refused, else valid; they may overlap).
#[inline(always)]
pub(crate) unsafe fn refs_and_values<T>(
    vr: *const u32,
    value: *mut T,
    n: usize,
    what: [&str; 2],
    body: impl FnOnce(&[u32], &mut [T]) -> Outcome,
) -> Outcome {
    // SAFETY: as this function's contract.
    unsafe {
        let vrs = slice(vr, n, what[0])?;
        if overlaps(vr, n, value, n) {
            return values_over_refs(vr, value, n, what, body);
        }
        let out = slice_mut(value, n, what[1])?;
        body(vrs, out)
    }
}

/// [`refs_and_values`] with the values to be written over the value references (one buffer passed
/// twice): the references are copied first, so that no `&[u32]` and `&mut [T]` share memory and each
/// reference is read before any value overwrites it. Off the hot path.
///
/// # Safety
/// As [`refs_and_values`].
#[cold]
#[inline(never)]
unsafe fn values_over_refs<T>(
    vr: *const u32,
    value: *mut T,
    n: usize,
    what: [&str; 2],
    body: impl FnOnce(&[u32], &mut [T]) -> Outcome,
) -> Outcome {
    // SAFETY: as this function's contract; the slice of the references is not used after the copy (nor is
    // the caller's: a slice passed in would stay borrowed for the whole call).
    let vrs = unsafe { slice(vr, n, what[0])? }.to_vec();
    // SAFETY: as this function's contract, and no other slice of this memory is in use any more.
    let out = unsafe { slice_mut(value, n, what[1])? };
    body(&vrs, out)
}

/// The C arrays of a directional derivative, and the standard's names of each (unknowns, knowns, seed,
/// sensitivity) for a refusal. The seed has as many values as there are knowns, the sensitivity as many
/// as unknowns (every variable here is a scalar; FMI 3.0's separate counts are checked before).
pub(crate) struct Seeded {
    pub unknowns: *const u32,
    pub n_unknowns: usize,
    pub knowns: *const u32,
    pub n_knowns: usize,
    pub seed: *const f64,
    pub sensitivity: *mut f64,
    pub names: [&'static str; 4],
}

/// sensitivity = J seed, the core's: the body of every standard's directional derivative. An input array
/// that shares memory with the sensitivity (the seed in place, say) is copied before the output slice is
/// made, and so read as it was on entry.
///
/// # Safety
/// The arrays are input arrays (`unknowns` of `n_unknowns`, `knowns` and `seed` of `n_knowns`) and an
/// output array (`sensitivity` of `n_unknowns`), as the standard's contract says.
#[inline]
pub(crate) unsafe fn directional_derivative<M: Model, S: Sink>(inst: &mut Instance<M, S>, a: Seeded) -> Outcome {
    let [unknowns_name, knowns_name, seed_name, sensitivity_name] = a.names;
    let (nu, nk) = (a.n_unknowns, a.n_knowns);
    // SAFETY: as this function's contract.
    unsafe {
        let unknowns = copied_if(slice(a.unknowns, nu, unknowns_name)?, overlaps(a.unknowns, nu, a.sensitivity, nu));
        let knowns = copied_if(slice(a.knowns, nk, knowns_name)?, overlaps(a.knowns, nk, a.sensitivity, nu));
        let seed = copied_if(slice(a.seed, nk, seed_name)?, overlaps(a.seed, nk, a.sensitivity, nu));
        let sensitivity = slice_mut(a.sensitivity, nu, sensitivity_name)?;
        inst.directional_derivative(&unknowns, &knowns, &seed, sensitivity)
    }
}

/// The output derivatives of `n` (value reference, order) pairs into `values` (FMI 2.0 §4.2.1, FMI 3.0
/// §4.2.1: one value per pair, every variable a scalar), named `names` (value references, orders, values)
/// in a refusal: the body of fmi2GetRealOutputDerivatives and fmi3GetOutputDerivatives. An input array
/// that shares memory with the values is copied first, and so read as it was on entry.
///
/// # Safety
/// `vr` and `orders` are input arrays and `values` an output array of `n`, as the standard's contract says.
#[inline]
pub(crate) unsafe fn output_derivatives<M: Model, S: Sink>(
    inst: &mut Instance<M, S>,
    vr: *const u32,
    orders: *const i32,
    values: *mut f64,
    n: usize,
    names: [&str; 3],
) -> Outcome {
    // SAFETY: as this function's contract.
    unsafe {
        let vrs = copied_if(slice(vr, n, names[0])?, overlaps(vr, n, values, n));
        let orders = copied_if(slice(orders, n, names[1])?, overlaps(orders, n, values, n));
        let out = slice_mut(values, n, names[2])?;
        inst.get_output_derivatives(&vrs, &orders, out)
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
