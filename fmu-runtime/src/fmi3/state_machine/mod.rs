//! The FMI 3.0 state machines, one table per interface: co-simulation (§4.2, co_simulation.rs) and model
//! exchange (§3.2, model_exchange.rs), each a `const fn` of the call giving the set of states that allow
//! it. Transitions are made by the calls themselves (core/); the tables only guard them, and this file
//! picks the table of the instance's interface for the slot ([`ffi::slot::Call`](crate::ffi::slot::Call)).
//!
//! What fmi3Error means here is what fmi2Error means (fmi2/state_machine/mod.rs, docs/reliability.md): a
//! call that returns it was refused before it changed anything, so the instance stays in its state (the
//! Error state is declared for the tables, never entered). FMI 3.0 §2.2.3 lets a master do no more after
//! fmi3Error than fmi3SetFMUState, fmi3Reset or fmi3FreeInstance; those work. fmi3Discard from fmi3DoStep
//! leaves the instance in Step Mode at the step's start; a panic leads to Fatal, where only
//! fmi3FreeInstance is accepted.

mod co_simulation;
mod model_exchange;

use crate::core::{Interface, State};
use crate::ffi::calls::slot_call;
use crate::fmi3::call::Call;

/// Whether the interface's table allows this call in this state.
#[inline(always)]
pub fn allows(call: Call, interface: Interface, state: State) -> bool {
    match interface {
        Interface::CoSimulation => co_simulation::allowed(call) & state.bit() != 0,
        Interface::ModelExchange => model_exchange::allowed(call) & state.bit() != 0,
    }
}

/// Whether an instance of this interface can be in this state (short of Fatal): a restored FMU state made
/// by the other interface's instance is refused.
pub fn can_be_in(interface: Interface, state: State) -> bool {
    let alive = match interface {
        Interface::CoSimulation => co_simulation::ALIVE,
        Interface::ModelExchange => model_exchange::ALIVE,
    };
    alive & state.bit() != 0
}

/// FMI 3.0's names of the states: co-simulation's Step Mode is the core's StepComplete.
pub fn state_name(state: State) -> &'static str {
    match state {
        State::StepComplete => "StepMode",
        other => other.name(),
    }
}

slot_call!(Call, allows, state_name);

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_interfaces_do_not_share_their_own_calls() {
        for s in [State::EventMode, State::ContinuousTimeMode, State::StepComplete] {
            assert!(!allows(Call::DoStep, Interface::ModelExchange, s));
            assert!(!allows(Call::SetTime, Interface::CoSimulation, s));
        }
        for s in [State::StepComplete, State::StepFailed, State::Fatal] {
            assert!(!can_be_in(Interface::ModelExchange, s), "{s:?}");
        }
        for s in [State::EventMode, State::ContinuousTimeMode, State::StepFailed, State::Fatal] {
            assert!(!can_be_in(Interface::CoSimulation, s), "{s:?}");
        }
    }

    #[test]
    fn every_call_is_refused_after_fatal_but_free() {
        for interface in [Interface::CoSimulation, Interface::ModelExchange] {
            for &call in Call::ALL {
                assert_eq!(allows(call, interface, State::Fatal), call == Call::FreeInstance, "{call:?}");
            }
        }
    }
}
