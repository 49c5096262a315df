//! The pointer contract of the C arguments, in one place: every array and out-parameter a C function
//! receives becomes a slice, a reference or a raw writer here, or a notice naming the argument.
//!
//! Checked (issue 24, item 6): NULL (with n > 0), the alignment of the type, and that n values fit in
//! memory (`n * size_of::<T>() <= isize::MAX`); each is refused with a message naming the argument, where
//! making a slice of it would be undefined. What cannot be checked, and the caller guarantees: that the
//! memory is valid for the n values and not changed by anyone else during the call.
//!
//! Arguments may overlap (item 5: C lets a caller pass one buffer twice). Inputs are shared slices, which
//! may overlap each other; an output may overlap an input, so a function with an output array either
//! checks with [`overlaps`] and copies its inputs first, or writes through a [`Writer`] after its last
//! use of every input slice. Two outputs that may overlap are two writers, never two `&mut`.

use crate::core::{error, Notice};

/// A C array as a slice; a notice naming `what` for a NULL pointer with n > 0 (n == 0 takes any
/// pointer), a misaligned one, or an n no array can have.
///
/// # Safety
/// `ptr` is NULL, misaligned, or valid for reads of `n` values of `T`, not written by anyone during `'a`.
#[inline(always)]
pub(crate) unsafe fn slice<'a, T>(ptr: *const T, n: usize, what: &str) -> Result<&'a [T], Notice> {
    if n == 0 {
        return Ok(&[]);
    }
    check::<T>(ptr, n, what)?;
    // SAFETY: non-NULL, aligned, n values fit in isize (checked); valid as this function's contract.
    Ok(unsafe { std::slice::from_raw_parts(ptr, n) })
}

/// [`slice`] for an output array.
///
/// # Safety
/// `ptr` is NULL, misaligned, or valid for writes of `n` values of `T`, and no other reference to that
/// memory (another argument's slice: see [`overlaps`]) is in use during `'a`.
#[inline(always)]
pub(crate) unsafe fn slice_mut<'a, T>(ptr: *mut T, n: usize, what: &str) -> Result<&'a mut [T], Notice> {
    if n == 0 {
        return Ok(&mut []);
    }
    check::<T>(ptr, n, what)?;
    // SAFETY: non-NULL, aligned, n values fit in isize (checked); valid and unaliased as this function's
    // contract.
    Ok(unsafe { std::slice::from_raw_parts_mut(ptr, n) })
}

/// NULL, alignment and size: what `from_raw_parts` requires beyond validity.
#[inline(always)]
fn check<T>(ptr: *const T, n: usize, what: &str) -> Result<(), Notice> {
    if ptr.is_null() {
        return Err(null(what));
    }
    if (ptr as usize) % std::mem::align_of::<T>() != 0 {
        return Err(misaligned::<T>(ptr as usize, what));
    }
    if std::mem::size_of::<T>() > 0 && n > isize::MAX as usize / std::mem::size_of::<T>() {
        return Err(too_long::<T>(n, what));
    }
    Ok(())
}

/// The refusal of a NULL argument, named as the standard names it.
#[cold]
pub(crate) fn null(what: &str) -> Notice {
    error(format!("{what} is NULL"))
}

#[cold]
#[inline(never)]
fn misaligned<T>(address: usize, what: &str) -> Notice {
    let align = std::mem::align_of::<T>();
    error(format!("{what} is not aligned: its address {address:#x} is not a multiple of {align}"))
}

#[cold]
#[inline(never)]
fn too_long<T>(n: usize, what: &str) -> Notice {
    let size = std::mem::size_of::<T>();
    error(format!("{what}: n = {n} values of {size} bytes do not fit in memory"))
}

/// Whether the `na` values of `A` at `a` and the `nb` values of `B` at `b` share a byte: two
/// subtractions and two compares (wrapping: for any pointers a plain answer, never an overflow), cheap
/// enough for the hot path, where a function with an output then takes a copy of its inputs only when
/// the importer did pass one buffer twice. The counts are those [`slice`] accepts, so their sizes fit.
#[inline(always)]
pub(crate) fn overlaps<A, B>(a: *const A, na: usize, b: *const B, nb: usize) -> bool {
    let (a, b) = (a as usize, b as usize);
    let (a_len, b_len) = (na.wrapping_mul(std::mem::size_of::<A>()), nb.wrapping_mul(std::mem::size_of::<B>()));
    b.wrapping_sub(a) < a_len || a.wrapping_sub(b) < b_len
}

/// An input struct as a reference; a notice naming `what` for NULL or a misaligned pointer.
///
/// # Safety
/// `ptr` is NULL, misaligned, or valid for reads of one `T`, not written by anyone during `'a`.
#[inline(always)]
pub(crate) unsafe fn reference<'a, T>(ptr: *const T, what: &str) -> Result<&'a T, Notice> {
    check::<T>(ptr, 1, what)?;
    // SAFETY: non-NULL and aligned (checked); valid as this function's contract.
    Ok(unsafe { &*ptr })
}

/// An out-parameter as a reference; a notice naming `what` for NULL or a misaligned pointer.
///
/// # Safety
/// `ptr` is NULL, misaligned, or valid for reads and writes of one `T`, and no other reference to it is
/// in use for the reference's lifetime (use a [`Writer`] where another argument may point to it).
#[inline(always)]
pub(crate) unsafe fn out<'a, T>(ptr: *mut T, what: &str) -> Result<&'a mut T, Notice> {
    check::<T>(ptr, 1, what)?;
    // SAFETY: non-NULL and aligned (checked); valid and unaliased as this function's contract.
    Ok(unsafe { &mut *ptr })
}

/// An out-parameter written through its raw pointer, never through a reference: two writers may point
/// to one place (fmi2CompletedIntegratorStep's two flags in one variable), and a writer may point into an
/// input array, provided it writes after the input's last use.
pub(crate) struct Writer<T>(*mut T);

impl<T: Copy> Writer<T> {
    /// A writer for `ptr`; a notice naming `what` for NULL or a misaligned pointer.
    ///
    /// # Safety
    /// `ptr` is NULL, misaligned, or valid for reads and writes of one `T` while the writer is used.
    #[inline(always)]
    pub(crate) unsafe fn new(ptr: *mut T, what: &str) -> Result<Self, Notice> {
        check::<T>(ptr, 1, what)?;
        Ok(Writer(ptr))
    }

    /// The value there now.
    ///
    /// # Safety
    /// No `&mut` to that memory is in use (the arguments are only ever made into shared slices and
    /// writers while a writer lives).
    #[inline(always)]
    pub(crate) unsafe fn read(&self) -> T {
        // SAFETY: valid (checked by `new`, the pointer as its contract); no `&mut` (this contract).
        unsafe { self.0.read() }
    }

    /// Writes `value`.
    ///
    /// # Safety
    /// No reference to that memory (an input slice of another argument) is used after this write.
    #[inline(always)]
    pub(crate) unsafe fn write(&self, value: T) {
        // SAFETY: valid (checked by `new`, the pointer as its contract); no reference in use after it.
        unsafe { self.0.write(value) }
    }
}
