//! The FMI 2.0 state machines, one table per interface: co-simulation (§4.2.4, co_simulation.rs) and
//! model exchange (§3.2.3, model_exchange.rs), each a `const fn` of the call giving the set of states
//! that allow it. Transitions are made by the calls themselves (core/); the tables only guard them, and
//! this file picks the table of the instance's interface for the slot ([`ffi::slot::Call`](crate::ffi::slot::Call)).
//!
//! What fmi2Error means here (decided for issue 14, docs/reliability.md): a call that returns fmi2Error
//! was refused before it changed anything, so no call ever leads to the Error state (declared for the
//! standard's tables, never entered, refused in a restored FMU state): the instance stays in the state it
//! was in and every call of that state remains allowed. The standard (§2.1.3) lets a master do no more
//! after fmi2Error than fmi2SetFMUstate, fmi2Reset or fmi2FreeInstance; those work, and a master that goes
//! on instead finds the instance as it was. fmi2Discard from fmi2DoStep leads to StepFailed; a panic, the
//! only unrecoverable failure, to Fatal, where only fmi2FreeInstance is accepted.

mod co_simulation;
mod model_exchange;

use crate::core::{Interface, State};
use crate::ffi::calls::slot_call;
use crate::fmi2::call::Call;

/// Whether the interface's table allows this call in this state.
#[inline(always)]
pub fn allows(call: Call, interface: Interface, state: State) -> bool {
    // A branch per interface, each testing a constant mask (the call is a constant where this is inlined):
    // one instruction fewer on every call than selecting the mask first.
    match interface {
        Interface::CoSimulation => co_simulation::allowed(call) & state.bit() != 0,
        Interface::ModelExchange => model_exchange::allowed(call) & state.bit() != 0,
    }
}

/// Whether an instance of this interface can be in this state (short of Fatal): a restored FMU state
/// made by the other interface's instance is refused.
pub fn can_be_in(interface: Interface, state: State) -> bool {
    let alive = match interface {
        Interface::CoSimulation => co_simulation::ALIVE,
        Interface::ModelExchange => model_exchange::ALIVE,
    };
    alive & state.bit() != 0
}

/// FMI 2.0 names its states as the core does.
fn state_name(state: State) -> &'static str {
    state.name()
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
        for s in [State::EventMode, State::ContinuousTimeMode, State::Fatal] {
            assert!(!can_be_in(Interface::CoSimulation, s), "{s:?}");
        }
    }
}
