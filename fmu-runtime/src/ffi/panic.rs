//! Panics at the C boundary: the text and place of a model's panic, kept for the importer's logger
//! instead of printed to the host's stderr.

use std::cell::RefCell;

pub(crate) fn panic_text(payload: &(dyn std::any::Any + Send)) -> String {
    payload
        .downcast_ref::<&str>()
        .map(|s| s.to_string())
        .or_else(|| payload.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "unknown panic".to_string())
}

thread_local! {
    /// The last panic's text and place, left by the panic hook for the call that catches it.
    static PANIC_REPORT: RefCell<Option<String>> = const { RefCell::new(None) };
}

/// Runs `f`, turning a panic into its report: for the calls that have no instance yet (instantiation),
/// whose panic `with_instance` cannot catch.
pub(crate) fn catch<T>(f: impl FnOnce() -> T) -> Result<T, String> {
    std::panic::catch_unwind(std::panic::AssertUnwindSafe(f)).map_err(|payload| take_report(payload.as_ref()))
}

/// The report the panic hook left for the panic just caught, else the payload's text.
pub(crate) fn take_report(payload: &(dyn std::any::Any + Send)) -> String {
    PANIC_REPORT.with(|r| r.borrow_mut().take()).unwrap_or_else(|| panic_text(payload))
}

/// Replaces Rust's default panic hook, which prints to the host's stderr, by one that keeps the text and
/// place for the importer's logger (fmi2Fatal). Installed by `export_fmi2!` when the first instance is
/// made: a model's cdylib has its own copy of std, so the hook covers that binary's panics only. The
/// test importer does not install it (there the host is the test harness, whose messages are wanted).
pub fn install_panic_hook() {
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(|| {
        std::panic::set_hook(Box::new(|info| {
            let place = info.location().map(|l| format!(" at {}:{}", l.file(), l.line())).unwrap_or_default();
            let report = format!("{}{place}", panic_text(info.payload()));
            let _ = PANIC_REPORT.try_with(|r| *r.borrow_mut() = Some(report));
        }))
    });
}
