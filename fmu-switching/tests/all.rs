//! The switching law's integration tests as one binary (Cargo.toml says why): each file below is a module,
//! the helpers they share (tests/common/) compiled once.

mod common;

mod model_exchange;
mod switching;
