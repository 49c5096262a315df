<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="UnifiedChaoticSystem" instantiationToken="{d243b36e-e4b6-546f-806b-fed912ce8fdd}" description="Unified chaotic system (Lorenz / Lü / Chen family) with additive control inputs" version="0.1.0" generationTool="syncfmu fmu-runtime 0.1.0" variableNamingConvention="flat">
  <ModelExchange modelIdentifier="UnifiedChaoticSystem" needsExecutionTool="false" canBeInstantiatedOnlyOncePerProcess="false" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="true" providesAdjointDerivatives="false" providesPerElementDependencies="false" needsCompletedIntegratorStep="false" providesEvaluateDiscreteStates="false"/>
  <CoSimulation modelIdentifier="UnifiedChaoticSystem" needsExecutionTool="false" canBeInstantiatedOnlyOncePerProcess="false" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="true" providesAdjointDerivatives="false" providesPerElementDependencies="false" canHandleVariableCommunicationStepSize="true" maxOutputDerivativeOrder="0" providesIntermediateUpdate="false" mightReturnEarlyFromDoStep="false" hasEventMode="false" providesEvaluateDiscreteStates="false"/>
  <UnitDefinitions>
    <Unit name="1"/>
    <Unit name="s">
      <BaseUnit s="1"/>
    </Unit>
  </UnitDefinitions>
  <TypeDefinitions>
    <Float64Type name="Float64 in 1" unit="1"/>
    <Float64Type name="Float64 in s" unit="s"/>
  </TypeDefinitions>
  <LogCategories>
    <Category name="logStatusWarning" description="Warnings: the computation goes on, something is not quite right"/>
    <Category name="logStatusDiscard" description="A step that could not be completed (status Discard)"/>
    <Category name="logStatusError" description="Rejected calls and values (status Error)"/>
    <Category name="logStatusFatal" description="Unrecoverable failures (status Fatal)"/>
    <Category name="logInfo" description="Settings the FMU adopts from the importer, e.g. the tolerance of the experiment"/>
    <Category name="logAll" description="Everything else: the calls and their arguments, for debugging"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="30" stepSize="0.001"/>
  <ModelVariables>
    <Float64 name="alpha" valueReference="0" description="Key parameter: Lorenz family below 0.8, Lü at 0.8, Chen family above" causality="input" variability="continuous" declaredType="Float64 in 1" min="0.0" max="1.0" start="0.0"/>
    <Float64 name="u1" valueReference="1" description="Control added to dx/dt" causality="input" variability="continuous" start="0.0"/>
    <Float64 name="u2" valueReference="2" description="Control added to dy/dt" causality="input" variability="continuous" start="0.0"/>
    <Float64 name="u3" valueReference="3" description="Control added to dz/dt" causality="input" variability="continuous" start="0.0"/>
    <Float64 name="x0" valueReference="4" description="Initial value of x" causality="parameter" variability="fixed" start="15.0"/>
    <Float64 name="y0" valueReference="5" description="Initial value of y" causality="parameter" variability="fixed" start="20.0"/>
    <Float64 name="z0" valueReference="6" description="Initial value of z" causality="parameter" variability="fixed" start="10.0"/>
    <Float64 name="x" valueReference="7" description="State x" causality="output" variability="continuous" initial="calculated"/>
    <Float64 name="y" valueReference="8" description="State y" causality="output" variability="continuous" initial="calculated"/>
    <Float64 name="z" valueReference="9" description="State z" causality="output" variability="continuous" initial="calculated"/>
    <Int32 name="solver" valueReference="10" description="0: error-controlled Dormand-Prince 5(4) (default); 1: classic RK4 with substeps of fixed_step" causality="parameter" variability="fixed" min="0" max="1" start="0"/>
    <Float64 name="rel_tol" valueReference="11" description="Relative tolerance of the adaptive solver" causality="parameter" variability="fixed" min="1e-14" max="0.01" start="1e-11"/>
    <Float64 name="abs_tol" valueReference="12" description="Absolute tolerance of the adaptive solver" causality="parameter" variability="fixed" min="1e-16" max="1.0" start="1e-12"/>
    <Float64 name="fixed_step" valueReference="13" description="RK4 substep; the last substep of a communication step is shortened to end at t+h" causality="parameter" variability="fixed" declaredType="Float64 in s" min="1e-9" max="1.0" start="0.001"/>
    <Float64 name="der(x)" valueReference="14" description="dx/dt (model exchange)" causality="local" variability="continuous" initial="calculated" derivative="7"/>
    <Float64 name="der(y)" valueReference="15" description="dy/dt (model exchange)" causality="local" variability="continuous" initial="calculated" derivative="8"/>
    <Float64 name="der(z)" valueReference="16" description="dz/dt (model exchange)" causality="local" variability="continuous" initial="calculated" derivative="9"/>
    <Float64 name="time" valueReference="17" description="Simulation time" causality="independent" variability="continuous" declaredType="Float64 in s"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="7" dependencies=""/>
    <Output valueReference="8" dependencies=""/>
    <Output valueReference="9" dependencies=""/>
    <ContinuousStateDerivative valueReference="14" dependencies="0 1 7 8"/>
    <ContinuousStateDerivative valueReference="15" dependencies="0 2 7 8 9"/>
    <ContinuousStateDerivative valueReference="16" dependencies="0 3 7 8 9"/>
    <InitialUnknown valueReference="7" dependencies="4"/>
    <InitialUnknown valueReference="8" dependencies="5"/>
    <InitialUnknown valueReference="9" dependencies="6"/>
    <InitialUnknown valueReference="14" dependencies="0 1 4 5"/>
    <InitialUnknown valueReference="15" dependencies="0 2 4 5 6"/>
    <InitialUnknown valueReference="16" dependencies="0 3 4 5 6"/>
  </ModelStructure>
</fmiModelDescription>
