//! The plant's integration tests as one binary (Cargo.toml says why): each file below is a module.

mod input_derivatives;
mod model_exchange;
mod plant;
