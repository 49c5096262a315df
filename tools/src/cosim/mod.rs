//! Co-simulation in Rust: the scenarios ([`scenario`]), the master on the `fmi` crate ([`master`]), and its
//! results ([`trajectory`]).

pub mod master;
pub mod scenario;
pub mod trajectory;
