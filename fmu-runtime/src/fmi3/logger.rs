//! FMI 3.0's logger: messages to the importer through its log-message callback (plain text, no format
//! string, no variadic arguments), the [`Sink`] of core/log.rs for this standard.

use super::types::{fmi3InstanceEnvironment, fmi3LogMessageCallback, fmi3Status};
use crate::core::log::{Logger, Sink};
use crate::core::Status;
use crate::model::Type;
use std::ffi::CString;

/// The importer's log-message callback and its instance environment.
#[derive(Clone)]
pub struct Callback {
    callback: Option<fmi3LogMessageCallback>,
    environment: fmi3InstanceEnvironment,
}

impl Callback {
    pub fn new(callback: Option<fmi3LogMessageCallback>, environment: fmi3InstanceEnvironment) -> Callback {
        Callback { callback, environment }
    }
}

impl Sink for Callback {
    /// FMI 3.0's names of the types the models use: Float64, Int32, Boolean.
    fn type_name(ty: Type) -> &'static str {
        ty.fmi3_name()
    }

    fn send(&self, status: Status, category: &'static str, message: &str) {
        let Some(callback) = self.callback else { return };
        let category = CString::new(category).unwrap_or_default();
        // An interior NUL would truncate the text. FMI 3.0 §2.3.1 makes '#' an escape character in
        // messages (#<valueReference># names a variable): a literal one is written "##".
        let text = CString::new(message.replace('\0', " ").replace('#', "##")).unwrap_or_default();
        // SAFETY: the importer's log-message callback, called as the standard defines it, with strings that
        // live until it returns.
        unsafe { callback(self.environment, fmi3Status::from(status), category.as_ptr(), text.as_ptr()) }
    }
}

/// Logs through the importer's callback before an instance exists (a refused instantiation, as Error; a
/// panic caught in one, as Fatal).
pub fn log_without_instance(callback: Callback, status: Status, message: &str) {
    Logger::new(callback, false).log(status, message);
}
