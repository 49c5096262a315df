//! The states an instance can be in, for every interface of every standard exported (one superset: a
//! standard's state table says which of them its interfaces use), the interface an instance was made
//! for, and the [`Phase`] each state is in for the variable rules.

use crate::model::Phase;

/// The states of an instance of either interface. `StepInProgress` and `StepCanceled` never occur:
/// fmi2DoStep is synchronous. `EventMode` and `ContinuousTimeMode` are model exchange's, `StepComplete`
/// and `StepFailed` co-simulation's. `Error` is declared for the standard's tables and never entered
/// (fmi2/state_machine/mod.rs says why). The discriminant is the state's code in a serialized FMU state.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[repr(u8)]
pub enum State {
    Instantiated = 1,
    InitializationMode = 2,
    StepComplete = 3,
    StepFailed = 4,
    Terminated = 5,
    Error = 6,
    Fatal = 7,
    EventMode = 8,
    ContinuousTimeMode = 9,
}

impl State {
    pub fn from_code(code: u8) -> Option<State> {
        use State::*;
        [
            Instantiated,
            InitializationMode,
            StepComplete,
            StepFailed,
            Terminated,
            Error,
            Fatal,
            EventMode,
            ContinuousTimeMode,
        ]
        .into_iter()
        .find(|s| *s as u8 == code)
    }

    /// The state's name as the core and FMI 2.0 give it (FMI 3.0 names two of them otherwise: fmi3/).
    pub const fn name(self) -> &'static str {
        match self {
            State::Instantiated => "Instantiated",
            State::InitializationMode => "InitializationMode",
            State::StepComplete => "StepComplete",
            State::StepFailed => "StepFailed",
            State::Terminated => "Terminated",
            State::Error => "Error",
            State::Fatal => "Fatal",
            State::EventMode => "EventMode",
            State::ContinuousTimeMode => "ContinuousTimeMode",
        }
    }

    /// The state's bit in a state table's set of states.
    pub const fn bit(self) -> u16 {
        1 << (self as u8)
    }

    /// After initialization: fixed parameters can no longer be set.
    pub fn is_past_initialization(self) -> bool {
        matches!(self, State::StepComplete | State::EventMode | State::ContinuousTimeMode)
    }

    /// What may be set in this state, as the variable rules ask it.
    #[inline(always)]
    pub fn phase(self) -> Phase {
        if self == State::ContinuousTimeMode {
            Phase::ContinuousTime
        } else if self.is_past_initialization() {
            Phase::Event
        } else {
            Phase::Setup
        }
    }
}

/// The interface an instance was created for (fmi2Instantiate's fmuType).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Interface {
    ModelExchange,
    CoSimulation,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn state_codes_round_trip() {
        for s in [State::Instantiated, State::StepComplete, State::Fatal, State::ContinuousTimeMode] {
            assert_eq!(State::from_code(s as u8), Some(s));
        }
        assert_eq!(State::from_code(0), None);
        assert_eq!(State::from_code(10), None);
    }
}
