//! The runtime's integration tests as one binary (Cargo.toml says why): each file below is a module,
//! the toy model they share is compiled once. tests/threads.rs and tests/fmi3_boundary.rs are binaries of
//! their own (Cargo.toml).

mod toy;

mod boundary;
mod fmi3;
mod integrator;
mod layout;
mod model_exchange;
mod panic_hook;
mod panic_strategy;
mod reliability;
mod runtime;
