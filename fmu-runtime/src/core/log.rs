//! Logging, standard-neutral: the log categories the FMU declares, the debug-logging settings that
//! choose among the messages, and the [`Sink`] trait through which a standard's callback receives them
//! (FMI 2.0's variadic logger: fmi2/logger.rs; FMI 3.0's log-message callback: fmi3/logger.rs).

use super::status::Status;
use crate::model::Type;

/// The log categories declared in modelDescription.xml, with the status each one reports.
pub const CATEGORIES: &[(&str, &str)] = &[
    ("logStatusWarning", "Warnings: the computation goes on, something is not quite right"),
    ("logStatusDiscard", "A step that could not be completed (status Discard)"),
    ("logStatusError", "Rejected calls and values (status Error)"),
    ("logStatusFatal", "Unrecoverable failures (status Fatal)"),
    ("logInfo", "Settings the FMU adopts from the importer, e.g. the tolerance of the experiment"),
    ("logAll", "Everything else: the calls and their arguments, for debugging"),
];
/// The category of [`Logger::info`] messages (OK status, sent with debug logging on).
const INFO: usize = 4;

fn category_of(status: Status) -> usize {
    match status {
        Status::Warning => 0,
        Status::Discard => 1,
        Status::Error => 2,
        Status::Fatal => 3,
        Status::Ok => 5,
    }
}

/// Where a standard's messages go: its logger callback, called with the category's name. The sink is
/// the standard's side of an instance, so it also gives the standard's words where a message of the core
/// needs them.
pub trait Sink: Clone {
    fn send(&self, status: Status, category: &'static str, message: &str);
    /// The standard's name of a variable type in messages (FMI 2.0 `Real`, FMI 3.0 `Float64`).
    fn type_name(ty: Type) -> &'static str;
}

/// The logging of one instance: the settings of fmi2Instantiate / fmi2SetDebugLogging, and its sink.
#[derive(Clone)]
pub struct Logger<S: Sink> {
    sink: S,
    debug_logging: bool,
    /// fmi2Instantiate's loggingOn, to which fmi2Reset returns.
    debug_logging_at_start: bool,
    /// One flag per entry of CATEGORIES; consulted only while debug logging is on.
    enabled: [bool; CATEGORIES.len()],
}

impl<S: Sink> Logger<S> {
    pub fn new(sink: S, debug_logging: bool) -> Logger<S> {
        Logger { sink, debug_logging, debug_logging_at_start: debug_logging, enabled: [true; CATEGORIES.len()] }
    }

    /// fmi2Reset: the settings fmi2Instantiate gave (loggingOn, every category).
    pub fn reset(&mut self) {
        self.debug_logging = self.debug_logging_at_start;
        self.enabled = [true; CATEGORIES.len()];
    }

    /// fmi2SetDebugLogging: an empty list selects every category; an unknown name changes nothing.
    pub fn configure(&mut self, on: bool, categories: &[&str]) -> Result<(), String> {
        let mut enabled = [categories.is_empty(); CATEGORIES.len()];
        for name in categories {
            let i = CATEGORIES
                .iter()
                .position(|(c, _)| c == name)
                .ok_or_else(|| format!("unknown log category {name:?}"))?;
            enabled[i] = true;
        }
        self.debug_logging = on;
        self.enabled = enabled;
        Ok(())
    }

    /// Messages that explain a status other than OK always go out, whatever the chosen categories (the
    /// categories choose among the debug messages); OK-level ones only with debug logging on and their
    /// category selected.
    pub fn wants(&self, status: Status) -> bool {
        match status {
            Status::Ok => self.debug_logging && self.enabled[category_of(status)],
            _ => true,
        }
    }

    pub fn log(&self, status: Status, message: &str) {
        if self.wants(status) {
            self.sink.send(status, CATEGORIES[category_of(status)].0, message);
        }
    }

    /// A notable setting at OK status (category logInfo): sent with debug logging on and logInfo selected.
    pub fn info(&self, message: &str) {
        if self.debug_logging && self.enabled[INFO] {
            self.sink.send(Status::Ok, CATEGORIES[INFO].0, message);
        }
    }
}
