<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="SwitchingLaw" instantiationToken="{2da82d7e-e1a2-5fd3-9085-93ed627516c5}" description="Switching laws of the unified system's alpha and of the controller's enable (Pan, Das &amp; Routh, §4)" version="0.1.0" generationTool="syncfmu fmu-runtime 0.1.0" variableNamingConvention="flat">
  <ModelExchange modelIdentifier="SwitchingLaw" needsExecutionTool="false" canBeInstantiatedOnlyOncePerProcess="false" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="false" providesAdjointDerivatives="false" providesPerElementDependencies="false" needsCompletedIntegratorStep="false" providesEvaluateDiscreteStates="false"/>
  <CoSimulation modelIdentifier="SwitchingLaw" needsExecutionTool="false" canBeInstantiatedOnlyOncePerProcess="false" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="false" providesAdjointDerivatives="false" providesPerElementDependencies="false" canHandleVariableCommunicationStepSize="true" maxOutputDerivativeOrder="0" providesIntermediateUpdate="false" mightReturnEarlyFromDoStep="false" hasEventMode="false" providesEvaluateDiscreteStates="false"/>
  <UnitDefinitions>
    <Unit name="Hz"/>
    <Unit name="rad/s"/>
    <Unit name="s">
      <BaseUnit s="1"/>
    </Unit>
  </UnitDefinitions>
  <TypeDefinitions>
    <Float64Type name="Float64 in Hz" unit="Hz"/>
    <Float64Type name="Float64 in rad/s" unit="rad/s"/>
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
    <Float64 name="alpha" valueReference="0" description="The key parameter for both plants" causality="output" variability="continuous" initial="calculated" min="0.0" max="1.0"/>
    <Boolean name="enable" valueReference="1" description="The controller's enable" causality="output" variability="discrete" initial="calculated"/>
    <Int32 name="law" valueReference="2" description="Law of alpha: 0 constant, 1 steps, 2 sine, 3 chirp, 4 uniform random, 5 square wave" causality="parameter" variability="fixed" min="0" max="5" start="1"/>
    <Float64 name="alpha0" valueReference="3" description="Constant law: the value; steps: the value before the first step" causality="parameter" variability="fixed" min="0.0" max="1.0" start="0.0"/>
    <Int32 name="step_count" valueReference="4" description="Steps: how many of the three steps apply" causality="parameter" variability="fixed" min="0" max="3" start="2"/>
    <Float64 name="step_time1" valueReference="5" description="Steps: time of step 1" causality="parameter" variability="fixed" declaredType="Float64 in s" min="0.0" max="1000000000.0" start="10.0"/>
    <Float64 name="step_level1" valueReference="6" description="Steps: value from step 1 on" causality="parameter" variability="fixed" min="0.0" max="1.0" start="0.8"/>
    <Float64 name="step_time2" valueReference="7" description="Steps: time of step 2" causality="parameter" variability="fixed" declaredType="Float64 in s" min="0.0" max="1000000000.0" start="20.0"/>
    <Float64 name="step_level2" valueReference="8" description="Steps: value from step 2 on" causality="parameter" variability="fixed" min="0.0" max="1.0" start="1.0"/>
    <Float64 name="step_time3" valueReference="9" description="Steps: time of step 3" causality="parameter" variability="fixed" declaredType="Float64 in s" min="0.0" max="1000000000.0" start="30.0"/>
    <Float64 name="step_level3" valueReference="10" description="Steps: value from step 3 on" causality="parameter" variability="fixed" min="0.0" max="1.0" start="0.0"/>
    <Float64 name="sine_omega" valueReference="11" description="Sine: angular frequency" causality="parameter" variability="fixed" declaredType="Float64 in rad/s" min="0.0" max="1000000.0" start="1.0"/>
    <Float64 name="amplitude" valueReference="12" description="Sine and chirp: amplitude" causality="parameter" variability="fixed" min="-1.0" max="1.0" start="0.5"/>
    <Float64 name="bias" valueReference="13" description="Sine and chirp: bias" causality="parameter" variability="fixed" min="0.0" max="1.0" start="0.5"/>
    <Float64 name="chirp_f0" valueReference="14" description="Chirp: start frequency" causality="parameter" variability="fixed" declaredType="Float64 in Hz" min="0.0" max="1000000.0" start="0.1"/>
    <Float64 name="chirp_f1" valueReference="15" description="Chirp: frequency reached at chirp_duration" causality="parameter" variability="fixed" declaredType="Float64 in Hz" min="0.0" max="1000000.0" start="1.0"/>
    <Float64 name="chirp_duration" valueReference="16" description="Chirp: duration of the sweep (the frequency stays at chirp_f1 after it)" causality="parameter" variability="fixed" declaredType="Float64 in s" min="1e-9" max="1000000000.0" start="30.0"/>
    <Int32 name="seed" valueReference="17" description="Random: seed of SplitMix64; sample k takes draw k" causality="parameter" variability="fixed" min="0" max="2147483647" start="1"/>
    <Float64 name="random_low" valueReference="18" description="Random: lower bound" causality="parameter" variability="fixed" min="0.0" max="1.0" start="0.0"/>
    <Float64 name="random_high" valueReference="19" description="Random: upper bound" causality="parameter" variability="fixed" min="0.0" max="1.0" start="1.0"/>
    <Float64 name="square_period" valueReference="20" description="Square wave: period" causality="parameter" variability="fixed" declaredType="Float64 in s" min="1e-9" max="1000000000.0" start="20.0"/>
    <Float64 name="square_delay" valueReference="21" description="Square wave: delay (low before it)" causality="parameter" variability="fixed" declaredType="Float64 in s" min="0.0" max="1000000000.0" start="5.0"/>
    <Float64 name="square_duty" valueReference="22" description="Square wave: fraction of the period at high" causality="parameter" variability="fixed" min="0.0" max="1.0" start="0.5"/>
    <Float64 name="square_low" valueReference="23" description="Square wave: low value" causality="parameter" variability="fixed" min="0.0" max="1.0" start="0.0"/>
    <Float64 name="square_high" valueReference="24" description="Square wave: high value" causality="parameter" variability="fixed" min="0.0" max="1.0" start="1.0"/>
    <Float64 name="sample_period" valueReference="25" description="Sample and hold of alpha with this period (0: no sampling; the random law needs it)" causality="parameter" variability="fixed" declaredType="Float64 in s" min="0.0" max="1000000000.0" start="0.0"/>
    <Int32 name="enable_law" valueReference="26" description="Law of enable: 0 constant, 1 square wave" causality="parameter" variability="fixed" min="0" max="1" start="0"/>
    <Boolean name="enable_constant" valueReference="27" description="Constant enable" causality="parameter" variability="fixed" start="true"/>
    <Float64 name="enable_period" valueReference="28" description="Enable square wave: period" causality="parameter" variability="fixed" declaredType="Float64 in s" min="1e-9" max="1000000000.0" start="10.0"/>
    <Float64 name="enable_delay" valueReference="29" description="Enable square wave: delay (off before it)" causality="parameter" variability="fixed" declaredType="Float64 in s" min="0.0" max="1000000000.0" start="5.0"/>
    <Float64 name="enable_duty" valueReference="30" description="Enable square wave: fraction of the period on" causality="parameter" variability="fixed" min="0.0" max="1.0" start="0.5"/>
    <Float64 name="event_time" valueReference="31" description="The instant of the last event, at which the piecewise-constant laws were evaluated" causality="local" variability="discrete" initial="calculated" declaredType="Float64 in s"/>
    <Float64 name="time" valueReference="32" description="Simulation time" causality="independent" variability="continuous" declaredType="Float64 in s"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="0" dependencies=""/>
    <Output valueReference="1" dependencies=""/>
    <InitialUnknown valueReference="0" dependencies="2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25"/>
    <InitialUnknown valueReference="1" dependencies="26 27 28 29 30"/>
  </ModelStructure>
</fmiModelDescription>
