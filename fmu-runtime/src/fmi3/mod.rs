//! FMI 3.0: its C types, its state tables, its log-message callback, and its C functions for model exchange
//! and co-simulation, each a thin shell that checks the C arguments and calls the core, the same core as
//! FMI 2.0's (fmi2/): one variable table, one checked evaluation, one snapshot format. Imports
//! [`ffi`](crate::ffi), [`core`](crate::core), [`model`](crate::model) and
//! [`description`](crate::description) (the instantiation token). The functions are re-exported here,
//! flat, as the export macros and the test importer call them; each is `#[inline]` for the reason
//! fmi2/mod.rs gives.
//!
//! | file | holds | imports |
//! |---|---|---|
//! | types.rs | the C types (fmi3PlatformTypes.h, fmi3FunctionTypes.h), fmi3Status from the core's status | core |
//! | call.rs | [`Call`]: every function that takes an instance, its code, name and refusal note | ffi |
//! | state_machine/ | one table per interface (co_simulation.rs, model_exchange.rs), mod.rs picks one and names the states | call, core, ffi |
//! | logger.rs | the log-message callback as the core's log sink | types, core, model |
//! | common.rs | instantiation (both interfaces), free, debug logging, initialization, terminate, reset, the calls not provided; `with_instance` | call, logger, types, core, ffi, model, description |
//! | values.rs | get and set of every type, the independent variable | call, common, types, core, ffi, model |
//! | fmu_state.rs | FMU states; directional and adjoint derivatives | call, common, state_machine, types, core, ffi, model |
//! | cs.rs | co-simulation's own functions: fmi3DoStep, fmi3GetOutputDerivatives | call, common, types, core, ffi, model |
//! | me.rs | model exchange's own functions and fmi3UpdateDiscreteStates | call, common, types, ffi, model |
//! | export.rs, export_values.rs, export_interfaces.rs | `export_fmi3!` and the macros it invokes: the standard's symbol names | - |
//!
//! # The C functions' contract
//!
//! FMI 2.0's ([the C functions' contract](crate::fmi2#the-c-functions-contract)), with FMI 3.0's names: the
//! same ffi/ checks every argument (NULL, alignment, sizes, the slot's tag and claim, the registries of
//! instances and FMU-state handles), and the caller guarantees the rest, argument by argument:
//!
//! - **A component** `c` (an fmi3Instance): NULL; or a pointer this binary's fmi3Instantiate* returned
//!   for this model, whose fmi3FreeInstance has not begun; or a pointer to readable memory at least as
//!   large and as aligned as a slot's tag that is no component of this binary (refused with fmi3Error).
//!   Calls from several threads at once, or from inside the log-message callback, are refused with a
//!   message; a call racing the instance's fmi3FreeInstance, or after it, may not come.
//! - **An input array**, **an output array**, **an out-parameter**: NULL or misaligned (both refused), or
//!   valid for reading or writing its count, which FMI 3.0 gives as nValueReferences, nValues, nx, ni or
//!   the size; arrays and out-parameters of one call may overlap each other.
//! - **A string**: NULL or NUL-terminated. **An FMU state**: any value.
//! - **The log-message callback** of instantiation: NULL, or callable as fmi3LogMessageCallback with the
//!   instance environment for as long as the instance lives, from any thread that calls the instance, and
//!   returning normally.

pub mod call;
pub mod common;
pub mod cs;
mod export;
mod export_interfaces;
mod export_values;
pub mod fmu_state;
pub mod logger;
pub mod me;
pub mod state_machine;
pub mod types;
pub mod values;

pub use call::Call;
pub use common::{
    enter_event_mode, enter_initialization_mode, exit_initialization_mode, free_instance, get_version,
    instantiate_co_simulation, instantiate_model_exchange, instantiate_scheduled_execution, not_provided, reset,
    set_debug_logging, terminate, Request, NO_PER_ELEMENT_DEPENDENCIES,
};
pub use cs::*;
pub use fmu_state::*;
pub use me::*;
pub use types::*;
pub use values::*;
