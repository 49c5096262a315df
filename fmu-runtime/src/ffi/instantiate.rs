//! What every standard's instantiate checks before it makes an instance: the instance name (not NULL, not
//! blank: FMI 2.0 §2.1.5, FMI 3.0 §2.3.1) and the GUID or instantiation token against the binary's own
//! (a modelDescription.xml and a binary from different builds disagree).

use std::ffi::{c_char, CStr};

/// The instance name as C gave it, `""` for NULL.
///
/// # Safety
/// `name` is NULL or a NUL-terminated string.
pub(crate) unsafe fn name<'a>(name: *const c_char) -> &'a CStr {
    // SAFETY: as this function's contract.
    if name.is_null() {
        c""
    } else {
        unsafe { CStr::from_ptr(name) }
    }
}

/// The refusal of a NULL or blank instance name.
pub(crate) fn check_name(name: &CStr) -> Result<(), String> {
    if name.to_bytes().iter().all(u8::is_ascii_whitespace) {
        return Err("instanceName must not be NULL or empty".into());
    }
    Ok(())
}

/// The token the importer passed if it is the binary's own; otherwise the refusal's text. `what` is the
/// standard's name of the token ("GUID", "instantiationToken").
///
/// # Safety
/// `token` is NULL or a NUL-terminated string.
pub(crate) unsafe fn check_token(token: *const c_char, expected: &str, what: &str) -> Result<String, String> {
    // SAFETY: as this function's contract.
    let token = if token.is_null() { Default::default() } else { unsafe { CStr::from_ptr(token) }.to_string_lossy() };
    if token != expected {
        return Err(format!(
            "{what} {token:?} does not match this binary's {expected:?}: modelDescription.xml and binary are from different builds"
        ));
    }
    Ok(token.into_owned())
}
