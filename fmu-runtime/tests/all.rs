//! The runtime's integration tests as one binary (Cargo.toml says why): each file below is a module,
//! the toy model they share is compiled once. tests/threads.rs is a binary of its own (Cargo.toml).

mod toy;

mod boundary;
mod fmi3;
mod fmi3_boundary;
mod integrator;
mod layout;
mod model_exchange;
mod panic_hook;
mod panic_strategy;
mod reliability;
mod runtime;
