<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="Puma560" instantiationToken="{111b3f0e-3e57-9598-0515-408a2e968a6b}" description="3-DOF PUMA560 arm with friction, disturbance and actuator faults (Van, Ge, Ren, section V)" author="puma560-ftc-fmu contributors" version="0.1.0" copyright="Copyright the puma560-ftc-fmu contributors" license="MIT OR Apache-2.0" generationTool="fmi3-export 0.1.0" variableNamingConvention="structured">
  <ModelExchange modelIdentifier="Puma560" needsExecutionTool="false" canBeInstantiatedOnlyOncePerProcess="false" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="false" providesAdjointDerivatives="false" providesPerElementDependencies="false" needsCompletedIntegratorStep="false" providesEvaluateDiscreteStates="false"/>
  <CoSimulation modelIdentifier="Puma560" needsExecutionTool="false" canBeInstantiatedOnlyOncePerProcess="false" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="false" providesAdjointDerivatives="false" providesPerElementDependencies="false" canHandleVariableCommunicationStepSize="true" maxOutputDerivativeOrder="0" providesIntermediateUpdate="false" mightReturnEarlyFromDoStep="false" canReturnEarlyAfterIntermediateUpdate="false" hasEventMode="false" providesEvaluateDiscreteStates="false"/>
  <UnitDefinitions>
    <Unit name="rad">
      <BaseUnit rad="1"/>
      <DisplayUnit name="deg" factor="57.29577951308232"/>
    </Unit>
    <Unit name="rad/s">
      <BaseUnit s="-1" rad="1"/>
      <DisplayUnit name="deg/s" factor="57.29577951308232"/>
    </Unit>
    <Unit name="rad/s2">
      <BaseUnit s="-2" rad="1"/>
      <DisplayUnit name="deg/s2" factor="57.29577951308232"/>
    </Unit>
    <Unit name="N.m">
      <BaseUnit kg="1" m="2" s="-2"/>
    </Unit>
    <Unit name="s">
      <BaseUnit s="1"/>
    </Unit>
    <Unit name="1/s">
      <BaseUnit s="-1"/>
    </Unit>
  </UnitDefinitions>
  <TypeDefinitions>
    <Float64Type name="s" unit="s"/>
    <Float64Type name="N.m" unit="N.m"/>
    <Float64Type name="rad (deg)" unit="rad" displayUnit="deg"/>
    <Float64Type name="rad/s (deg/s)" unit="rad/s" displayUnit="deg/s"/>
    <Float64Type name="rad/s2" unit="rad/s2"/>
    <Float64Type name="1/s" unit="1/s"/>
    <Float64Type name="rad" unit="rad"/>
    <EnumerationType name="FaultScenario" description="actuator fault scenario">
      <Item name="none" value="1" description="no actuator fault"/>
      <Item name="paper1" value="2" description="fault 1 of the paper: a 12 N.m bias on actuator 1 from t = 10 s"/>
      <Item name="paper2" value="3" description="fault 2 of the paper as printed: 20 q1^2 + 15 q2^2 + 25 cos q1 on actuator 2 from t = 10 s, +0.75 tau0_3 on actuator 3 from t = 20 s"/>
      <Item name="custom" value="4" description="the per-actuator faults fault[i].kind/time/value/rate"/>
      <Item name="paper2Loss" value="5" description="fault 2 of the paper read as the 75 % loss the text describes: actuator 3 gets -0.75 tau0_3 from t = 20 s"/>
    </EnumerationType>
    <EnumerationType name="FaultKind" description="kind of a custom actuator fault">
      <Item name="none" value="1" description="healthy actuator"/>
      <Item name="bias" value="2" description="additive fault: delta tau = value (N.m)"/>
      <Item name="gain" value="3" description="multiplicative fault: delta tau = value * tau0 (-0.75 is a 75 % loss)"/>
    </EnumerationType>
  </TypeDefinitions>
  <LogCategories>
    <Category name="logStatusWarning" description="Messages of calls that return fmi3Warning"/>
    <Category name="logStatusDiscard" description="Messages of calls that return fmi3Discard"/>
    <Category name="logStatusError" description="Messages of calls that return fmi3Error"/>
    <Category name="logStatusFatal" description="Messages of calls that return fmi3Fatal"/>
    <Category name="logCalls" description="Every FMI function call, by name (verbose)"/>
    <Category name="logEvents" description="Model events: detected faults, initialization summaries"/>
  </LogCategories>
  <DefaultExperiment startTime="0.0" stopTime="30.0" stepSize="0.001"/>
  <ModelVariables>
    <Float64 name="time" valueReference="0" causality="independent" variability="continuous" declaredType="s" description="simulation time"/>
    <Float64 name="tau" valueReference="1" description="element i: commanded torque tau0 of actuator i" causality="input" variability="continuous" declaredType="N.m" start="0.0 0.0 0.0">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="q" valueReference="2" description="element i: angle of joint i (quantized to encoder_resolution when it is &gt; 0)" causality="output" variability="continuous" initial="calculated" declaredType="rad (deg)">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="qd" valueReference="3" description="element i: velocity of joint i" causality="output" variability="continuous" initial="calculated" declaredType="rad/s (deg/s)" derivative="2">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="qdd" valueReference="4" description="element i: acceleration of joint i at the current time, state and torque input" causality="output" variability="continuous" initial="calculated" declaredType="rad/s2" derivative="3">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="tau_actual" valueReference="5" description="element i: torque actuator i delivers: tau0 + gamma(t) delta tau (faults included)" causality="output" variability="continuous" initial="calculated" declaredType="N.m">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="q0" valueReference="6" description="element i: initial angle of joint i" causality="parameter" variability="fixed" initial="exact" declaredType="rad (deg)" start="0.0 0.0 0.0">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="qd0" valueReference="7" description="element i: initial velocity of joint i" causality="parameter" variability="fixed" initial="exact" declaredType="rad/s (deg/s)" start="0.0 0.0 0.0">
      <Dimension start="3"/>
    </Float64>
    <Boolean name="uncertainty" valueReference="8" description="friction F (49) and disturbance tau_d (50) of the paper act on the arm" causality="parameter" variability="fixed" initial="exact" start="true"/>
    <Enumeration name="fault_scenario" valueReference="9" description="actuator fault scenario: none, paper1, paper2, custom (fault[i].*), paper2Loss" causality="parameter" variability="fixed" initial="exact" declaredType="FaultScenario" start="1"/>
    <Enumeration name="fault.kind" valueReference="10" description="element i: kind of the fault of actuator i when fault_scenario = custom (tunable: a master injects a fault during a run)" causality="parameter" variability="tunable" initial="exact" declaredType="FaultKind" start="1 1 1">
      <Dimension start="3"/>
    </Enumeration>
    <Float64 name="fault.time" valueReference="11" description="element i: occurrence time Tf of the fault of actuator i" causality="parameter" variability="tunable" initial="exact" declaredType="s" start="10.0 10.0 10.0">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="fault.value" valueReference="12" description="[1] bias (N.m) or gain (1) of the fault of actuator 1; [2] bias (N.m) or gain (1) of the fault of actuator 2; [3] bias (N.m) or gain (1) of the fault of actuator 3" causality="parameter" variability="tunable" initial="exact" start="0.0 0.0 0.0">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="fault.rate" valueReference="13" description="[1] rate psi of the profile 1 - exp(-psi (t - Tf)) of the fault of actuator 1; large is abrupt, small incipient; [2] rate psi of the profile 1 - exp(-psi (t - Tf)) of the fault of actuator 2; large is abrupt, small incipient; [3] rate psi of the profile 1 - exp(-psi (t - Tf)) of the fault of actuator 3; large is abrupt, small incipient" causality="parameter" variability="tunable" initial="exact" declaredType="1/s" min="0.0" start="1000000000.0 1000000000.0 1000000000.0">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="encoder_resolution" valueReference="14" description="quantization step of the angle outputs q (0: ideal encoder)" causality="parameter" variability="fixed" initial="exact" declaredType="rad" min="0.0" start="0.0"/>
    <Float64 name="max_step" valueReference="15" description="largest internal RK4 step; a communication step is split into equal substeps no larger than this" causality="parameter" variability="fixed" initial="exact" declaredType="s" min="0.0" start="0.001"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="2" dependencies="2 3" dependenciesKind="dependent dependent"/>
    <Output valueReference="3" dependencies="2 3" dependenciesKind="dependent dependent"/>
    <Output valueReference="4" dependencies="1 2 3" dependenciesKind="dependent dependent dependent"/>
    <Output valueReference="5" dependencies="1 2 3" dependenciesKind="dependent dependent dependent"/>
    <ContinuousStateDerivative valueReference="3" dependencies="2 3" dependenciesKind="dependent dependent"/>
    <ContinuousStateDerivative valueReference="4" dependencies="1 2 3" dependenciesKind="dependent dependent dependent"/>
    <InitialUnknown valueReference="2" dependencies="6 14" dependenciesKind="dependent dependent"/>
    <InitialUnknown valueReference="3" dependencies="7" dependenciesKind="dependent"/>
    <InitialUnknown valueReference="4" dependencies="1 6 7 8 9 10 11 12 13" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
    <InitialUnknown valueReference="5" dependencies="1 6 9 10 11 12 13" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent"/>
  </ModelStructure>
</fmiModelDescription>
