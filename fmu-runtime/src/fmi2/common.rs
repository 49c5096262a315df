//! The FMI 2.0 functions both interfaces have (§2.1): instantiation, logging, the experiment's setup,
//! initialization, termination and reset, generic over the model. [`export_fmi2!`](crate::export_fmi2)
//! gives them their standard names in a model's cdylib; the gets and sets are in values.rs, FMU states in
//! fmu_state.rs, each interface's own functions in cs.rs and me.rs. Every function checks its pointers
//! (ffi/args.rs) and runs its call through `with_instance` (ffi/slot.rs: overlap guard, the state table,
//! `catch_unwind`).

use super::call::Call;
use super::logger::{log_without_instance, Callback};
use super::types::*;
use crate::core::log::Logger;
use crate::core::{Instance, Interface, Outcome, Status};
use crate::ffi::args::reference;
use crate::ffi::panic::catch;
use crate::ffi::{instantiate, slot, text};
use crate::model::Model;
use std::ffi::{c_char, c_int};

/// An FMI 2.0 instance: the core's, logging through the importer's callback.
pub(crate) type Fmi2Instance<M> = Instance<M, Callback>;

/// Runs one FMI 2.0 call on an instance ([`slot::with_instance`]) and answers in FMI 2.0's status type.
///
/// # Safety
/// `c` is a component as [the C functions' contract](crate::fmi2#the-c-functions-contract) says, and `body`
/// relies on nothing more of the importer's arguments than that contract.
#[inline(always)]
pub(crate) unsafe fn with_instance<M: Model>(
    c: fmi2Component,
    call: Call,
    body: impl FnOnce(&mut Fmi2Instance<M>) -> Outcome,
) -> fmi2Status {
    // SAFETY: as this function's contract.
    fmi2Status::from(unsafe { slot::with_instance::<M, Callback, Call>(c, call, body) })
}

#[inline]
pub extern "C" fn get_types_platform() -> *const c_char {
    TYPES_PLATFORM.as_ptr()
}

#[inline]
pub extern "C" fn get_version() -> *const c_char {
    VERSION.as_ptr()
}

/// # Safety
/// [the C functions' contract](crate::fmi2#the-c-functions-contract): `instance_name`, `fmu_guid` and
/// `_resource_location` strings; `functions` an input struct, its logger as the contract says.
#[inline]
pub unsafe fn instantiate<M: Model>(
    instance_name: fmi2String,
    fmu_type: c_int,
    fmu_guid: fmi2String,
    // No model reads resources: the location is not needed.
    _resource_location: fmi2String,
    functions: *const fmi2CallbackFunctions,
    _visible: fmi2Boolean,
    logging_on: fmi2Boolean,
) -> fmi2Component {
    // SAFETY: the caller keeps this function's `# Safety` contract: every pointer is NULL or valid as the
    // standard defines it (the strings NUL-terminated, the callback struct readable).
    unsafe {
        // Without the callbacks there is no one to tell why: NULL (or a misaligned pointer) is refused silently.
        let Ok(functions) = reference(functions, "functions") else { return std::ptr::null_mut() };
        let name = instantiate::name(instance_name);
        let result = catch(|| {
            let refuse = |why: String| {
                log_without_instance(functions, name, Status::Error, &format!("fmi2Instantiate: {why}"));
                std::ptr::null_mut()
            };
            if let Err(why) = instantiate::check_name(name) {
                return refuse(why);
            }
            let interface = match fmu_type {
                t if t == fmi2Type::fmi2CoSimulation as c_int => Interface::CoSimulation,
                t if t == fmi2Type::fmi2ModelExchange as c_int => Interface::ModelExchange,
                _ => {
                    return refuse(format!(
                        "fmuType = {fmu_type} is neither fmi2ModelExchange (0) nor fmi2CoSimulation (1)"
                    ))
                }
            };
            let guid = match instantiate::check_token(fmu_guid, crate::description::guid_of::<M>(), "GUID") {
                Ok(guid) => guid,
                Err(why) => return refuse(why),
            };
            let logger = Logger::new(Callback::new(functions, name), logging_on != fmi2False);
            slot::into_component(Instance::<M, Callback>::new(logger, interface, guid))
        });
        result.unwrap_or_else(|report| {
            // A panic (in the model's description, say) is told like any refusal, as Fatal; a panic of
            // the logging itself is caught too, and then nothing is told.
            let _ = catch(|| {
                log_without_instance(
                    functions,
                    name,
                    Status::Fatal,
                    &format!("fmi2Instantiate: internal error: {report}"),
                )
            });
            std::ptr::null_mut()
        })
    }
}

