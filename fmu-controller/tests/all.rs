//! The controller's integration tests as one binary (Cargo.toml says why): each file below is a module.

mod controller;
mod model_exchange;
mod output_derivatives;
