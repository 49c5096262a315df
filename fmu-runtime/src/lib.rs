#![deny(unsafe_op_in_unsafe_fn)]
//! The FMI 2.0 and FMI 3.0 runtime shared by the project's models: co-simulation and model exchange of both
//! standards in one binary.
//!
//! A model is a variable table ([`variables!`]) and an implementation of [`Model`]: plain Rust on
//! [`Values`]. This crate does everything FMI: the C APIs ([`fmi2`], exported by [`export_fmi2!`];
//! [`fmi3`], exported by [`export_fmi3!`]), the state machines, checking and logging, FMU states, each
//! standard's modelDescription.xml with its GUID or instantiation token ([`description`]) and the FMU's
//! documentation page.
//!
//! One folder per layer, each importing only the folders below it in this table (`tests/layout.rs`
//! checks it, and that no two files of one folder import each other in a circle; each folder's `mod.rs`
//! lists its files):
//!
//! | folder | holds | may import |
//! |---|---|---|
//! | [`model`] | what models write against: [`Model`], [`Variable`], the `variables!` table, [`Values`], the compiled rules (phases, not states) | std only |
//! | [`core`] | standard-independent: [`Status`](core::Status) and [`Notice`](core::Notice), one [`State`](core::State) superset, logging as a [`Sink`](core::log::Sink) trait, the [`Instance`](core::Instance) with every call's behaviour and the one checked evaluation of both interfaces, step, model exchange's calls, directional derivatives, snapshots and their byte format | model |
//! | [`ffi`] | standard-neutral unsafe helpers and all that makes the C boundary sound: the slot behind a component pointer (its tag, its claim, `catch_unwind`), the registries of live instances and of FMU-state handles, the pointer checks of C arguments | core, model |
//! | [`description`] | the GUID, a build's start values, modelDescription.xml (FMI 2.0), documentation/index.html | core, model |
//! | [`fmi2`] | FMI 2.0: C types, the state tables (one per interface), the variadic logger, the C functions (common, co-simulation, model exchange), `export_fmi2!` | ffi, core, model, description |
//! | [`fmi3`] | FMI 3.0: the same shape (its C types, state tables, log-message callback, C functions, `export_fmi3!`) | ffi, core, model, description |
//!
//! The test importers, which drive a model through each standard's C functions and record its log, are the
//! crate `fmu-testing` (a dev-dependency of this crate and of every model).
//!
//! This file is the facade: it re-exports the model API (the model crates import from the crate root)
//! and nothing in the crate imports from it.

pub mod core;
pub mod description;
pub mod ffi;
pub mod fmi2;
pub mod fmi3;
pub mod model;

pub use model::{check_table, Model, ModelInfo, StepFailure, Values, Variable, VariableSet};
