<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="SyncController" guid="{cac6f3f3-86b8-5c55-b707-fe6738ac0645}" description="Nonlinear state-feedback synchronization of two unified chaotic systems (Pan, Das &amp; Routh)" version="0.1.0" generationTool="syncfmu fmu-runtime 0.1.0" variableNamingConvention="flat" numberOfEventIndicators="0">
  <ModelExchange modelIdentifier="SyncController" needsExecutionTool="false" completedIntegratorStepNotNeeded="true" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="true"/>
  <CoSimulation modelIdentifier="SyncController" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="6" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="true"/>
  <UnitDefinitions>
    <Unit name="1"/>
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
    <ScalarVariable name="xm" valueReference="0" description="Master state x" causality="input" variability="continuous">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="ym" valueReference="1" description="Master state y" causality="input" variability="continuous">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="zm" valueReference="2" description="Master state z" causality="input" variability="continuous">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="xs" valueReference="3" description="Slave state x" causality="input" variability="continuous">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="ys" valueReference="4" description="Slave state y" causality="input" variability="continuous">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="zs" valueReference="5" description="Slave state z" causality="input" variability="continuous">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="enable" valueReference="6" description="Controller on; false gives u = 0" causality="input" variability="discrete">
      <Boolean start="true"/>
    </ScalarVariable>
    <ScalarVariable name="k1" valueReference="7" description="Gain on e1 (K = [k1, k2, k3], distributed by B = [1, 1, 1])" causality="parameter" variability="tunable">
      <Real start="-8.365151356222949"/>
    </ScalarVariable>
    <ScalarVariable name="k2" valueReference="8" description="Gain on e2" causality="parameter" variability="tunable">
      <Real start="-40.003831855749276"/>
    </ScalarVariable>
    <ScalarVariable name="k3" valueReference="9" description="Gain on e3" causality="parameter" variability="tunable">
      <Real start="-0.27669290175274625"/>
    </ScalarVariable>
    <ScalarVariable name="u1" valueReference="10" description="Control for dx/dt of the slave" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="u2" valueReference="11" description="Control for dy/dt of the slave" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="u3" valueReference="12" description="Control for dz/dt of the slave" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="e1" valueReference="13" description="Error xs - xm" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="e2" valueReference="14" description="Error ys - ym" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="e3" valueReference="15" description="Error zs - zm" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="e_norm" valueReference="16" description="Euclidean norm of the error" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="alpha" valueReference="17" description="The plants' alpha (the switching law's): u's output derivatives follow the closed loop at this alpha, held over the step; u itself does not depend on it" causality="input" variability="continuous">
      <Real unit="1" start="0.0" min="0.0" max="1.0"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="11" dependencies="1 2 3 4 5 6 7 18"/>
      <Unknown index="12" dependencies="1 2 3 4 5 6 7 18"/>
      <Unknown index="13" dependencies="1 2 3 4 5 6 7 18"/>
      <Unknown index="14" dependencies="1 4"/>
      <Unknown index="15" dependencies="2 5"/>
      <Unknown index="16" dependencies="3 6"/>
      <Unknown index="17" dependencies="1 2 3 4 5 6"/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="11" dependencies="1 2 3 4 5 6 7 8 9 10 18"/>
      <Unknown index="12" dependencies="1 2 3 4 5 6 7 8 9 10 18"/>
      <Unknown index="13" dependencies="1 2 3 4 5 6 7 8 9 10 18"/>
      <Unknown index="14" dependencies="1 4"/>
      <Unknown index="15" dependencies="2 5"/>
      <Unknown index="16" dependencies="3 6"/>
      <Unknown index="17" dependencies="1 2 3 4 5 6"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
