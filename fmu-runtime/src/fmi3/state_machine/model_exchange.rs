//! The FMI 3.0 model exchange state machine (§3.2) as one table, the twin of the co-simulation
//! table (co_simulation.rs). Instantiated -> (fmi3EnterInitializationMode) InitializationMode ->
//! (fmi3ExitInitializationMode) EventMode <-> ContinuousTimeMode (fmi3EnterContinuousTimeMode,
//! fmi3EnterEventMode); fmi3Terminate from either; fmi3Reset from anywhere short of Fatal. Transitions are
//! made by the calls themselves (core/); this table only guards them.

use crate::core::State;
use crate::fmi3::call::Call;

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
        SetDebugLogging | Reset => ALIVE,
        // As for co-simulation: freeing is the one safe thing left after fmi3Fatal.
        FreeInstance => ALIVE | FATAL,
        EnterInitializationMode => INST,
        ExitInitializationMode => INIT,
        Terminate => EVENT | CONT,
        GetFloat32 | GetFloat64 | GetInt8 | GetUInt8 | GetInt16 | GetUInt16 | GetInt32 | GetUInt32 | GetInt64
        | GetUInt64 | GetBoolean | GetString | GetBinary => INIT | EVENT | CONT | TERM | ERR,
        // In continuous-time mode only continuous inputs may change; the others, discrete inputs and
        // tunable parameters, change at events. The sets of the types the variables have are admitted here
        // all the same and the variable rules decide, as for FMI 2.0 (core/access.rs, `Instance::set`): a
        // change of any other is refused there, naming the rule, and a set to the value the variable holds
        // changes nothing and is accepted (docs/fmu-contracts.md §6).
        SetFloat32 | SetFloat64 | SetInt32 | SetBoolean => INST | INIT | EVENT | CONT,
        // No variable has these types: refused in every state, here at events only as FMI 3.0 says.
        SetInt8 | SetUInt8 | SetInt16 | SetUInt16 | SetUInt32 | SetInt64 | SetUInt64 | SetString | SetBinary => {
            INST | INIT | EVENT
        }
        GetNumberOfVariableDependencies | GetVariableDependencies => ALIVE,
        GetFMUState | SetFMUState | FreeFMUState | SerializedFMUStateSize | SerializeFMUState | DeserializeFMUState => {
            ALIVE
        }
        GetDirectionalDerivative | GetAdjointDerivative => INIT | EVENT | CONT | TERM | ERR,
        EnterEventMode => CONT,
        UpdateDiscreteStates | EnterContinuousTimeMode => EVENT,
        CompletedIntegratorStep | SetContinuousStates => CONT,
        SetTime => EVENT | CONT,
        GetContinuousStateDerivatives | GetEventIndicators | GetContinuousStates | GetNominalsOfContinuousStates => {
            INIT | EVENT | CONT | TERM | ERR
        }
        // Their answers are fixed by the description: any state.
        GetNumberOfEventIndicators | GetNumberOfContinuousStates => ALIVE,
        // Clocks, structural parameters, scheduled execution: none here (Call::refusal_note says which).
        EvaluateDiscreteStates => 0,
        GetClock | SetClock | GetIntervalDecimal | GetIntervalFraction | GetShiftDecimal | GetShiftFraction
        | SetIntervalDecimal | SetIntervalFraction | SetShiftDecimal | SetShiftFraction => 0,
        EnterConfigurationMode | ExitConfigurationMode | ActivateModelPartition => 0,
        // Co-simulation's own calls.
        EnterStepMode | GetOutputDerivatives | DoStep => 0,
    }
}

#[cfg(test)]
mod tests {
    use super::super::allows as allowed_in;
    use crate::core::{Interface, State};
    use crate::fmi3::call::Call;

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
        assert!(allows(Call::UpdateDiscreteStates, State::EventMode));
        assert!(!allows(Call::UpdateDiscreteStates, State::ContinuousTimeMode));
        assert!(allows(Call::EnterEventMode, State::ContinuousTimeMode));
        assert!(!allows(Call::EnterEventMode, State::EventMode), "FMI 3.0 enters Event Mode from continuous time");
        assert!(!allows(Call::EnterContinuousTimeMode, State::ContinuousTimeMode));
    }

    #[test]
    fn sets_reach_the_variable_rules_in_continuous_time_mode() {
        for call in [Call::SetFloat64, Call::SetInt32, Call::SetBoolean] {
            assert!(allows(call, State::ContinuousTimeMode), "{call:?}");
            assert!(allows(call, State::EventMode), "{call:?}");
            assert!(!allows(call, State::Terminated), "{call:?}");
        }
        assert!(!allows(Call::SetString, State::ContinuousTimeMode));
    }
}
