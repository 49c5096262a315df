//! Every FMI 2.0 function that takes an instance, as one enum: its code while it runs, its name in log
//! messages. Which state allows which call is the state tables' (state_machine/).

use crate::ffi::calls::calls;

calls! {
    "fmi2";
    SetDebugLogging,
    FreeInstance,
    SetupExperiment,
    EnterInitializationMode,
    ExitInitializationMode,
    Terminate,
    Reset,
    GetReal,
    GetInteger,
    GetBoolean,
    GetString,
    SetReal,
    SetInteger,
    SetBoolean,
    SetString,
    GetFMUstate,
    SetFMUstate,
    FreeFMUstate,
    SerializedFMUstateSize,
    SerializeFMUstate,
    DeSerializeFMUstate,
    GetDirectionalDerivative,
    SetRealInputDerivatives,
    GetRealOutputDerivatives,
    DoStep,
    CancelStep,
    GetStatus,
    GetRealStatus,
    GetIntegerStatus,
    GetBooleanStatus,
    GetStringStatus,
    // Model exchange only (§3.2.2).
    SetTime,
    SetContinuousStates,
    GetContinuousStates,
    GetDerivatives,
    GetEventIndicators,
    GetNominalsOfContinuousStates,
    CompletedIntegratorStep,
    EnterEventMode,
    NewDiscreteStates,
    EnterContinuousTimeMode,
}

impl Call {
    /// What a refusal adds to "not allowed in state ...", where the state alone does not explain it.
    pub fn refusal_note(self) -> &'static str {
        match self {
            Call::CancelStep => {
                ": no asynchronous step is pending (FMI 2.0 §4.2.3 allows it only after fmi2DoStep returned \
                 fmi2Pending; fmi2DoStep here is synchronous, its work bounded, and never returns fmi2Pending)"
            }
            _ => "",
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn call_codes_round_trip() {
        for (i, &call) in Call::ALL.iter().enumerate() {
            assert_eq!(call as usize, i, "{call:?}: Call::ALL is out of declaration order");
            assert_eq!(Call::from_code(call.code()), Some(call));
        }
        assert_eq!(Call::from_code(0), None);
    }
}
