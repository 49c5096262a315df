//! The offline side of the project: packaging FMUs, checking their descriptions (and, as the project
//! grows, gain design and co-simulation). `main.rs` is the command line over these modules.

pub mod models;
pub mod package;
