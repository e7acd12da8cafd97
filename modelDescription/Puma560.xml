<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="Puma560" guid="{5db25fec-ad30-cea3-ee7c-2f51ca216cf7}" description="3-DOF PUMA560 arm with friction, disturbance and actuator faults (Van, Ge, Ren, section V)" author="puma560-ftc-fmu contributors" version="0.1.0" copyright="Copyright the puma560-ftc-fmu contributors" license="MIT OR Apache-2.0" generationTool="fmi2-export 0.1.0" variableNamingConvention="structured" numberOfEventIndicators="0">
  <ModelExchange modelIdentifier="Puma560" needsExecutionTool="false" completedIntegratorStepNotNeeded="true" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
  <CoSimulation modelIdentifier="Puma560" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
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
    <SimpleType name="FaultScenario" description="actuator fault scenario">
      <Enumeration>
        <Item name="none" value="1" description="no actuator fault"/>
        <Item name="paper1" value="2" description="fault 1 of the paper: a 12 N.m bias on actuator 1 from t = 10 s"/>
        <Item name="paper2" value="3" description="fault 2 of the paper as printed: 20 q1^2 + 15 q2^2 + 25 cos q1 on actuator 2 from t = 10 s, +0.75 tau0_3 on actuator 3 from t = 20 s"/>
        <Item name="custom" value="4" description="the per-actuator faults fault[i].kind/time/value/rate"/>
        <Item name="paper2Loss" value="5" description="fault 2 of the paper read as the 75 % loss the text describes: actuator 3 gets -0.75 tau0_3 from t = 20 s"/>
      </Enumeration>
    </SimpleType>
    <SimpleType name="FaultKind" description="kind of a custom actuator fault">
      <Enumeration>
        <Item name="none" value="1" description="healthy actuator"/>
        <Item name="bias" value="2" description="additive fault: delta tau = value (N.m)"/>
        <Item name="gain" value="3" description="multiplicative fault: delta tau = value * tau0 (-0.75 is a 75 % loss)"/>
      </Enumeration>
    </SimpleType>
  </TypeDefinitions>
  <LogCategories>
    <Category name="logStatusWarning" description="Messages of calls that return fmi2Warning"/>
    <Category name="logStatusDiscard" description="Messages of calls that return fmi2Discard"/>
    <Category name="logStatusError" description="Messages of calls that return fmi2Error"/>
    <Category name="logStatusFatal" description="Messages of calls that return fmi2Fatal"/>
    <Category name="logCalls" description="Every FMI function call, by name (verbose)"/>
    <Category name="logEvents" description="Model events: detected faults, initialization summaries"/>
  </LogCategories>
  <DefaultExperiment startTime="0.0" stopTime="30.0" stepSize="0.001"/>
  <ModelVariables>
    <!-- index 1 -->
    <ScalarVariable name="tau[1]" valueReference="0" description="commanded torque tau0 of actuator 1" causality="input" variability="continuous">
      <Real unit="N.m" start="0.0"/>
    </ScalarVariable>
    <!-- index 2 -->
    <ScalarVariable name="tau[2]" valueReference="1" description="commanded torque tau0 of actuator 2" causality="input" variability="continuous">
      <Real unit="N.m" start="0.0"/>
    </ScalarVariable>
    <!-- index 3 -->
    <ScalarVariable name="tau[3]" valueReference="2" description="commanded torque tau0 of actuator 3" causality="input" variability="continuous">
      <Real unit="N.m" start="0.0"/>
    </ScalarVariable>
    <!-- index 4 -->
    <ScalarVariable name="q[1]" valueReference="3" description="angle of joint 1 (quantized to encoder_resolution when it is &gt; 0)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <!-- index 5 -->
    <ScalarVariable name="q[2]" valueReference="4" description="angle of joint 2 (quantized to encoder_resolution when it is &gt; 0)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <!-- index 6 -->
    <ScalarVariable name="q[3]" valueReference="5" description="angle of joint 3 (quantized to encoder_resolution when it is &gt; 0)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <!-- index 7 -->
    <ScalarVariable name="qd[1]" valueReference="6" description="velocity of joint 1" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s" displayUnit="deg/s" derivative="4"/>
    </ScalarVariable>
    <!-- index 8 -->
    <ScalarVariable name="qd[2]" valueReference="7" description="velocity of joint 2" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s" displayUnit="deg/s" derivative="5"/>
    </ScalarVariable>
    <!-- index 9 -->
    <ScalarVariable name="qd[3]" valueReference="8" description="velocity of joint 3" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s" displayUnit="deg/s" derivative="6"/>
    </ScalarVariable>
    <!-- index 10 -->
    <ScalarVariable name="qdd[1]" valueReference="9" description="acceleration of joint 1 at the current time, state and torque input" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s2" derivative="7"/>
    </ScalarVariable>
    <!-- index 11 -->
    <ScalarVariable name="qdd[2]" valueReference="10" description="acceleration of joint 2 at the current time, state and torque input" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s2" derivative="8"/>
    </ScalarVariable>
    <!-- index 12 -->
    <ScalarVariable name="qdd[3]" valueReference="11" description="acceleration of joint 3 at the current time, state and torque input" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s2" derivative="9"/>
    </ScalarVariable>
    <!-- index 13 -->
    <ScalarVariable name="tau_actual[1]" valueReference="12" description="torque actuator 1 delivers: tau0 + gamma(t) delta tau (faults included)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <!-- index 14 -->
    <ScalarVariable name="tau_actual[2]" valueReference="13" description="torque actuator 2 delivers: tau0 + gamma(t) delta tau (faults included)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <!-- index 15 -->
    <ScalarVariable name="tau_actual[3]" valueReference="14" description="torque actuator 3 delivers: tau0 + gamma(t) delta tau (faults included)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <!-- index 16 -->
    <ScalarVariable name="q0[1]" valueReference="15" description="initial angle of joint 1" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" displayUnit="deg" start="0.0"/>
    </ScalarVariable>
    <!-- index 17 -->
    <ScalarVariable name="q0[2]" valueReference="16" description="initial angle of joint 2" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" displayUnit="deg" start="0.0"/>
    </ScalarVariable>
    <!-- index 18 -->
    <ScalarVariable name="q0[3]" valueReference="17" description="initial angle of joint 3" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" displayUnit="deg" start="0.0"/>
    </ScalarVariable>
    <!-- index 19 -->
    <ScalarVariable name="qd0[1]" valueReference="18" description="initial velocity of joint 1" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" displayUnit="deg/s" start="0.0"/>
    </ScalarVariable>
    <!-- index 20 -->
    <ScalarVariable name="qd0[2]" valueReference="19" description="initial velocity of joint 2" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" displayUnit="deg/s" start="0.0"/>
    </ScalarVariable>
    <!-- index 21 -->
    <ScalarVariable name="qd0[3]" valueReference="20" description="initial velocity of joint 3" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" displayUnit="deg/s" start="0.0"/>
    </ScalarVariable>
    <!-- index 22 -->
    <ScalarVariable name="uncertainty" valueReference="0" description="friction F (49) and disturbance tau_d (50) of the paper act on the arm" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="true"/>
    </ScalarVariable>
    <!-- index 23 -->
    <ScalarVariable name="fault_scenario" valueReference="0" description="actuator fault scenario: none, paper1, paper2, custom (fault[i].*), paper2Loss" causality="parameter" variability="fixed" initial="exact">
      <Enumeration declaredType="FaultScenario" start="1"/>
    </ScalarVariable>
    <!-- index 24 -->
    <ScalarVariable name="fault[1].kind" valueReference="1" description="kind of the fault of actuator 1 when fault_scenario = custom (tunable: a master injects a fault during a run)" causality="parameter" variability="tunable" initial="exact">
      <Enumeration declaredType="FaultKind" start="1"/>
    </ScalarVariable>
    <!-- index 25 -->
    <ScalarVariable name="fault[1].time" valueReference="21" description="occurrence time Tf of the fault of actuator 1" causality="parameter" variability="tunable" initial="exact">
      <Real unit="s" start="10.0"/>
    </ScalarVariable>
    <!-- index 26 -->
    <ScalarVariable name="fault[1].value" valueReference="24" description="bias (N.m) or gain (1) of the fault of actuator 1" causality="parameter" variability="tunable" initial="exact">
      <Real start="0.0"/>
    </ScalarVariable>
    <!-- index 27 -->
    <ScalarVariable name="fault[1].rate" valueReference="27" description="rate psi of the profile 1 - exp(-psi (t - Tf)) of the fault of actuator 1; large is abrupt, small incipient" causality="parameter" variability="tunable" initial="exact">
      <Real unit="1/s" min="0.0" start="1000000000.0"/>
    </ScalarVariable>
    <!-- index 28 -->
    <ScalarVariable name="fault[2].kind" valueReference="2" description="kind of the fault of actuator 2 when fault_scenario = custom (tunable: a master injects a fault during a run)" causality="parameter" variability="tunable" initial="exact">
      <Enumeration declaredType="FaultKind" start="1"/>
    </ScalarVariable>
    <!-- index 29 -->
    <ScalarVariable name="fault[2].time" valueReference="22" description="occurrence time Tf of the fault of actuator 2" causality="parameter" variability="tunable" initial="exact">
      <Real unit="s" start="10.0"/>
    </ScalarVariable>
    <!-- index 30 -->
    <ScalarVariable name="fault[2].value" valueReference="25" description="bias (N.m) or gain (1) of the fault of actuator 2" causality="parameter" variability="tunable" initial="exact">
      <Real start="0.0"/>
    </ScalarVariable>
    <!-- index 31 -->
    <ScalarVariable name="fault[2].rate" valueReference="28" description="rate psi of the profile 1 - exp(-psi (t - Tf)) of the fault of actuator 2; large is abrupt, small incipient" causality="parameter" variability="tunable" initial="exact">
      <Real unit="1/s" min="0.0" start="1000000000.0"/>
    </ScalarVariable>
    <!-- index 32 -->
    <ScalarVariable name="fault[3].kind" valueReference="3" description="kind of the fault of actuator 3 when fault_scenario = custom (tunable: a master injects a fault during a run)" causality="parameter" variability="tunable" initial="exact">
      <Enumeration declaredType="FaultKind" start="1"/>
    </ScalarVariable>
    <!-- index 33 -->
    <ScalarVariable name="fault[3].time" valueReference="23" description="occurrence time Tf of the fault of actuator 3" causality="parameter" variability="tunable" initial="exact">
      <Real unit="s" start="10.0"/>
    </ScalarVariable>
    <!-- index 34 -->
    <ScalarVariable name="fault[3].value" valueReference="26" description="bias (N.m) or gain (1) of the fault of actuator 3" causality="parameter" variability="tunable" initial="exact">
      <Real start="0.0"/>
    </ScalarVariable>
    <!-- index 35 -->
    <ScalarVariable name="fault[3].rate" valueReference="29" description="rate psi of the profile 1 - exp(-psi (t - Tf)) of the fault of actuator 3; large is abrupt, small incipient" causality="parameter" variability="tunable" initial="exact">
      <Real unit="1/s" min="0.0" start="1000000000.0"/>
    </ScalarVariable>
    <!-- index 36 -->
    <ScalarVariable name="encoder_resolution" valueReference="30" description="quantization step of the angle outputs q (0: ideal encoder)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" min="0.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 37 -->
    <ScalarVariable name="max_step" valueReference="31" description="largest internal RK4 step; a communication step is split into equal substeps no larger than this" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0.0" start="0.001"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="4" dependencies="4 5 6 7 8 9" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="5" dependencies="4 5 6 7 8 9" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="6" dependencies="4 5 6 7 8 9" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="7" dependencies="4 5 6 7 8 9" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="8" dependencies="4 5 6 7 8 9" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="9" dependencies="4 5 6 7 8 9" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="10" dependencies="1 2 3 4 5 6 7 8 9" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="11" dependencies="1 2 3 4 5 6 7 8 9" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="12" dependencies="1 2 3 4 5 6 7 8 9" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="13" dependencies="1 4 5 6 7 8 9" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="14" dependencies="2 4 5 6 7 8 9" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="15" dependencies="3 4 5 6 7 8 9" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent"/>
    </Outputs>
    <Derivatives>
      <Unknown index="7" dependencies="4 5 6 7 8 9" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="8" dependencies="4 5 6 7 8 9" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="9" dependencies="4 5 6 7 8 9" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="10" dependencies="1 2 3 4 5 6 7 8 9" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="11" dependencies="1 2 3 4 5 6 7 8 9" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="12" dependencies="1 2 3 4 5 6 7 8 9" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
    </Derivatives>
    <InitialUnknowns>
      <Unknown index="4" dependencies="16 36" dependenciesKind="dependent dependent"/>
      <Unknown index="5" dependencies="17 36" dependenciesKind="dependent dependent"/>
      <Unknown index="6" dependencies="18 36" dependenciesKind="dependent dependent"/>
      <Unknown index="7" dependencies="19" dependenciesKind="dependent"/>
      <Unknown index="8" dependencies="20" dependenciesKind="dependent"/>
      <Unknown index="9" dependencies="21" dependenciesKind="dependent"/>
      <Unknown index="10" dependencies="1 2 3 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="11" dependencies="1 2 3 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="12" dependencies="1 2 3 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="13" dependencies="1 23 24 25 26 27" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="14" dependencies="2 16 17 23 28 29 30 31" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="15" dependencies="3 23 32 33 34 35" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
