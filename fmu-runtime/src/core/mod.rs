//! The runtime's core, standard-independent: the [`Instance`] and every call's behaviour in safe Rust,
//! the one checked evaluation of both interfaces, snapshots and their byte format. Imports
//! [`model`](crate::model) only: no C type, no standard's status or state table (each standard's folder,
//! fmi2/ and fmi3/, maps its calls onto these).
//!
//! | file | holds | imports |
//! |---|---|---|
//! | status.rs | [`Status`], [`Notice`], [`Outcome`] | - |
//! | state.rs | [`State`] (the states of every interface), [`Interface`], a state's [`Phase`](crate::model::Phase) | model |
//! | log.rs | [`CATEGORIES`](log::CATEGORIES), [`Logger`](log::Logger), the [`Sink`](log::Sink) trait a standard's callback implements | status, model |
//! | time.rs | the checks of start, stop and current time | - |
//! | instance.rs | [`Instance`]: what one instance holds | log, state, status, model |
//! | evaluate.rs | the one checked evaluation (outputs, derivatives, discrete locals against their declarations) | instance, log, state, status, model |
//! | access.rs | get and set by value reference | instance, log, status, model |
//! | lifecycle.rs | setup, initialization, terminate, reset | instance, log, state, status, time, model |
//! | step.rs | co-simulation's step | evaluate, instance, log, state, status, time, model |
//! | continuous.rs | model exchange: time, states, derivatives, event indicators, event iteration | instance, log, state, status, time, model |
//! | derivatives.rs | directional derivatives | instance, log, state, status, model |
//! | time_derivatives.rs | co-simulation's input derivatives (for the next step) and output derivatives | instance, log, status, model |
//! | snapshot.rs | [`Snapshot`](snapshot::Snapshot): an FMU state, its restore, its byte format (untrusted input) | instance, log, state, status, time, model |

mod access;
pub mod continuous;
mod derivatives;
mod evaluate;
pub mod instance;
mod lifecycle;
pub mod log;
pub mod snapshot;
pub mod state;
pub mod status;
mod step;
pub mod time;
mod time_derivatives;

pub use instance::Instance;
pub use state::{Interface, State};
pub use status::{error, Notice, Outcome, Status};