/// fmi2FreeInstance: safe for any pointer, which is read only if it is a live instance of this model
/// (ffi/instances.rs); anything else, a second free among them, is left alone.
#[inline]
pub fn free_instance<M: Model>(c: fmi2Component) {
    slot::free::<M, Callback, Call>(c, Call::FreeInstance)
}

/// # Safety
/// [the C functions' contract](crate::fmi2#the-c-functions-contract): `c` a component; `categories` an input
/// array of `n` strings.
#[inline]
pub unsafe fn set_debug_logging<M: Model>(
    c: fmi2Component,
    logging_on: fmi2Boolean,
    n: usize,
    categories: *const fmi2String,
) -> fmi2Status {
    // SAFETY: the caller keeps this function's `# Safety` contract, which is what the checks of ffi/ and
    // the calls below rely on.
    unsafe {
        with_instance::<M>(c, Call::SetDebugLogging, |inst| {
            text::configure(&mut inst.logger, logging_on != fmi2False, categories, n)
        })
    }
}

/// # Safety
/// [the C functions' contract](crate::fmi2#the-c-functions-contract): `c` a component.
#[inline]
pub unsafe fn setup_experiment<M: Model>(
    c: fmi2Component,
    tolerance_defined: fmi2Boolean,
    tolerance: fmi2Real,
    start_time: fmi2Real,
    stop_time_defined: fmi2Boolean,
    stop_time: fmi2Real,
) -> fmi2Status {
    // SAFETY: the caller keeps this function's `# Safety` contract, which is what the checks of ffi/ and
    // the calls below rely on.
    unsafe {
        with_instance::<M>(c, Call::SetupExperiment, |inst| {
            let tolerance = (tolerance_defined != fmi2False).then_some(tolerance);
            let stop = (stop_time_defined != fmi2False).then_some(stop_time);
            inst.setup_experiment("fmi2SetupExperiment", tolerance, start_time, stop)
        })
    }
}

/// # Safety
/// [the C functions' contract](crate::fmi2#the-c-functions-contract): `c` a component.
#[inline]
pub unsafe fn enter_initialization_mode<M: Model>(c: fmi2Component) -> fmi2Status {
    // SAFETY: the caller keeps this function's `# Safety` contract, which is what the checks of ffi/ and
    // the calls below rely on.
    unsafe { with_instance::<M>(c, Call::EnterInitializationMode, |inst| inst.enter_initialization_mode()) }
}

/// # Safety
/// [the C functions' contract](crate::fmi2#the-c-functions-contract): `c` a component.
#[inline]
pub unsafe fn exit_initialization_mode<M: Model>(c: fmi2Component) -> fmi2Status {
    // SAFETY: the caller keeps this function's `# Safety` contract, which is what the checks of ffi/ and
    // the calls below rely on.
    unsafe { with_instance::<M>(c, Call::ExitInitializationMode, |inst| inst.exit_initialization_mode()) }
}

/// # Safety
/// [the C functions' contract](crate::fmi2#the-c-functions-contract): `c` a component.
#[inline]
pub unsafe fn terminate<M: Model>(c: fmi2Component) -> fmi2Status {
    // SAFETY: the caller keeps this function's `# Safety` contract, which is what the checks of ffi/ and
    // the calls below rely on.
    unsafe { with_instance::<M>(c, Call::Terminate, |inst| inst.terminate()) }
}

/// # Safety
/// [the C functions' contract](crate::fmi2#the-c-functions-contract): `c` a component.
#[inline]
pub unsafe fn reset<M: Model>(c: fmi2Component) -> fmi2Status {
    // SAFETY: the caller keeps this function's `# Safety` contract, which is what the checks of ffi/ and
    // the calls below rely on.
    unsafe { with_instance::<M>(c, Call::Reset, |inst| inst.reset()) }
}
