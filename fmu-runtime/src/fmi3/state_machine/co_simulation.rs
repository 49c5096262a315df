//! The FMI 3.0 co-simulation state machine (§4.2) as one table: which call is allowed in which
//! state. This FMU declares `hasEventMode = false`, so an instance goes Instantiated ->
//! (fmi3EnterInitializationMode) InitializationMode -> (fmi3ExitInitializationMode) Step Mode (the core's
//! StepComplete) -> (fmi3Terminate) Terminated; fmi3Reset from anywhere short of Fatal. A step that fails
//! returns fmi3Discard and leaves the instance in Step Mode at the step's start (§2.2.3: "the FMU is in the
//! same state as before the call"), so StepFailed is never entered. Transitions are made by the calls
//! themselves (core/); this table only guards them.

use crate::core::State;
use crate::fmi3::call::Call;

const INST: u16 = State::Instantiated.bit();
const INIT: u16 = State::InitializationMode.bit();
const STEP: u16 = State::StepComplete.bit();
const TERM: u16 = State::Terminated.bit();
const ERR: u16 = State::Error.bit();
const FATAL: u16 = State::Fatal.bit();
/// Every state a co-simulation instance can be in short of Fatal.
pub(super) const ALIVE: u16 = INST | INIT | STEP | TERM | ERR;

/// The table: the states in which the standard allows this call for co-simulation (and this FMU offers it).
#[inline(always)]
pub(super) const fn allowed(call: Call) -> u16 {
    use Call::*;
    match call {
        SetDebugLogging | Reset => ALIVE,
        // The standard forbids every call after fmi3Fatal; freeing the memory is still the only safe thing a
        // host can do, so it is accepted.
        FreeInstance => ALIVE | FATAL,
        EnterInitializationMode => INST,
        ExitInitializationMode => INIT,
        Terminate => STEP,
        GetFloat32 | GetFloat64 | GetInt8 | GetUInt8 | GetInt16 | GetUInt16 | GetInt32 | GetUInt32 | GetInt64
        | GetUInt64 | GetBoolean | GetString | GetBinary => INIT | STEP | TERM | ERR,
        // Which variables may be set in which state is the variable rules' (core/access.rs).
        SetFloat32 | SetFloat64 | SetInt8 | SetUInt8 | SetInt16 | SetUInt16 | SetInt32 | SetUInt32 | SetInt64
        | SetUInt64 | SetBoolean | SetString | SetBinary => INST | INIT | STEP,
        // Answered (not provided) in any state.
        GetNumberOfVariableDependencies | GetVariableDependencies => ALIVE,
        GetFMUState | SetFMUState | FreeFMUState | SerializedFMUStateSize | SerializeFMUState | DeserializeFMUState => {
            ALIVE
        }
        GetDirectionalDerivative | GetAdjointDerivative => INIT | STEP | TERM | ERR,
        GetOutputDerivatives => STEP | TERM | ERR,
        DoStep => STEP,
        // Event Mode (hasEventMode = false), clocks, structural parameters, scheduled execution: none here
        // (Call::refusal_note says which).
        EnterEventMode | EnterStepMode | UpdateDiscreteStates | EvaluateDiscreteStates => 0,
        GetClock | SetClock | GetIntervalDecimal | GetIntervalFraction | GetShiftDecimal | GetShiftFraction
        | SetIntervalDecimal | SetIntervalFraction | SetShiftDecimal | SetShiftFraction => 0,
        EnterConfigurationMode | ExitConfigurationMode | ActivateModelPartition => 0,
        // Model exchange's own calls.
        EnterContinuousTimeMode
        | CompletedIntegratorStep
        | SetTime
        | SetContinuousStates
        | GetContinuousStateDerivatives
        | GetEventIndicators
        | GetContinuousStates
        | GetNominalsOfContinuousStates
        | GetNumberOfEventIndicators
        | GetNumberOfContinuousStates => 0,
    }
}

#[cfg(test)]
mod tests {
    use super::super::allows as allowed_in;
    use crate::core::{Interface, State};
    use crate::fmi3::call::Call;

    fn allows(call: Call, state: State) -> bool {
        allowed_in(call, Interface::CoSimulation, state)
    }

    #[test]
    fn do_step_only_in_step_mode() {
        assert!(allows(Call::DoStep, State::StepComplete));
        for s in [State::Instantiated, State::InitializationMode, State::Terminated, State::Fatal] {
            assert!(!allows(Call::DoStep, s), "{s:?}");
        }
    }

    #[test]
    fn initialization_takes_the_experiment_and_ends_in_step_mode() {
        assert!(allows(Call::EnterInitializationMode, State::Instantiated));
        assert!(!allows(Call::EnterInitializationMode, State::InitializationMode));
        assert!(allows(Call::ExitInitializationMode, State::InitializationMode));
        assert!(!allows(Call::GetFloat64, State::Instantiated));
        assert!(!allows(Call::EnterStepMode, State::InitializationMode), "no Event Mode: no fmi3EnterStepMode");
    }

    #[test]
    fn nothing_but_free_after_fatal() {
        assert!(allows(Call::FreeInstance, State::Fatal));
        assert!(!allows(Call::Reset, State::Fatal));
        assert!(!allows(Call::GetFloat64, State::Fatal));
    }
}
