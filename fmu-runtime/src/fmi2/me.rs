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
/// [the C functions' contract](crate::fmi2#the-c-functions-contract): `c` a component.
#[inline]
pub unsafe fn set_time<M: Model>(c: fmi2Component, time: fmi2Real) -> fmi2Status {
    // SAFETY: the caller keeps this function's `# Safety` contract, which is what the checks of ffi/ and
    // the calls below rely on.
    unsafe { with_instance::<M>(c, Call::SetTime, |inst| inst.set_time(time)) }
}

/// # Safety
/// [the C functions' contract](crate::fmi2#the-c-functions-contract): `c` a component; `x` an input array of
/// `nx`.
#[inline]
pub unsafe fn set_continuous_states<M: Model>(c: fmi2Component, x: *const fmi2Real, nx: usize) -> fmi2Status {
    // SAFETY: the caller keeps this function's `# Safety` contract, which is what the checks of ffi/ and
    // the calls below rely on.
    unsafe {
        with_instance::<M>(c, Call::SetContinuousStates, |inst| {
            let x = slice(x, nx, "x[]")?;
            inst.set_continuous_states(x)
        })
    }
}

/// # Safety
/// [the C functions' contract](crate::fmi2#the-c-functions-contract): `c` a component; `x` an output array of
/// `nx`.
#[inline]
pub unsafe fn get_continuous_states<M: Model>(c: fmi2Component, x: *mut fmi2Real, nx: usize) -> fmi2Status {
    // SAFETY: the caller keeps this function's `# Safety` contract, which is what the checks of ffi/ and
    // the calls below rely on.
    unsafe {
        with_instance::<M>(c, Call::GetContinuousStates, |inst| {
            let x = slice_mut(x, nx, "x[]")?;
            inst.get_continuous_states(x)
        })
    }
}

/// # Safety
/// [the C functions' contract](crate::fmi2#the-c-functions-contract): `c` a component; `dx` an output array of
/// `nx`.
#[inline]
pub unsafe fn get_derivatives<M: Model>(c: fmi2Component, dx: *mut fmi2Real, nx: usize) -> fmi2Status {
    // SAFETY: the caller keeps this function's `# Safety` contract, which is what the checks of ffi/ and
    // the calls below rely on.
    unsafe {
        with_instance::<M>(c, Call::GetDerivatives, |inst| {
            let dx = slice_mut(dx, nx, "derivatives[]")?;
            inst.get_derivatives(dx)
        })
    }
}

/// # Safety
/// [the C functions' contract](crate::fmi2#the-c-functions-contract): `c` a component; `indicators` an output
/// array of `ni`.
#[inline]
pub unsafe fn get_event_indicators<M: Model>(c: fmi2Component, indicators: *mut fmi2Real, ni: usize) -> fmi2Status {
    // SAFETY: the caller keeps this function's `# Safety` contract, which is what the checks of ffi/ and
    // the calls below rely on.
    unsafe {
        with_instance::<M>(c, Call::GetEventIndicators, |inst| {
            let indicators = slice_mut(indicators, ni, "eventIndicators[]")?;
            inst.get_event_indicators(indicators)
        })
    }
}

/// # Safety
/// [the C functions' contract](crate::fmi2#the-c-functions-contract): `c` a component; `nominals` an output array
/// of `nx`.
#[inline]
pub unsafe fn get_nominals_of_continuous_states<M: Model>(
    c: fmi2Component,
    nominals: *mut fmi2Real,
    nx: usize,
) -> fmi2Status {
    // SAFETY: the caller keeps this function's `# Safety` contract, which is what the checks of ffi/ and
    // the calls below rely on.
    unsafe {
        with_instance::<M>(c, Call::GetNominalsOfContinuousStates, |inst| {
            let nominals = slice_mut(nominals, nx, "x_nominal[]")?;
            inst.get_nominals(nominals)
        })
    }
}

/// # Safety
/// [the C functions' contract](crate::fmi2#the-c-functions-contract): `c` a component; `enter_event_mode` and
/// `terminate_simulation` out-parameters (they may be one).
#[inline]
pub unsafe fn completed_integrator_step<M: Model>(
    c: fmi2Component,
    _no_set_fmu_state_prior: fmi2Boolean,
    enter_event_mode: *mut fmi2Boolean,
    terminate_simulation: *mut fmi2Boolean,
) -> fmi2Status {
    // SAFETY: the caller keeps this function's `# Safety` contract, which is what the checks of ffi/ and
    // the calls below rely on.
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
/// [the C functions' contract](crate::fmi2#the-c-functions-contract): `c` a component.
#[inline]
pub unsafe fn enter_event_mode<M: Model>(c: fmi2Component) -> fmi2Status {
    // SAFETY: the caller keeps this function's `# Safety` contract, which is what the checks of ffi/ and
    // the calls below rely on.
    unsafe { with_instance::<M>(c, Call::EnterEventMode, |inst| inst.enter_event_mode()) }
}

/// # Safety
/// [the C functions' contract](crate::fmi2#the-c-functions-contract): `c` a component; `event_info` an
/// out-parameter.
#[inline]
pub unsafe fn new_discrete_states<M: Model>(c: fmi2Component, event_info: *mut fmi2EventInfo) -> fmi2Status {
    // SAFETY: the caller keeps this function's `# Safety` contract, which is what the checks of ffi/ and
    // the calls below rely on.
    unsafe {
        with_instance::<M>(c, Call::NewDiscreteStates, |inst| {
            let event_info = out(event_info, "fmi2EventInfo")?;
            *event_info = c_event_info(inst.new_discrete_states()?);
            Ok(())
        })
    }
}

/// # Safety
/// [the C functions' contract](crate::fmi2#the-c-functions-contract): `c` a component.
#[inline]
pub unsafe fn enter_continuous_time_mode<M: Model>(c: fmi2Component) -> fmi2Status {
    // SAFETY: the caller keeps this function's `# Safety` contract, which is what the checks of ffi/ and
    // the calls below rely on.
    unsafe { with_instance::<M>(c, Call::EnterContinuousTimeMode, |inst| inst.enter_continuous_time_mode()) }
}
