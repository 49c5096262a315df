//! The C boundary's unsafe helpers, standard-neutral: what every standard's C functions (fmi2/, fmi3/)
//! are built from, and all that makes them sound (issue 24; docs/reliability.md, "The C boundary").
//! Imports [`core`](crate::core) and [`model`](crate::model).
//!
//! | file | holds | imports |
//! |---|---|---|
//! | slot.rs | the slot behind a component pointer: its tag, its claim (a compare-exchange), `with_instance` (state check, `catch_unwind`, logging of the outcome), `free`; the [`Call`](slot::Call) trait a standard's calls implement | handles, instances, panic, core, model |
//! | calls.rs | `calls!` and `slot_call!`: a standard's `Call` enum and its [`Call`](slot::Call) implementation, written once | - |
//! | instances.rs | the registry of live instances: frees of anything else do nothing, refusals log through it | core |
//! | handles.rs | the registry of FMU-state handles: numbers never reused, snapshots keyed by type, used under its lock, freed with their instance | - |
//! | args.rs | the pointer contract: C arrays and out-parameters as slices, references and raw writers, checked for NULL, alignment and size; overlapping arguments | core |
//! | values.rs | value references in and values out (a get's, a directional derivative's), copied where they overlap | args, core, model |
//! | fmu_state.rs | the FMU-state calls of every standard on C pointers: get, set, free, serialize, deserialize | args, handles, core, model |
//! | instantiate.rs | the checks of an instantiation: the instance name, the GUID or token; a caught panic's report | panic |
//! | text.rs | text for C: the `syncfmu*` self-description symbols, the categories of a debug-logging call | args, core |
//! | panic.rs | the panic hook, the text of a caught panic, `catch` for calls without an instance | - |
//!
//! How a standard's C functions use it (fmi2/ and fmi3/ do, with no unsafe code of their own beyond
//! handing their C arguments on):
//! - Its calls are an enum implementing [`slot::Call`] (a code, a name, its state table's verdict),
//!   made by `calls!` and `slot_call!`.
//! - Instantiation builds a core [`Instance`](crate::core::Instance) with the standard's [`Sink`]
//!   (its logger callback) inside `panic::catch`, logs a caught panic through the callbacks it was given,
//!   and hands out `slot::into_component`'s pointer. Freeing is `slot::free`, safe for any pointer.
//! - Every other function is one `slot::with_instance` call whose body turns the C arguments into
//!   slices with `args` (`slice`, `slice_mut`, `out`, `Writer`; `overlaps` where an output may share
//!   memory with an input) and calls the core.
//! - FMU states go through fmu_state.rs (on `handles`: `hand_out` with the making component's address,
//!   `with` to read or change one under the lock, `free`).
//! - Its `# Safety` sections state the rest of the contract, as fmi2/mod.rs does for FMI 2.0.
//!
//! [`Sink`]: crate::core::log::Sink

pub(crate) mod args;
pub(crate) mod calls;
pub(crate) mod fmu_state;
pub(crate) mod handles;
mod instances;
pub(crate) mod instantiate;
pub(crate) mod panic;
pub mod slot;
pub mod text;
pub(crate) mod values;

pub use panic::install_panic_hook;
