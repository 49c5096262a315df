//! Co-simulation in Rust: the scenarios ([`scenario`]), the master on the `fmi` crate ([`master`], its
//! co-simulation instances in instance.rs, how it passes u over a step in [`hold`]), the
//! continuous master on model exchange ([`continuous`]), their results ([`trajectory`]), and campaigns of
//! many cases ([`case`], [`batch`]).

pub mod batch;
pub mod case;
pub mod continuous;
pub mod fmus;
pub mod hold;
mod instance;
pub mod master;
pub mod scenario;
pub mod slave;
pub mod step_policy;
pub mod survey;
pub mod trajectory;
