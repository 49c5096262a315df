//! The FMI 3.0 functions both interfaces have (§2.3): instantiation, logging, initialization (which takes
//! the experiment's tolerance, start and stop time), termination and reset, the calls this FMU declares
//! absent (configuration mode, per-element dependencies), generic over the model.
//! [`export_fmi3!`](crate::export_fmi3) gives them their standard names in a model's cdylib; the gets and
//! sets are in values.rs, FMU states in fmu_state.rs, each interface's own functions in cs.rs and me.rs.
//! Every function checks its pointers (ffi/args.rs) and runs its call through `with_instance` (ffi/slot.rs:
//! overlap guard, the state table, `catch_unwind`).

use super::call::Call;
use super::logger::{log_without_instance, Callback};
use super::types::*;
use crate::core::log::Logger;
use crate::core::{error, Instance, Interface, Outcome, Status};
use crate::ffi::args::slice;
use crate::ffi::panic::catch;
use crate::ffi::{instantiate, slot, text};
use crate::model::Model;
use std::ffi::c_char;

/// An FMI 3.0 instance: the core's, logging through the importer's log-message callback.
pub(crate) type Fmi3Instance<M> = Instance<M, Callback>;

/// Runs one FMI 3.0 call on an instance ([`slot::with_instance`]) and answers in FMI 3.0's status type.
///
/// # Safety
/// `c` is a component as [the C functions' contract](crate::fmi3#the-c-functions-contract) says, and `body`
/// relies on nothing more of the importer's arguments than that contract.
#[inline(always)]
pub(crate) unsafe fn with_instance<M: Model>(
    c: fmi3Instance,
    call: Call,
    body: impl FnOnce(&mut Fmi3Instance<M>) -> Outcome,
) -> fmi3Status {
    // SAFETY: as this function's contract.
    fmi3Status::from(unsafe { slot::with_instance::<M, Callback, Call>(c, call, body) })
}

#[inline]
pub extern "C" fn get_version() -> *const c_char {
    VERSION.as_ptr()
}

/// What an instantiation of either interface asks for, beyond the interface's own arguments.
pub struct Request {
    pub instance_name: fmi3String,
    pub instantiation_token: fmi3String,
    pub logging_on: fmi3Boolean,
    pub environment: fmi3InstanceEnvironment,
    pub log_message: Option<fmi3LogMessageCallback>,
}

/// The instance, or NULL with the refusal logged under `function`'s name. `refusal` is the interface's own
/// reason to refuse, if it has one.
///
/// # Safety
/// The request's strings are NULL or NUL-terminated; its callback is NULL or the importer's.
#[inline]
unsafe fn instantiate<M: Model>(
    request: Request,
    interface: Interface,
    function: &str,
    refusal: Option<String>,
) -> fmi3Instance {
    let callback = Callback::new(request.log_message, request.environment);
    // SAFETY: as this function's contract.
    let name = unsafe { instantiate::name(request.instance_name) };
    let result = catch(|| {
        let refuse = |why: String| {
            log_without_instance(callback.clone(), Status::Error, &format!("{function}: {why}"));
            std::ptr::null_mut()
        };
        if let Err(why) = instantiate::check_name(name) {
            return refuse(why);
        }
        if let Some(why) = refusal {
            return refuse(why);
        }
        let expected = crate::description::token_of::<M>();
        // SAFETY: as this function's contract.
        let token =
            match unsafe { instantiate::check_token(request.instantiation_token, expected, "instantiationToken") } {
                Ok(token) => token,
                Err(why) => return refuse(why),
            };
        let logger = Logger::new(callback.clone(), request.logging_on != fmi3False);
        slot::into_component(Instance::<M, Callback>::new(logger, interface, token))
    });
    result.unwrap_or_else(|report| {
        // A panic (in the model's description, say) is told like any refusal, as Fatal; a panic of the
        // logging itself is caught too, and then nothing is told.
        let _ =
            catch(|| log_without_instance(callback, Status::Fatal, &format!("{function}: internal error: {report}")));
        std::ptr::null_mut()
    })
}

/// # Safety
/// The arguments of fmi3InstantiateModelExchange, as the standard defines them.
#[inline]
pub unsafe fn instantiate_model_exchange<M: Model>(request: Request) -> fmi3Instance {
    // SAFETY: as this function's contract.
    unsafe { instantiate::<M>(request, Interface::ModelExchange, "fmi3InstantiateModelExchange", None) }
}

/// # Safety
/// The arguments of fmi3InstantiateCoSimulation, as the standard defines them. No model here reads
/// resources, returns early, or has intermediate variables: the resource path, `earlyReturnAllowed` and
/// the intermediate-update callback are not needed.
#[inline]
pub unsafe fn instantiate_co_simulation<M: Model>(
    request: Request,
    event_mode_used: fmi3Boolean,
    required_intermediate_variables: *const fmi3ValueReference,
    n_required_intermediate_variables: usize,
) -> fmi3Instance {
    let refusal = if event_mode_used != fmi3False {
        Some("eventModeUsed = true, but this FMU has no Event Mode in co-simulation (hasEventMode = false)".into())
    } else if n_required_intermediate_variables > 0 {
        // SAFETY: as this function's contract (the array is read only to name its first entry).
        let first = unsafe { slice(required_intermediate_variables, n_required_intermediate_variables, "") }
            .ok()
            .and_then(|vrs| vrs.first().copied());
        Some(format!(
            "nRequiredIntermediateVariables = {n_required_intermediate_variables} (first value reference \
             {first:?}), but no variable of this FMU has intermediateUpdate = true"
        ))
    } else {
        None
    };
    // SAFETY: as this function's contract.
    unsafe { instantiate::<M>(request, Interface::CoSimulation, "fmi3InstantiateCoSimulation", refusal) }
}

