#![deny(unsafe_op_in_unsafe_fn)]
//! The FMI 2.0 runtime shared by the project's models: co-simulation and model exchange in one binary.
//!
//! A model is a variable table ([`variables!`]) and an implementation of [`Model`]: plain Rust on
//! [`Values`]. This crate does everything FMI: the C API ([`ffi`], exported by [`export_fmi2!`]), the
//! state machines ([`state_machine`], [`me_state_machine`]), model exchange's own calls ([`me`],
//! [`me_ffi`]), checking and logging, FMU states ([`snapshot`]),
//! modelDescription.xml and the GUID ([`description`]) and the FMU's documentation page.

pub mod description;
pub mod documentation;
mod export;
pub mod ffi;
pub mod fmi2;
pub mod instance;
pub mod logger;
pub mod me;
pub mod me_ffi;
pub mod me_state_machine;
pub mod model;
pub mod rules;
pub mod snapshot;
pub mod state_machine;
#[cfg(feature = "testing")]
pub mod testing;
pub mod variable;

pub use model::{Model, ModelInfo, StepFailure, Values};
pub use variable::{check_table, Variable, VariableSet};
