//! The FMI 2.0 model exchange state machine (§3.2.3) as one table: which call is allowed in which state,
//! the twin of the co-simulation table (co_simulation.rs). Transitions are made by the calls themselves
//! (core/); this table only guards them.
//!
//! Instantiated -> (fmi2EnterInitializationMode) InitializationMode -> (fmi2ExitInitializationMode)
//! EventMode <-> ContinuousTimeMode (fmi2EnterContinuousTimeMode, fmi2EnterEventMode); fmi2Terminate
//! from either; fmi2Reset from anywhere short of Fatal.

use crate::core::State;
use crate::fmi2::call::Call;

const INST: u16 = State::Instantiated.bit();
const INIT: u16 = State::InitializationMode.bit();
const EVENT: u16 = State::EventMode.bit();
const CONT: u16 = State::ContinuousTimeMode.bit();
const TERM: u16 = State::Terminated.bit();
const ERR: u16 = State::Error.bit();
const FATAL: u16 = State::Fatal.bit();
/// Every model exchange state short of Fatal.
pub(super) const ALIVE: u16 = INST | INIT | EVENT | CONT | TERM | ERR;

/// The table: the states in which the standard allows this call for model exchange.
#[inline(always)]
pub(super) const fn allowed(call: Call) -> u16 {
    use Call::*;
    match call {
        SetDebugLogging => ALIVE,
        // As for co-simulation: freeing is the one safe thing left after fmi2Fatal.
        FreeInstance => ALIVE | FATAL,
        SetupExperiment | EnterInitializationMode => INST,
        ExitInitializationMode => INIT,
        Terminate => EVENT | CONT,
        Reset => ALIVE,
        GetReal | GetInteger | GetBoolean | GetString => INIT | EVENT | CONT | TERM | ERR,
        // In continuous-time mode only continuous inputs may change; the others, discrete inputs and
        // tunable parameters, change at events. The sets are admitted here all the same and the variable
        // rules decide (core/access.rs, `Instance::set`): a change of any other is refused there, naming
        // the rule, and a set to the value the variable holds changes nothing and is accepted (OMSimulator
        // sets every connected input after the event iteration, Booleans included).
        SetReal | SetInteger | SetBoolean => INST | INIT | EVENT | CONT,
        SetString => INST | INIT | EVENT,
        GetFMUstate | SetFMUstate | FreeFMUstate => ALIVE,
        SerializedFMUstateSize | SerializeFMUstate | DeSerializeFMUstate => ALIVE,
        GetDirectionalDerivative => INIT | EVENT | CONT | TERM | ERR,
        EnterEventMode => EVENT | CONT,
        NewDiscreteStates | EnterContinuousTimeMode => EVENT,
        CompletedIntegratorStep | SetContinuousStates => CONT,
        SetTime => EVENT | CONT,
        GetEventIndicators | GetContinuousStates => INIT | EVENT | CONT | TERM | ERR,
        GetDerivatives => EVENT | CONT | TERM | ERR,
        GetNominalsOfContinuousStates => INST | EVENT | CONT | TERM | ERR,
        // Co-simulation's own calls.
        SetRealInputDerivatives
        | GetRealOutputDerivatives
        | DoStep
        | CancelStep
        | GetStatus
        | GetRealStatus
        | GetIntegerStatus
        | GetBooleanStatus
        | GetStringStatus => 0,
    }
}

#[cfg(test)]
mod tests {
    use super::super::allows as allowed_in;
    use crate::core::{Interface, State};
    use crate::fmi2::call::Call;

    fn allows(call: Call, state: State) -> bool {
        allowed_in(call, Interface::ModelExchange, state)
    }

    #[test]
    fn continuous_states_are_set_only_in_continuous_time_mode() {
        assert!(allows(Call::SetContinuousStates, State::ContinuousTimeMode));
        for s in [State::Instantiated, State::InitializationMode, State::EventMode, State::Terminated] {
            assert!(!allows(Call::SetContinuousStates, s), "{s:?}");
        }
    }

    #[test]
    fn event_iteration_only_in_event_mode() {
        assert!(allows(Call::NewDiscreteStates, State::EventMode));
        assert!(!allows(Call::NewDiscreteStates, State::ContinuousTimeMode));
        assert!(allows(Call::EnterEventMode, State::ContinuousTimeMode));
        assert!(!allows(Call::EnterContinuousTimeMode, State::ContinuousTimeMode));
    }

    #[test]
    fn sets_reach_the_variable_rules_in_continuous_time_mode() {
        for call in [Call::SetReal, Call::SetInteger, Call::SetBoolean] {
            assert!(allows(call, State::ContinuousTimeMode), "{call:?}");
            assert!(allows(call, State::EventMode), "{call:?}");
            assert!(!allows(call, State::Terminated), "{call:?}");
        }
    }
}
