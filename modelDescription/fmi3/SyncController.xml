<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="SyncController" instantiationToken="{bc0e3ce0-3c5e-5a74-95aa-5520de683cf7}" description="Nonlinear state-feedback synchronization of two unified chaotic systems (Pan, Das &amp; Routh)" version="0.1.0" generationTool="syncfmu fmu-runtime 0.1.0" variableNamingConvention="flat">
  <ModelExchange modelIdentifier="SyncController" needsExecutionTool="false" canBeInstantiatedOnlyOncePerProcess="false" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="true" providesAdjointDerivatives="false" providesPerElementDependencies="false" needsCompletedIntegratorStep="false" providesEvaluateDiscreteStates="false"/>
  <CoSimulation modelIdentifier="SyncController" needsExecutionTool="false" canBeInstantiatedOnlyOncePerProcess="false" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="true" providesAdjointDerivatives="false" providesPerElementDependencies="false" canHandleVariableCommunicationStepSize="true" maxOutputDerivativeOrder="6" providesIntermediateUpdate="false" mightReturnEarlyFromDoStep="false" hasEventMode="false" providesEvaluateDiscreteStates="false"/>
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
    <Float64 name="xm" valueReference="0" description="Master state x" causality="input" variability="continuous" start="0.0"/>
    <Float64 name="ym" valueReference="1" description="Master state y" causality="input" variability="continuous" start="0.0"/>
    <Float64 name="zm" valueReference="2" description="Master state z" causality="input" variability="continuous" start="0.0"/>
    <Float64 name="xs" valueReference="3" description="Slave state x" causality="input" variability="continuous" start="0.0"/>
    <Float64 name="ys" valueReference="4" description="Slave state y" causality="input" variability="continuous" start="0.0"/>
    <Float64 name="zs" valueReference="5" description="Slave state z" causality="input" variability="continuous" start="0.0"/>
    <Boolean name="enable" valueReference="6" description="Controller on; false gives u = 0" causality="input" variability="discrete" start="true"/>
    <Float64 name="k1" valueReference="7" description="Gain on e1 (K = [k1, k2, k3], distributed by B = [1, 1, 1])" causality="parameter" variability="tunable" start="-8.365151356222949"/>
    <Float64 name="k2" valueReference="8" description="Gain on e2" causality="parameter" variability="tunable" start="-40.003831855749276"/>
    <Float64 name="k3" valueReference="9" description="Gain on e3" causality="parameter" variability="tunable" start="-0.27669290175274625"/>
    <Float64 name="u1" valueReference="10" description="Control for dx/dt of the slave" causality="output" variability="continuous" initial="calculated"/>
    <Float64 name="u2" valueReference="11" description="Control for dy/dt of the slave" causality="output" variability="continuous" initial="calculated"/>
    <Float64 name="u3" valueReference="12" description="Control for dz/dt of the slave" causality="output" variability="continuous" initial="calculated"/>
    <Float64 name="e1" valueReference="13" description="Error xs - xm" causality="output" variability="continuous" initial="calculated"/>
    <Float64 name="e2" valueReference="14" description="Error ys - ym" causality="output" variability="continuous" initial="calculated"/>
    <Float64 name="e3" valueReference="15" description="Error zs - zm" causality="output" variability="continuous" initial="calculated"/>
    <Float64 name="e_norm" valueReference="16" description="Euclidean norm of the error" causality="output" variability="continuous" initial="calculated"/>
    <Float64 name="alpha" valueReference="17" description="The plants' alpha (the switching law's): u's output derivatives follow the closed loop at this alpha, held over the step; u itself does not depend on it" causality="input" variability="continuous" declaredType="Float64 in 1" min="0.0" max="1.0" start="0.0"/>
    <Float64 name="time" valueReference="18" description="Simulation time" causality="independent" variability="continuous" declaredType="Float64 in s"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="10" dependencies="0 1 2 3 4 5 6 17"/>
    <Output valueReference="11" dependencies="0 1 2 3 4 5 6 17"/>
    <Output valueReference="12" dependencies="0 1 2 3 4 5 6 17"/>
    <Output valueReference="13" dependencies="0 3"/>
    <Output valueReference="14" dependencies="1 4"/>
    <Output valueReference="15" dependencies="2 5"/>
    <Output valueReference="16" dependencies="0 1 2 3 4 5"/>
    <InitialUnknown valueReference="10" dependencies="0 1 2 3 4 5 6 7 8 9 17"/>
    <InitialUnknown valueReference="11" dependencies="0 1 2 3 4 5 6 7 8 9 17"/>
    <InitialUnknown valueReference="12" dependencies="0 1 2 3 4 5 6 7 8 9 17"/>
    <InitialUnknown valueReference="13" dependencies="0 3"/>
    <InitialUnknown valueReference="14" dependencies="1 4"/>
    <InitialUnknown valueReference="15" dependencies="2 5"/>
    <InitialUnknown valueReference="16" dependencies="0 1 2 3 4 5"/>
  </ModelStructure>
</fmiModelDescription>
