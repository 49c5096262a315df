//! Every FMI 3.0 function that takes an instance, as one enum: its code while it runs, its name in log
//! messages, and what a refusal adds where the state alone does not explain it. Which state allows which
//! call is the state tables' (state_machine/).

use crate::ffi::calls::calls;

calls! {
    "fmi3";
    SetDebugLogging,
    FreeInstance,
    EnterInitializationMode,
    ExitInitializationMode,
    EnterEventMode,
    Terminate,
    Reset,
    GetFloat32,
    GetFloat64,
    GetInt8,
    GetUInt8,
    GetInt16,
    GetUInt16,
    GetInt32,
    GetUInt32,
    GetInt64,
    GetUInt64,
    GetBoolean,
    GetString,
    GetBinary,
    GetClock,
    SetFloat32,
    SetFloat64,
    SetInt8,
    SetUInt8,
    SetInt16,
    SetUInt16,
    SetInt32,
    SetUInt32,
    SetInt64,
    SetUInt64,
    SetBoolean,
    SetString,
    SetBinary,
    SetClock,
    GetNumberOfVariableDependencies,
    GetVariableDependencies,
    GetFMUState,
    SetFMUState,
    FreeFMUState,
    SerializedFMUStateSize,
    SerializeFMUState,
    DeserializeFMUState,
    GetDirectionalDerivative,
    GetAdjointDerivative,
    EnterConfigurationMode,
    ExitConfigurationMode,
    GetIntervalDecimal,
    GetIntervalFraction,
    GetShiftDecimal,
    GetShiftFraction,
    SetIntervalDecimal,
    SetIntervalFraction,
    SetShiftDecimal,
    SetShiftFraction,
    EvaluateDiscreteStates,
    UpdateDiscreteStates,
    // Model exchange only (§3.2).
    EnterContinuousTimeMode,
    CompletedIntegratorStep,
    SetTime,
    SetContinuousStates,
    GetContinuousStateDerivatives,
    GetEventIndicators,
    GetContinuousStates,
    GetNominalsOfContinuousStates,
    GetNumberOfEventIndicators,
    GetNumberOfContinuousStates,
    // Co-simulation only (§4.2).
    EnterStepMode,
    GetOutputDerivatives,
    DoStep,
    // Scheduled execution only (§5.2), which this FMU does not offer.
    ActivateModelPartition,
}

impl Call {
    /// What a refusal adds to "not allowed in state ...", where the state alone does not explain it: the
    /// capability the description declares absent.
    pub fn refusal_note(self) -> &'static str {
        use Call::*;
        match self {
            EnterEventMode => {
                ": in co-simulation this FMU has no Event Mode (hasEventMode = false; fmi3InstantiateCoSimulation \
                 refuses eventModeUsed = true)"
            }
            EnterStepMode | UpdateDiscreteStates => {
                ": in co-simulation this FMU has no Event Mode (hasEventMode = false): fmi3ExitInitializationMode \
                 enters Step Mode"
            }
            GetClock | SetClock | GetIntervalDecimal | GetIntervalFraction | GetShiftDecimal | GetShiftFraction
            | SetIntervalDecimal | SetIntervalFraction | SetShiftDecimal | SetShiftFraction => {
                ": this FMU has no clocks"
            }
            EvaluateDiscreteStates => ": this FMU has no clocks (providesEvaluateDiscreteStates = false)",
            EnterConfigurationMode | ExitConfigurationMode => ": this FMU has no structural parameters",
            ActivateModelPartition => ": this FMU offers no Scheduled Execution",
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
        assert_eq!(Call::DeserializeFMUState.name(), "fmi3DeserializeFMUState");
    }
}
