//! The C functions only FMI 3.0 model exchange has (§3.2), and fmi3UpdateDiscreteStates, its event
//! iteration, generic over the model. Like the common ones: pointers checked, the state table asked
//! (state_machine/model_exchange.rs), the call run behind `catch_unwind`.

use super::call::Call;
use super::common::with_instance;
use super::types::*;
use crate::ffi::args::{out, slice, slice_mut, Writer};
use crate::model::{number_of_states, Model};

/// # Safety
/// `c` is NULL or a live instance of this model.
#[inline]
pub unsafe fn enter_continuous_time_mode<M: Model>(c: fmi3Instance) -> fmi3Status {
    // SAFETY: as this function's contract.
    unsafe { with_instance::<M>(c, Call::EnterContinuousTimeMode, |inst| inst.enter_continuous_time_mode()) }
}

/// # Safety
/// Standard fmi3CompletedIntegratorStep arguments.
#[inline]
pub unsafe fn completed_integrator_step<M: Model>(
    c: fmi3Instance,
    _no_set_fmu_state_prior: fmi3Boolean,
    enter_event_mode: *mut fmi3Boolean,
    terminate_simulation: *mut fmi3Boolean,
) -> fmi3Status {
    // SAFETY: the caller keeps this function's `# Safety` contract: `c` is NULL or a live instance of
    // this model, and every other pointer is NULL or valid for the length the standard gives it.
    unsafe {
        with_instance::<M>(c, Call::CompletedIntegratorStep, |inst| {
            // Writers, not references: an importer may pass one flag for both.
            let enter = Writer::new(enter_event_mode, "enterEventMode")?;
            let terminate = Writer::new(terminate_simulation, "terminateSimulation")?;
            let end = inst.completed_integrator_step()?;
            enter.write(boolean(end.enter_event_mode));
            terminate.write(boolean(end.terminate_simulation));
            Ok(())
        })
    }
}

/// # Safety
/// `c` is NULL or a live instance of this model.
#[inline]
pub unsafe fn set_time<M: Model>(c: fmi3Instance, time: fmi3Float64) -> fmi3Status {
    // SAFETY: as this function's contract.
    unsafe { with_instance::<M>(c, Call::SetTime, |inst| inst.set_time(time)) }
}

/// # Safety
/// Standard fmi3SetContinuousStates arguments.
#[inline]
pub unsafe fn set_continuous_states<M: Model>(c: fmi3Instance, x: *const fmi3Float64, nx: usize) -> fmi3Status {
    // SAFETY: the caller keeps this function's `# Safety` contract.
    unsafe {
        with_instance::<M>(c, Call::SetContinuousStates, |inst| {
            let x = slice(x, nx, "continuousStates[]")?;
            inst.set_continuous_states(x)
        })
    }
}

/// # Safety
/// Standard fmi3GetContinuousStates arguments.
#[inline]
pub unsafe fn get_continuous_states<M: Model>(c: fmi3Instance, x: *mut fmi3Float64, nx: usize) -> fmi3Status {
    // SAFETY: the caller keeps this function's `# Safety` contract.
    unsafe {
        with_instance::<M>(c, Call::GetContinuousStates, |inst| {
            let x = slice_mut(x, nx, "continuousStates[]")?;
            inst.get_continuous_states(x)
        })
    }
}

/// # Safety
/// Standard fmi3GetContinuousStateDerivatives arguments.
#[inline]
pub unsafe fn get_continuous_state_derivatives<M: Model>(
    c: fmi3Instance,
    dx: *mut fmi3Float64,
    nx: usize,
) -> fmi3Status {
    // SAFETY: the caller keeps this function's `# Safety` contract.
    unsafe {
        with_instance::<M>(c, Call::GetContinuousStateDerivatives, |inst| {
            let dx = slice_mut(dx, nx, "derivatives[]")?;
            inst.get_derivatives(dx)
        })
    }
}

