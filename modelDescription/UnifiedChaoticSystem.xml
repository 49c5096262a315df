<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="UnifiedChaoticSystem" guid="{5546c52e-e284-5f15-a3cd-e4f88af276e1}" description="Unified chaotic system (Lorenz / Lü / Chen family) with additive control inputs" version="0.1.0" generationTool="syncfmu fmu-runtime 0.1.0" variableNamingConvention="flat" numberOfEventIndicators="0">
  <ModelExchange modelIdentifier="UnifiedChaoticSystem" needsExecutionTool="false" completedIntegratorStepNotNeeded="true" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="true"/>
  <CoSimulation modelIdentifier="UnifiedChaoticSystem" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="true" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="true"/>
  <UnitDefinitions>
    <Unit name="1"/>
    <Unit name="s">
      <BaseUnit s="1"/>
    </Unit>
  </UnitDefinitions>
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
    <ScalarVariable name="alpha" valueReference="0" description="Key parameter: Lorenz family below 0.8, Lü at 0.8, Chen family above" causality="input" variability="continuous">
      <Real unit="1" start="0.0" min="0.0" max="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="u1" valueReference="1" description="Control added to dx/dt" causality="input" variability="continuous">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="u2" valueReference="2" description="Control added to dy/dt" causality="input" variability="continuous">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="u3" valueReference="3" description="Control added to dz/dt" causality="input" variability="continuous">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="x0" valueReference="4" description="Initial value of x" causality="parameter" variability="fixed">
      <Real start="15.0"/>
    </ScalarVariable>
    <ScalarVariable name="y0" valueReference="5" description="Initial value of y" causality="parameter" variability="fixed">
      <Real start="20.0"/>
    </ScalarVariable>
    <ScalarVariable name="z0" valueReference="6" description="Initial value of z" causality="parameter" variability="fixed">
      <Real start="10.0"/>
    </ScalarVariable>
    <ScalarVariable name="x" valueReference="7" description="State x" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="y" valueReference="8" description="State y" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="z" valueReference="9" description="State z" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="solver" valueReference="10" description="0: error-controlled Dormand-Prince 5(4) (default); 1: classic RK4 with substeps of fixed_step" causality="parameter" variability="fixed">
      <Integer start="0" min="0" max="1"/>
    </ScalarVariable>
    <ScalarVariable name="rel_tol" valueReference="11" description="Relative tolerance of the adaptive solver" causality="parameter" variability="fixed">
      <Real start="1e-11" min="1e-14" max="0.01"/>
    </ScalarVariable>
    <ScalarVariable name="abs_tol" valueReference="12" description="Absolute tolerance of the adaptive solver" causality="parameter" variability="fixed">
      <Real start="1e-12" min="1e-16" max="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="fixed_step" valueReference="13" description="RK4 substep; the last substep of a communication step is shortened to end at t+h" causality="parameter" variability="fixed">
      <Real unit="s" start="0.001" min="1e-9" max="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="der(x)" valueReference="14" description="dx/dt (model exchange)" causality="local" variability="continuous" initial="calculated">
      <Real derivative="8"/>
    </ScalarVariable>
    <ScalarVariable name="der(y)" valueReference="15" description="dy/dt (model exchange)" causality="local" variability="continuous" initial="calculated">
      <Real derivative="9"/>
    </ScalarVariable>
    <ScalarVariable name="der(z)" valueReference="16" description="dz/dt (model exchange)" causality="local" variability="continuous" initial="calculated">
      <Real derivative="10"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="8" dependencies=""/>
      <Unknown index="9" dependencies=""/>
      <Unknown index="10" dependencies=""/>
    </Outputs>
    <Derivatives>
      <Unknown index="15" dependencies="1 2 8 9"/>
      <Unknown index="16" dependencies="1 3 8 9 10"/>
      <Unknown index="17" dependencies="1 4 8 9 10"/>
    </Derivatives>
    <InitialUnknowns>
      <Unknown index="8" dependencies="5"/>
      <Unknown index="9" dependencies="6"/>
      <Unknown index="10" dependencies="7"/>
      <Unknown index="15" dependencies="1 2 5 6"/>
      <Unknown index="16" dependencies="1 3 5 6 7"/>
      <Unknown index="17" dependencies="1 4 5 6 7"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
