//! The command line's integration tests as one binary (Cargo.toml says why): each file below is a module,
//! the helpers they share (tests/common/) compiled once.

mod common;

mod batch;
mod cli;
mod design;
mod golden;
mod predicted_limit;
mod sampled_certificate;
mod sampled_gain;
mod step_policy;
mod taylor_hold;
