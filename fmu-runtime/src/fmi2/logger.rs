//! FMI 2.0's logger: messages to the importer through its variadic, printf-style callback, the
//! [`Sink`] of core/log.rs for this standard.

use super::types::{fmi2CallbackFunctions, fmi2CallbackLogger, fmi2ComponentEnvironment, fmi2Status};
use crate::core::log::{Logger, Sink};
use crate::core::Status;
use crate::model::Type;
use std::ffi::{CStr, CString};

/// The importer's logger callback and what it is called with.
#[derive(Clone)]
pub struct Callback {
    callback: Option<fmi2CallbackLogger>,
    environment: fmi2ComponentEnvironment,
    instance_name: CString,
}

impl Callback {
    /// Keeps the callback pointers, not the importer's struct, which may be gone after fmi2Instantiate.
    pub fn new(functions: &fmi2CallbackFunctions, instance_name: &CStr) -> Callback {
        Callback {
            callback: functions.logger,
            environment: functions.componentEnvironment,
            instance_name: instance_name.to_owned(),
        }
    }
}

impl Sink for Callback {
    /// FMI 2.0's type names: Real, Integer, Boolean.
    fn type_name(ty: Type) -> &'static str {
        ty.fmi_name()
    }

    fn send(&self, status: Status, category: &'static str, message: &str) {
        let Some(callback) = self.callback else { return };
        let category = CString::new(category).unwrap_or_default();
        // An interior NUL would truncate the text; no '%' reaches the format string.
        let text = CString::new(message.replace('\0', " ")).unwrap_or_default();
        // SAFETY: the importer's logger callback, called as the standard defines it: the text goes through a
        // "%s" format, so no '%' of ours is ever read as a conversion.
        unsafe {
            callback(
                self.environment,
                self.instance_name.as_ptr(),
                fmi2Status::from(status),
                category.as_ptr(),
                c"%s".as_ptr(),
                text.as_ptr(),
            );
        }
    }
}

/// Logs through a callback struct before an instance exists (a failed fmi2Instantiate).
pub fn log_without_instance(functions: &fmi2CallbackFunctions, instance_name: &CStr, status: Status, message: &str) {
    Logger::new(Callback::new(functions, instance_name), false).log(status, message);
}
