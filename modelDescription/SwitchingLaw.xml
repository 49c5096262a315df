<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="SwitchingLaw" guid="{17433a9d-ad35-56f7-9fbf-5c138769f015}" description="Switching laws of the unified system's alpha and of the controller's enable (Pan, Das &amp; Routh, §4)" version="0.1.0" generationTool="syncfmu fmu-runtime 0.1.0" variableNamingConvention="flat" numberOfEventIndicators="0">
  <ModelExchange modelIdentifier="SwitchingLaw" needsExecutionTool="false" completedIntegratorStepNotNeeded="true" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
  <CoSimulation modelIdentifier="SwitchingLaw" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
  <UnitDefinitions>
    <Unit name="Hz"/>
    <Unit name="rad/s"/>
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
    <ScalarVariable name="alpha" valueReference="0" description="The key parameter for both plants" causality="output" variability="continuous" initial="calculated">
      <Real min="0.0" max="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="enable" valueReference="1" description="The controller's enable" causality="output" variability="discrete" initial="calculated">
      <Boolean/>
    </ScalarVariable>
    <ScalarVariable name="law" valueReference="2" description="Law of alpha: 0 constant, 1 steps, 2 sine, 3 chirp, 4 uniform random, 5 square wave" causality="parameter" variability="fixed">
      <Integer start="1" min="0" max="5"/>
    </ScalarVariable>
    <ScalarVariable name="alpha0" valueReference="3" description="Constant law: the value; steps: the value before the first step" causality="parameter" variability="fixed">
      <Real start="0.0" min="0.0" max="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="step_count" valueReference="4" description="Steps: how many of the three steps apply" causality="parameter" variability="fixed">
      <Integer start="2" min="0" max="3"/>
    </ScalarVariable>
    <ScalarVariable name="step_time1" valueReference="5" description="Steps: time of step 1" causality="parameter" variability="fixed">
      <Real unit="s" start="10.0" min="0.0" max="1000000000.0"/>
    </ScalarVariable>
    <ScalarVariable name="step_level1" valueReference="6" description="Steps: value from step 1 on" causality="parameter" variability="fixed">
      <Real start="0.8" min="0.0" max="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="step_time2" valueReference="7" description="Steps: time of step 2" causality="parameter" variability="fixed">
      <Real unit="s" start="20.0" min="0.0" max="1000000000.0"/>
    </ScalarVariable>
    <ScalarVariable name="step_level2" valueReference="8" description="Steps: value from step 2 on" causality="parameter" variability="fixed">
      <Real start="1.0" min="0.0" max="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="step_time3" valueReference="9" description="Steps: time of step 3" causality="parameter" variability="fixed">
      <Real unit="s" start="30.0" min="0.0" max="1000000000.0"/>
    </ScalarVariable>
    <ScalarVariable name="step_level3" valueReference="10" description="Steps: value from step 3 on" causality="parameter" variability="fixed">
      <Real start="0.0" min="0.0" max="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="sine_omega" valueReference="11" description="Sine: angular frequency" causality="parameter" variability="fixed">
      <Real unit="rad/s" start="1.0" min="0.0" max="1000000.0"/>
    </ScalarVariable>
    <ScalarVariable name="amplitude" valueReference="12" description="Sine and chirp: amplitude" causality="parameter" variability="fixed">
      <Real start="0.5" min="-1.0" max="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="bias" valueReference="13" description="Sine and chirp: bias" causality="parameter" variability="fixed">
      <Real start="0.5" min="0.0" max="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="chirp_f0" valueReference="14" description="Chirp: start frequency" causality="parameter" variability="fixed">
      <Real unit="Hz" start="0.1" min="0.0" max="1000000.0"/>
    </ScalarVariable>
    <ScalarVariable name="chirp_f1" valueReference="15" description="Chirp: frequency reached at chirp_duration" causality="parameter" variability="fixed">
      <Real unit="Hz" start="1.0" min="0.0" max="1000000.0"/>
    </ScalarVariable>
    <ScalarVariable name="chirp_duration" valueReference="16" description="Chirp: duration of the sweep (the frequency stays at chirp_f1 after it)" causality="parameter" variability="fixed">
      <Real unit="s" start="30.0" min="1e-9" max="1000000000.0"/>
    </ScalarVariable>
    <ScalarVariable name="seed" valueReference="17" description="Random: seed of SplitMix64; sample k takes draw k" causality="parameter" variability="fixed">
      <Integer start="1" min="0" max="2147483647"/>
    </ScalarVariable>
    <ScalarVariable name="random_low" valueReference="18" description="Random: lower bound" causality="parameter" variability="fixed">
      <Real start="0.0" min="0.0" max="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="random_high" valueReference="19" description="Random: upper bound" causality="parameter" variability="fixed">
      <Real start="1.0" min="0.0" max="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="square_period" valueReference="20" description="Square wave: period" causality="parameter" variability="fixed">
      <Real unit="s" start="20.0" min="1e-9" max="1000000000.0"/>
    </ScalarVariable>
    <ScalarVariable name="square_delay" valueReference="21" description="Square wave: delay (low before it)" causality="parameter" variability="fixed">
      <Real unit="s" start="5.0" min="0.0" max="1000000000.0"/>
    </ScalarVariable>
    <ScalarVariable name="square_duty" valueReference="22" description="Square wave: fraction of the period at high" causality="parameter" variability="fixed">
      <Real start="0.5" min="0.0" max="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="square_low" valueReference="23" description="Square wave: low value" causality="parameter" variability="fixed">
      <Real start="0.0" min="0.0" max="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="square_high" valueReference="24" description="Square wave: high value" causality="parameter" variability="fixed">
      <Real start="1.0" min="0.0" max="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="sample_period" valueReference="25" description="Sample and hold of alpha with this period (0: no sampling; the random law needs it)" causality="parameter" variability="fixed">
      <Real unit="s" start="0.0" min="0.0" max="1000000000.0"/>
    </ScalarVariable>
    <ScalarVariable name="enable_law" valueReference="26" description="Law of enable: 0 constant, 1 square wave" causality="parameter" variability="fixed">
      <Integer start="0" min="0" max="1"/>
    </ScalarVariable>
    <ScalarVariable name="enable_constant" valueReference="27" description="Constant enable" causality="parameter" variability="fixed">
      <Boolean start="true"/>
    </ScalarVariable>
    <ScalarVariable name="enable_period" valueReference="28" description="Enable square wave: period" causality="parameter" variability="fixed">
      <Real unit="s" start="10.0" min="1e-9" max="1000000000.0"/>
    </ScalarVariable>
    <ScalarVariable name="enable_delay" valueReference="29" description="Enable square wave: delay (off before it)" causality="parameter" variability="fixed">
      <Real unit="s" start="5.0" min="0.0" max="1000000000.0"/>
    </ScalarVariable>
    <ScalarVariable name="enable_duty" valueReference="30" description="Enable square wave: fraction of the period on" causality="parameter" variability="fixed">
      <Real start="0.5" min="0.0" max="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="event_time" valueReference="31" description="The instant of the last event, at which the piecewise-constant laws were evaluated" causality="local" variability="discrete" initial="calculated">
      <Real unit="s"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="1" dependencies=""/>
      <Unknown index="2" dependencies=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="1" dependencies="3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26"/>
      <Unknown index="2" dependencies="27 28 29 30 31"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
