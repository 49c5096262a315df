//! The C functions only FMI 2.0 model exchange has (§3.2.1), generic over the model, exported under the
//! standard's names by [`export_fmi2_model_exchange!`](crate::export_fmi2_model_exchange) (which
//! [`export_fmi2!`](crate::export_fmi2) invokes). Like the common ones: pointers checked, the state table
//! asked (state_machine/model_exchange.rs), the call run behind `catch_unwind`.

use super::call::Call;
use super::common::with_instance;
use super::types::*;
use crate::core::continuous::EventInfo;
use crate::ffi::args::{out, slice, slice_mut, Writer};
use crate::model::Model;

fn boolean(b: bool) -> fmi2Boolean {
    if b {
        fmi2True
    } else {
        fmi2False
    }
}

/// The event iteration's answer in FMI 2.0's C layout.
fn c_event_info(info: EventInfo) -> fmi2EventInfo {
    fmi2EventInfo {
        newDiscreteStatesNeeded: boolean(info.new_discrete_states_needed),
        terminateSimulation: boolean(info.terminate_simulation),
        nominalsOfContinuousStatesChanged: boolean(info.nominals_of_continuous_states_changed),
        valuesOfContinuousStatesChanged: boolean(info.values_of_continuous_states_changed),
        nextEventTimeDefined: boolean(info.next_event_time.is_some()),
        nextEventTime: info.next_event_time.unwrap_or(0.0),
    }
}

/// # Safety
/// `c` is an instance of this model.
#[inline]
pub unsafe fn set_time<M: Model>(c: fmi2Component, time: fmi2Real) -> fmi2Status {
    // SAFETY: the caller keeps this function's `# Safety` contract: `c` is NULL or a live instance of
    // this model, and every other pointer is NULL or valid for the length the standard gives it.
    unsafe { with_instance::<M>(c, Call::SetTime, |inst| inst.set_time(time)) }
}

/// # Safety
/// Standard fmi2SetContinuousStates arguments.
#[inline]
pub unsafe fn set_continuous_states<M: Model>(c: fmi2Component, x: *const fmi2Real, nx: usize) -> fmi2Status {
    // SAFETY: the caller keeps this function's `# Safety` contract: `c` is NULL or a live instance of
    // this model, and every other pointer is NULL or valid for the length the standard gives it.
    unsafe {
        with_instance::<M>(c, Call::SetContinuousStates, |inst| {
            let x = slice(x, nx, "x[]")?;
            inst.set_continuous_states(x)
        })
    }
}

/// # Safety
/// Standard fmi2GetContinuousStates arguments.
#[inline]
pub unsafe fn get_continuous_states<M: Model>(c: fmi2Component, x: *mut fmi2Real, nx: usize) -> fmi2Status {
    // SAFETY: the caller keeps this function's `# Safety` contract: `c` is NULL or a live instance of
    // this model, and every other pointer is NULL or valid for the length the standard gives it.
    unsafe {
        with_instance::<M>(c, Call::GetContinuousStates, |inst| {
            let x = slice_mut(x, nx, "x[]")?;
            inst.get_continuous_states(x)
        })
    }
}

/// # Safety
/// Standard fmi2GetDerivatives arguments.
#[inline]
pub unsafe fn get_derivatives<M: Model>(c: fmi2Component, dx: *mut fmi2Real, nx: usize) -> fmi2Status {
    // SAFETY: the caller keeps this function's `# Safety` contract: `c` is NULL or a live instance of
    // this model, and every other pointer is NULL or valid for the length the standard gives it.
    unsafe {
        with_instance::<M>(c, Call::GetDerivatives, |inst| {
            let dx = slice_mut(dx, nx, "derivatives[]")?;
            inst.get_derivatives(dx)
        })
    }
}

/// # Safety
/// Standard fmi2GetEventIndicators arguments.
#[inline]
pub unsafe fn get_event_indicators<M: Model>(c: fmi2Component, indicators: *mut fmi2Real, ni: usize) -> fmi2Status {
    // SAFETY: the caller keeps this function's `# Safety` contract: `c` is NULL or a live instance of
    // this model, and every other pointer is NULL or valid for the length the standard gives it.
    unsafe {
        with_instance::<M>(c, Call::GetEventIndicators, |inst| {
            let indicators = slice_mut(indicators, ni, "eventIndicators[]")?;
            inst.get_event_indicators(indicators)
        })
    }
}

/// # Safety
/// Standard fmi2GetNominalsOfContinuousStates arguments.
#[inline]
pub unsafe fn get_nominals_of_continuous_states<M: Model>(
    c: fmi2Component,
    nominals: *mut fmi2Real,
    nx: usize,
) -> fmi2Status {
    // SAFETY: the caller keeps this function's `# Safety` contract: `c` is NULL or a live instance of
    // this model, and every other pointer is NULL or valid for the length the standard gives it.
    unsafe {
        with_instance::<M>(c, Call::GetNominalsOfContinuousStates, |inst| {
            let nominals = slice_mut(nominals, nx, "x_nominal[]")?;
            inst.get_nominals(nominals)
        })
    }
}

/// # Safety
/// Standard fmi2CompletedIntegratorStep arguments.
#[inline]
pub unsafe fn completed_integrator_step<M: Model>(
    c: fmi2Component,
    _no_set_fmu_state_prior: fmi2Boolean,
    enter_event_mode: *mut fmi2Boolean,
    terminate_simulation: *mut fmi2Boolean,
) -> fmi2Status {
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
/// `c` is an instance of this model.
#[inline]
pub unsafe fn enter_event_mode<M: Model>(c: fmi2Component) -> fmi2Status {
    // SAFETY: the caller keeps this function's `# Safety` contract: `c` is NULL or a live instance of
    // this model, and every other pointer is NULL or valid for the length the standard gives it.
    unsafe { with_instance::<M>(c, Call::EnterEventMode, |inst| inst.enter_event_mode()) }
}

/// # Safety
/// Standard fmi2NewDiscreteStates arguments.
#[inline]
pub unsafe fn new_discrete_states<M: Model>(c: fmi2Component, event_info: *mut fmi2EventInfo) -> fmi2Status {
    // SAFETY: the caller keeps this function's `# Safety` contract: `c` is NULL or a live instance of
    // this model, and every other pointer is NULL or valid for the length the standard gives it.
    unsafe {
        with_instance::<M>(c, Call::NewDiscreteStates, |inst| {
            let event_info = out(event_info, "fmi2EventInfo")?;
            *event_info = c_event_info(inst.new_discrete_states()?);
            Ok(())
        })
    }
}

/// # Safety
/// `c` is an instance of this model.
#[inline]
pub unsafe fn enter_continuous_time_mode<M: Model>(c: fmi2Component) -> fmi2Status {
    // SAFETY: the caller keeps this function's `# Safety` contract: `c` is NULL or a live instance of
    // this model, and every other pointer is NULL or valid for the length the standard gives it.
    unsafe { with_instance::<M>(c, Call::EnterContinuousTimeMode, |inst| inst.enter_continuous_time_mode()) }
}
