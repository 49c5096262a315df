//! The C boundary's unsafe helpers, standard-neutral: what every standard's C functions (fmi2/ today)
//! are built from. Imports [`core`](crate::core) and [`model`](crate::model).
//!
//! | file | holds | imports |
//! |---|---|---|
//! | slot.rs | the slot behind a component pointer, its overlap guard, `with_instance` (state check, `catch_unwind`, logging of the outcome), the [`Call`](slot::Call) trait a standard's calls implement; the place of a live-instance registry | panic, core, model |
//! | panic.rs | the panic hook and the text of a caught panic | - |
//! | args.rs | the pointer contract: C arrays and out-parameters as slices and references | core |
//! | handles.rs | the registry of FMU-state handles handed to the importer | core, model |

pub(crate) mod args;
pub(crate) mod handles;
mod instances;
pub(crate) mod panic;
pub mod slot;

pub use panic::install_panic_hook;
