//! Text handed to C by the binary itself rather than by an FMI call: what the export macros' `syncfmu*`
//! symbols return (the binary's own description and documentation page, for the packager), and the
//! categories of a debug-logging call, read from C.

use super::args::{null, slice};
use crate::core::log::{Logger, Sink};
use crate::core::{error, Outcome};
use std::ffi::{c_char, CStr, CString};
use std::sync::OnceLock;

/// The text `make` writes, made once per process and kept in `cell` for the library's lifetime, as a C
/// string; NULL if it cannot be made (a panic, an interior NUL).
pub fn once(cell: &'static OnceLock<Option<CString>>, make: fn() -> String) -> *const c_char {
    let text = cell.get_or_init(|| std::panic::catch_unwind(make).ok().and_then(|text| CString::new(text).ok()));
    text.as_ref().map_or(std::ptr::null(), |t| t.as_ptr())
}

/// Debug logging switched `on` for the `n` categories named (all for none): the body of every
/// standard's SetDebugLogging.
///
/// # Safety
/// `categories` is NULL or valid for reads of `n` pointers, each NULL or a NUL-terminated string.
pub(crate) unsafe fn configure<S: Sink>(
    logger: &mut Logger<S>,
    on: bool,
    categories: *const *const c_char,
    n: usize,
) -> Outcome {
    // SAFETY: as this function's contract.
    let names = unsafe { slice(categories, n, "categories[]")? };
    let names = names
        .iter()
        // SAFETY: each non-NULL entry is a NUL-terminated string (this function's contract).
        .map(
            |&p| if p.is_null() { Err(null("a category")) } else { Ok(unsafe { CStr::from_ptr(p) }.to_string_lossy()) },
        )
        .collect::<Result<Vec<_>, _>>()?;
    let names: Vec<&str> = names.iter().map(|s| s.as_ref()).collect();
    logger.configure(on, &names).map_err(error)
}
