//! The functions only FMI 3.0 co-simulation has (§4.2): the step with its out-arguments, and the output
//! derivatives (the controller's, of orders up to its maxOutputDerivativeOrder; FMI 3.0 has no input
//! derivatives, so the plant takes none).

use super::call::Call;
use super::common::with_instance;
use super::types::*;
use crate::core::error;
use crate::ffi::args::Writer;
use crate::ffi::values::output_derivatives;
use crate::model::Model;

/// The out-arguments of fmi3DoStep.
pub struct StepOut {
    pub event_handling_needed: *mut fmi3Boolean,
    pub terminate_simulation: *mut fmi3Boolean,
    pub early_return: *mut fmi3Boolean,
    pub last_successful_time: *mut fmi3Float64,
}

/// fmi3DoStep: the core's step, its arguments checked as FMI 2.0's are. A step that fails returns
/// fmi3Discard with the instance as it was at the step's start, still in Step Mode (the master may retry
/// with a shorter step or restore a state); `lastSuccessfulTime` is then that start. No event is ever
/// signalled (no Event Mode), no step returns early, none asks to terminate.
///
/// # Safety
/// `c` is NULL or a live instance of this model; each out-pointer is NULL or valid for one write.
#[inline]
pub unsafe fn do_step<M: Model>(
    c: fmi3Instance,
    current_communication_point: fmi3Float64,
    communication_step_size: fmi3Float64,
    _no_set_fmu_state_prior: fmi3Boolean,
    to: StepOut,
) -> fmi3Status {
    // SAFETY: as this function's contract.
    unsafe {
        with_instance::<M>(c, Call::DoStep, |inst| {
            // Writers, not references: an importer may pass one variable for several flags.
            let event = Writer::new(to.event_handling_needed, "eventHandlingNeeded")?;
            let terminate = Writer::new(to.terminate_simulation, "terminateSimulation")?;
            let early = Writer::new(to.early_return, "earlyReturn")?;
            let last = Writer::new(to.last_successful_time, "lastSuccessfulTime")?;
            let outcome = inst.step(current_communication_point, communication_step_size);
            event.write(fmi3False);
            terminate.write(fmi3False);
            early.write(fmi3False);
            last.write(inst.time());
            outcome
        })
    }
}

/// fmi3GetOutputDerivatives: the derivatives of the outputs the model declares (the controller's u of
/// orders 1..6 from its jet: core/time_derivatives.rs), as fmi2GetRealOutputDerivatives gives them. Every
/// variable is a scalar: nValues must equal nValueReferences.
///
/// # Safety
/// [the C functions' contract](crate::fmi3#the-c-functions-contract): `c` a component; `vr` and `orders`
/// input arrays of `n_vrs`, `values` an output array of `n_values`.
#[inline]
pub unsafe fn get_output_derivatives<M: Model>(
    c: fmi3Instance,
    vr: *const fmi3ValueReference,
    n_vrs: usize,
    orders: *const fmi3Int32,
    values: *mut fmi3Float64,
    n_values: usize,
) -> fmi3Status {
    // SAFETY: the caller keeps this function's `# Safety` contract, which is what the checks of ffi/ and
    // the calls below rely on.
    unsafe {
        with_instance::<M>(c, Call::GetOutputDerivatives, |inst| {
            if n_values != n_vrs {
                return Err(error(format!(
                    "nValues = {n_values}, nValueReferences = {n_vrs}: every variable of this FMU is a scalar"
                )));
            }
            output_derivatives(inst, vr, orders, values, n_vrs, ["valueReferences[]", "orders[]", "values[]"])
        })
    }
}