/// # Safety
/// The arguments of fmi3InstantiateScheduledExecution. This FMU has no `<ScheduledExecution>`: refused.
#[inline]
pub unsafe fn instantiate_scheduled_execution<M: Model>(request: Request) -> fmi3Instance {
    let callback = Callback::new(request.log_message, request.environment);
    log_without_instance(
        callback,
        Status::Error,
        "fmi3InstantiateScheduledExecution: this FMU offers no Scheduled Execution (its modelDescription.xml has no \
         <ScheduledExecution> element)",
    );
    std::ptr::null_mut()
}

/// fmi3FreeInstance: safe for any pointer, which is read only if it is a live instance of this model
/// (ffi/instances.rs); anything else, a second free among them, is left alone.
#[inline]
pub fn free_instance<M: Model>(c: fmi3Instance) {
    slot::free::<M, Callback, Call>(c, Call::FreeInstance)
}

/// # Safety
/// Standard fmi3SetDebugLogging arguments.
#[inline]
pub unsafe fn set_debug_logging<M: Model>(
    c: fmi3Instance,
    logging_on: fmi3Boolean,
    n: usize,
    categories: *const fmi3String,
) -> fmi3Status {
    // SAFETY: the caller keeps this function's `# Safety` contract: `c` is NULL or a live instance of
    // this model, and every other pointer is NULL or valid for the length the standard gives it.
    unsafe {
        with_instance::<M>(c, Call::SetDebugLogging, |inst| {
            text::configure(&mut inst.logger, logging_on != fmi3False, categories, n)
        })
    }
}

/// fmi3EnterInitializationMode: the experiment (FMI 2.0's fmi2SetupExperiment) and the change of state in
/// one call, both or neither (a tolerance that cannot be adopted is a warning: the call does its work).
///
/// # Safety
/// `c` is NULL or a live instance of this model.
#[inline]
pub unsafe fn enter_initialization_mode<M: Model>(
    c: fmi3Instance,
    tolerance_defined: fmi3Boolean,
    tolerance: fmi3Float64,
    start_time: fmi3Float64,
    stop_time_defined: fmi3Boolean,
    stop_time: fmi3Float64,
) -> fmi3Status {
    // SAFETY: as this function's contract.
    unsafe {
        with_instance::<M>(c, Call::EnterInitializationMode, |inst| {
            let tolerance = (tolerance_defined != fmi3False).then_some(tolerance);
            let stop = (stop_time_defined != fmi3False).then_some(stop_time);
            let setup = inst.setup_experiment("fmi3EnterInitializationMode", tolerance, start_time, stop);
            if let Err(notice) = &setup {
                if notice.status() > Status::Warning {
                    return setup;
                }
            }
            inst.enter_initialization_mode()?;
            setup
        })
    }
}

/// # Safety
/// `c` is NULL or a live instance of this model.
#[inline]
pub unsafe fn exit_initialization_mode<M: Model>(c: fmi3Instance) -> fmi3Status {
    // SAFETY: as this function's contract.
    unsafe { with_instance::<M>(c, Call::ExitInitializationMode, |inst| inst.exit_initialization_mode()) }
}

/// # Safety
/// `c` is NULL or a live instance of this model.
#[inline]
pub unsafe fn enter_event_mode<M: Model>(c: fmi3Instance) -> fmi3Status {
    // SAFETY: as this function's contract.
    unsafe { with_instance::<M>(c, Call::EnterEventMode, |inst| inst.enter_event_mode()) }
}

/// # Safety
/// `c` is NULL or a live instance of this model.
#[inline]
pub unsafe fn terminate<M: Model>(c: fmi3Instance) -> fmi3Status {
    // SAFETY: as this function's contract.
    unsafe { with_instance::<M>(c, Call::Terminate, |inst| inst.terminate()) }
}

/// # Safety
/// `c` is NULL or a live instance of this model.
#[inline]
pub unsafe fn reset<M: Model>(c: fmi3Instance) -> fmi3Status {
    // SAFETY: as this function's contract.
    unsafe { with_instance::<M>(c, Call::Reset, |inst| inst.reset()) }
}

/// A call this FMU declares absent, or allows in no state (the state table refuses it first then): the
/// refusal names what the description says.
///
/// # Safety
/// `c` is NULL or a live instance of this model.
#[inline]
pub unsafe fn not_provided<M: Model>(c: fmi3Instance, call: Call, why: &'static str) -> fmi3Status {
    // SAFETY: as this function's contract.
    unsafe { with_instance::<M>(c, call, |_| Err(error(why))) }
}

/// fmi3GetNumberOfVariableDependencies and fmi3GetVariableDependencies.
pub const NO_PER_ELEMENT_DEPENDENCIES: &str = "not provided (providesPerElementDependencies = false): every \
     dependency is in modelDescription.xml's ModelStructure";