/// # Safety
/// Standard fmi3GetEventIndicators arguments.
#[inline]
pub unsafe fn get_event_indicators<M: Model>(c: fmi3Instance, indicators: *mut fmi3Float64, ni: usize) -> fmi3Status {
    // SAFETY: the caller keeps this function's `# Safety` contract.
    unsafe {
        with_instance::<M>(c, Call::GetEventIndicators, |inst| {
            let indicators = slice_mut(indicators, ni, "eventIndicators[]")?;
            inst.get_event_indicators(indicators)
        })
    }
}

/// # Safety
/// Standard fmi3GetNominalsOfContinuousStates arguments.
#[inline]
pub unsafe fn get_nominals_of_continuous_states<M: Model>(
    c: fmi3Instance,
    nominals: *mut fmi3Float64,
    nx: usize,
) -> fmi3Status {
    // SAFETY: the caller keeps this function's `# Safety` contract.
    unsafe {
        with_instance::<M>(c, Call::GetNominalsOfContinuousStates, |inst| {
            let nominals = slice_mut(nominals, nx, "nominals[]")?;
            inst.get_nominals(nominals)
        })
    }
}

/// # Safety
/// Standard fmi3GetNumberOfEventIndicators arguments.
#[inline]
pub unsafe fn get_number_of_event_indicators<M: Model>(c: fmi3Instance, n: *mut usize) -> fmi3Status {
    // SAFETY: the caller keeps this function's `# Safety` contract.
    unsafe {
        with_instance::<M>(c, Call::GetNumberOfEventIndicators, |_| {
            *out(n, "nEventIndicators")? = M::NUMBER_OF_EVENT_INDICATORS;
            Ok(())
        })
    }
}

/// # Safety
/// Standard fmi3GetNumberOfContinuousStates arguments.
#[inline]
pub unsafe fn get_number_of_continuous_states<M: Model>(c: fmi3Instance, n: *mut usize) -> fmi3Status {
    // SAFETY: the caller keeps this function's `# Safety` contract.
    unsafe {
        with_instance::<M>(c, Call::GetNumberOfContinuousStates, |_| {
            *out(n, "nContinuousStates")? = number_of_states::<M::Var>();
            Ok(())
        })
    }
}

/// The out-arguments of fmi3UpdateDiscreteStates, all checked before the iteration runs.
pub struct UpdateOut {
    pub discrete_states_need_update: *mut fmi3Boolean,
    pub terminate_simulation: *mut fmi3Boolean,
    pub nominals_changed: *mut fmi3Boolean,
    pub values_changed: *mut fmi3Boolean,
    pub next_event_time_defined: *mut fmi3Boolean,
    pub next_event_time: *mut fmi3Float64,
}

/// fmi3UpdateDiscreteStates: one event iteration (the core's, as fmi2NewDiscreteStates'), its answer in
/// FMI 3.0's out-arguments.
///
/// # Safety
/// `c` is NULL or a live instance of this model; each out-pointer is NULL or valid for one write.
#[inline]
pub unsafe fn update_discrete_states<M: Model>(c: fmi3Instance, to: UpdateOut) -> fmi3Status {
    // SAFETY: as this function's contract.
    unsafe {
        with_instance::<M>(c, Call::UpdateDiscreteStates, |inst| {
            // Writers, not references: an importer may pass one variable for several flags (or for all).
            let need = Writer::new(to.discrete_states_need_update, "discreteStatesNeedUpdate")?;
            let terminate = Writer::new(to.terminate_simulation, "terminateSimulation")?;
            let nominals = Writer::new(to.nominals_changed, "nominalsOfContinuousStatesChanged")?;
            let values = Writer::new(to.values_changed, "valuesOfContinuousStatesChanged")?;
            let defined = Writer::new(to.next_event_time_defined, "nextEventTimeDefined")?;
            let next = Writer::new(to.next_event_time, "nextEventTime")?;
            let info = inst.new_discrete_states()?;
            need.write(boolean(info.new_discrete_states_needed));
            terminate.write(boolean(info.terminate_simulation));
            nominals.write(boolean(info.nominals_of_continuous_states_changed));
            values.write(boolean(info.values_of_continuous_states_changed));
            defined.write(boolean(info.next_event_time.is_some()));
            next.write(info.next_event_time.unwrap_or(0.0));
            Ok(())
        })
    }
}
