//! FMI 2.0: its C types, its state tables, its logger, and its C functions for both interfaces, each a
//! thin shell that checks the C arguments and calls the core. Imports [`ffi`](crate::ffi),
//! [`core`](crate::core), [`model`](crate::model) and [`description`](crate::description) (the GUID).
//! The functions are re-exported here, flat, as the export macros and the test importer call them.
//! Each is `#[inline]` (and the get and set bodies `#[inline(always)]`, like `with_instance`): each is
//! called from one exported symbol, and without it the model crate's codegen units, which follow these
//! modules, may leave a function behind a call and its constant arguments unfolded (+13 to +39
//! instructions on the hot calls, measured when this folder was split).
//!
//! | file | holds | imports |
//! |---|---|---|
//! | types.rs | the C types (fmi2TypesPlatform.h, fmi2FunctionTypes.h), fmi2Status from the core's status | core |
//! | call.rs | [`Call`](call::Call): every function that takes an instance, its code and name | - |
//! | state_machine/ | one table per interface (co_simulation.rs, model_exchange.rs), mod.rs picks one | call, core, ffi |
//! | logger.rs | the variadic logger callback as the core's log sink | types, core, model |
//! | common.rs | instantiate, free, debug logging, setup, initialization, terminate, reset; `with_instance` | call, logger, types, core, ffi, model, description |
//! | values.rs | get and set of every type, directional derivatives | call, common, types, core, ffi, model |
//! | fmu_state.rs | FMU states: get, set, free, serialize, deserialize | call, common, state_machine, types, core, ffi, model |
//! | cs.rs | co-simulation's own functions: doStep, cancelStep, the status queries | call, common, types, core, ffi, model |
//! | me.rs | model exchange's own functions | call, common, types, core, ffi, model |
//! | export.rs, export_me.rs | `export_fmi2!` and `export_fmi2_model_exchange!`: the standard's symbol names | - |
//!
//! # The C functions' contract
//!
//! The functions here are `unsafe` (but fmi2FreeInstance, safe for any pointer): an importer's pointers
//! can be checked for much (ffi/: NULL, alignment, sizes, tags, the registries), not for everything. Each
//! function's `# Safety` section names its arguments by these kinds, and the caller guarantees for each:
//!
//! - **A component** `c`: NULL; or a pointer this binary's fmi2Instantiate returned for this model, whose
//!   fmi2FreeInstance has not begun; or a pointer to readable memory at least as large and as aligned as
//!   the tag a slot starts with (ffi/slot.rs: one 64-bit word) that is no component of this binary
//!   (another model's or another FMU's: refused with fmi2Error, nothing written). Calls on one instance
//!   may come from several threads at once (all but one are refused with a message) and from inside its
//!   logger callback (refused likewise); a call racing the instance's fmi2FreeInstance, or after it, may
//!   not.
//! - **An input array** of n values, **an output array** of n values, **an out-parameter** (one value):
//!   NULL, or misaligned for its type (both refused), or valid for reading (input) or writing (output,
//!   out-parameter) that many values, none of which anyone but the FMU writes during the call. Arrays and
//!   out-parameters of one call may overlap each other.
//! - **A string**: NULL or NUL-terminated, readable up to the NUL.
//! - **An FMU state**: any value; only the handles this binary handed out and has not freed are used.
//! - **The callbacks** of fmi2Instantiate: an input struct; its logger, unless NULL, callable as
//!   fmi2CallbackLogger with its componentEnvironment for as long as the instance lives, from any thread
//!   that calls the instance, and returning normally (no C++ exception or longjmp through the FMU).

pub mod call;
pub mod common;
pub mod cs;
mod export;
mod export_me;
pub mod fmu_state;
pub mod logger;
pub mod me;
pub mod state_machine;
pub mod types;
pub mod values;

pub use common::{
    enter_initialization_mode, exit_initialization_mode, free_instance, get_types_platform, get_version, instantiate,
    reset, set_debug_logging, setup_experiment, terminate,
};
pub use cs::*;
pub use fmu_state::*;
pub use me::*;
pub use types::*;
pub use values::*;
