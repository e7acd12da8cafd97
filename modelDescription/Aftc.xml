<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="Aftc" guid="{1f0918ba-e1f4-8162-7084-d10d72a899ee}" description="NFTSM fault tolerant controller with super-twisting reaching law and TDE fault diagnosis, with the CTC and PFTC baselines (Van, Ge, Ren)" author="puma560-ftc-fmu contributors" version="0.1.0" copyright="Copyright the puma560-ftc-fmu contributors" license="MIT OR Apache-2.0" generationTool="fmi2-export 0.1.0" variableNamingConvention="structured" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="Aftc" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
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
    <SimpleType name="Controller" description="control law">
      <Enumeration>
        <Item name="CTC" value="1" description="computed-torque control (51), the baseline"/>
        <Item name="PFTC" value="2" description="passive fault tolerant control (16)-(18): equivalent control plus reaching law"/>
        <Item name="AFTC" value="3" description="active fault tolerant control (35)-(37): with time delay estimation of uncertainty and faults"/>
      </Enumeration>
    </SimpleType>
    <SimpleType name="Surface" description="sliding surface">
      <Enumeration>
        <Item name="NTSM" value="1" description="nonsingular terminal sliding mode (10b)"/>
        <Item name="FTSM" value="2" description="fast terminal sliding mode (11); singular when e = 0 with de/dt != 0"/>
        <Item name="NFTSM" value="3" description="nonsingular fast terminal sliding mode (12)"/>
      </Enumeration>
    </SimpleType>
    <SimpleType name="ReachingLaw" description="reaching law">
      <Enumeration>
        <Item name="sign" value="1" description="discontinuous sign law (18)/(37)"/>
        <Item name="continuous" value="2" description="continuous law (39)"/>
        <Item name="sigmoid" value="3" description="sigmoid law (40)"/>
        <Item name="superTwisting" value="4" description="super-twisting law (41)"/>
      </Enumeration>
    </SimpleType>
    <SimpleType name="VelocitySource" description="source of velocity and acceleration">
      <Enumeration>
        <Item name="measured" value="1" description="velocity input qd; acceleration by its backward difference"/>
        <Item name="backwardDifference" value="2" description="backward differences (43), (44) of q"/>
        <Item name="SOED" value="3" description="second-order exact (Levant) differentiator (45) of q"/>
      </Enumeration>
    </SimpleType>
    <SimpleType name="SoedDiscretization" description="how the SOED (45) is stepped over a sampling interval">
      <Enumeration>
        <Item name="euler" value="1" description="explicit Euler step of (45), as written"/>
        <Item name="taylor" value="2" description="Euler plus the second-order term dt^2/2 z2 in z0 (Livne and Levant); default"/>
      </Enumeration>
    </SimpleType>
    <SimpleType name="SoedAcceleration" description="which SOED estimate is the acceleration the TDE uses">
      <Enumeration>
        <Item name="z2" value="1" description="z2 of (45), as written"/>
        <Item name="v1" value="2" description="v1 = dz1/dt of (45): the same limit, one integration less lag; default"/>
      </Enumeration>
    </SimpleType>
    <SimpleType name="Reference" description="reference trajectory">
      <Enumeration>
        <Item name="paper" value="1" description="the section V trajectory with frequency omega"/>
        <Item name="external" value="2" description="the q_ref, qd_ref, qdd_ref inputs"/>
      </Enumeration>
    </SimpleType>
    <SimpleType name="Detection" description="fault detection test">
      <Enumeration>
        <Item name="torque" value="1" description="compare |fault_estimate[i]|, the motion residual (the torque the measured angles need minus the commands applied, no differentiator), with torque_threshold[i], widened after the start by the differentiator&apos;s prior mismatch (see documentation)"/>
        <Item name="acceleration" value="2" description="the paper&apos;s (30): compare |residual[i]| with threshold[i]"/>
        <Item name="adaptive" value="3" description="compare |fault_estimate[i]| (the residual filtered over detection_filter_time) with torque_threshold[i] widened by Levant&apos;s accuracy bounds for the step and q_resolution, by the held command change and after the start by the differentiator&apos;s prior mismatch (see documentation)"/>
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
    <ScalarVariable name="q[1]" valueReference="0" description="measured angle of joint 1" causality="input" variability="continuous">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <!-- index 2 -->
    <ScalarVariable name="q[2]" valueReference="1" description="measured angle of joint 2" causality="input" variability="continuous">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <!-- index 3 -->
    <ScalarVariable name="q[3]" valueReference="2" description="measured angle of joint 3" causality="input" variability="continuous">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <!-- index 4 -->
    <ScalarVariable name="qd[1]" valueReference="3" description="measured velocity (used only when velocity_source = measured) of joint 1" causality="input" variability="continuous">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <!-- index 5 -->
    <ScalarVariable name="qd[2]" valueReference="4" description="measured velocity (used only when velocity_source = measured) of joint 2" causality="input" variability="continuous">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <!-- index 6 -->
    <ScalarVariable name="qd[3]" valueReference="5" description="measured velocity (used only when velocity_source = measured) of joint 3" causality="input" variability="continuous">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <!-- index 7 -->
    <ScalarVariable name="q_ref[1]" valueReference="6" description="reference angle (used only when reference = external) of joint 1" causality="input" variability="continuous">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <!-- index 8 -->
    <ScalarVariable name="q_ref[2]" valueReference="7" description="reference angle (used only when reference = external) of joint 2" causality="input" variability="continuous">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <!-- index 9 -->
    <ScalarVariable name="q_ref[3]" valueReference="8" description="reference angle (used only when reference = external) of joint 3" causality="input" variability="continuous">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <!-- index 10 -->
    <ScalarVariable name="qd_ref[1]" valueReference="9" description="reference velocity (used only when reference = external) of joint 1" causality="input" variability="continuous">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <!-- index 11 -->
    <ScalarVariable name="qd_ref[2]" valueReference="10" description="reference velocity (used only when reference = external) of joint 2" causality="input" variability="continuous">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <!-- index 12 -->
    <ScalarVariable name="qd_ref[3]" valueReference="11" description="reference velocity (used only when reference = external) of joint 3" causality="input" variability="continuous">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <!-- index 13 -->
    <ScalarVariable name="qdd_ref[1]" valueReference="12" description="reference acceleration (used only when reference = external) of joint 1" causality="input" variability="continuous">
      <Real unit="rad/s2" start="0.0"/>
    </ScalarVariable>
    <!-- index 14 -->
    <ScalarVariable name="qdd_ref[2]" valueReference="13" description="reference acceleration (used only when reference = external) of joint 2" causality="input" variability="continuous">
      <Real unit="rad/s2" start="0.0"/>
    </ScalarVariable>
    <!-- index 15 -->
    <ScalarVariable name="qdd_ref[3]" valueReference="14" description="reference acceleration (used only when reference = external) of joint 3" causality="input" variability="continuous">
      <Real unit="rad/s2" start="0.0"/>
    </ScalarVariable>
    <!-- index 16 -->
    <ScalarVariable name="tau[1]" valueReference="15" description="torque command for the coming step, computed from the current inputs of joint 1" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <!-- index 17 -->
    <ScalarVariable name="tau[2]" valueReference="16" description="torque command for the coming step, computed from the current inputs of joint 2" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <!-- index 18 -->
    <ScalarVariable name="tau[3]" valueReference="17" description="torque command for the coming step, computed from the current inputs of joint 3" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <!-- index 19 -->
    <ScalarVariable name="residual[1]" valueReference="18" description="filtered TDE residual H (estimate of uncertainty plus fault, as an acceleration) of joint 1" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s2"/>
    </ScalarVariable>
    <!-- index 20 -->
    <ScalarVariable name="residual[2]" valueReference="19" description="filtered TDE residual H (estimate of uncertainty plus fault, as an acceleration) of joint 2" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s2"/>
    </ScalarVariable>
    <!-- index 21 -->
    <ScalarVariable name="residual[3]" valueReference="20" description="filtered TDE residual H (estimate of uncertainty plus fault, as an acceleration) of joint 3" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s2"/>
    </ScalarVariable>
    <!-- index 22 -->
    <ScalarVariable name="fault_estimate[1]" valueReference="21" description="estimated actuator fault plus uncertainty of joint 1 as a torque, the residual the detection test reads: detection = torque (default) with q_resolution = 0 the motion residual M(q) a + V + G - mean command (a the second difference of the angles over the true intervals, filtered with filter_time); torque with q_resolution &gt; 0 M(q) H, H the quantized TDE&apos;s residual; adaptive M(q) r, r the TDE residual filtered with detection_filter_time; acceleration (which tests residual) M(q) H" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <!-- index 23 -->
    <ScalarVariable name="fault_estimate[2]" valueReference="22" description="estimated actuator fault plus uncertainty of joint 2 as a torque, the residual the detection test reads: detection = torque (default) with q_resolution = 0 the motion residual M(q) a + V + G - mean command (a the second difference of the angles over the true intervals, filtered with filter_time); torque with q_resolution &gt; 0 M(q) H, H the quantized TDE&apos;s residual; adaptive M(q) r, r the TDE residual filtered with detection_filter_time; acceleration (which tests residual) M(q) H" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <!-- index 24 -->
    <ScalarVariable name="fault_estimate[3]" valueReference="23" description="estimated actuator fault plus uncertainty of joint 3 as a torque, the residual the detection test reads: detection = torque (default) with q_resolution = 0 the motion residual M(q) a + V + G - mean command (a the second difference of the angles over the true intervals, filtered with filter_time); torque with q_resolution &gt; 0 M(q) H, H the quantized TDE&apos;s residual; adaptive M(q) r, r the TDE residual filtered with detection_filter_time; acceleration (which tests residual) M(q) H" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <!-- index 25 -->
    <ScalarVariable name="fault_detected[1]" valueReference="0" description="actuator 1 is faulty: its residual is beyond its threshold (see detection)" causality="output" variability="discrete" initial="calculated">
      <Boolean/>
    </ScalarVariable>
    <!-- index 26 -->
    <ScalarVariable name="fault_detected[2]" valueReference="1" description="actuator 2 is faulty: its residual is beyond its threshold (see detection)" causality="output" variability="discrete" initial="calculated">
      <Boolean/>
    </ScalarVariable>
    <!-- index 27 -->
    <ScalarVariable name="fault_detected[3]" valueReference="2" description="actuator 3 is faulty: its residual is beyond its threshold (see detection)" causality="output" variability="discrete" initial="calculated">
      <Boolean/>
    </ScalarVariable>
    <!-- index 28 -->
    <ScalarVariable name="detection_threshold[1]" valueReference="80" description="the threshold |fault_estimate| (|residual| for detection = acceleration) is compared with at this sample, in the test&apos;s unit (N.m or rad/s2); a raised flag stays while the residual averaged since it was raised is above (1 - detection_hysteresis) x this of joint 1" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <!-- index 29 -->
    <ScalarVariable name="detection_threshold[2]" valueReference="81" description="the threshold |fault_estimate| (|residual| for detection = acceleration) is compared with at this sample, in the test&apos;s unit (N.m or rad/s2); a raised flag stays while the residual averaged since it was raised is above (1 - detection_hysteresis) x this of joint 2" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <!-- index 30 -->
    <ScalarVariable name="detection_threshold[3]" valueReference="82" description="the threshold |fault_estimate| (|residual| for detection = acceleration) is compared with at this sample, in the test&apos;s unit (N.m or rad/s2); a raised flag stays while the residual averaged since it was raised is above (1 - detection_hysteresis) x this of joint 3" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <!-- index 31 -->
    <ScalarVariable name="error[1]" valueReference="24" description="tracking error e = q - q_ref of joint 1" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- index 32 -->
    <ScalarVariable name="error[2]" valueReference="25" description="tracking error e = q - q_ref of joint 2" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- index 33 -->
    <ScalarVariable name="error[3]" valueReference="26" description="tracking error e = q - q_ref of joint 3" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- index 34 -->
    <ScalarVariable name="sliding[1]" valueReference="27" description="sliding variable s of joint 1" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <!-- index 35 -->
    <ScalarVariable name="sliding[2]" valueReference="28" description="sliding variable s of joint 2" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <!-- index 36 -->
    <ScalarVariable name="sliding[3]" valueReference="29" description="sliding variable s of joint 3" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <!-- index 37 -->
    <ScalarVariable name="controller" valueReference="0" description="control law: CTC, PFTC or AFTC" causality="parameter" variability="fixed" initial="exact">
      <Enumeration declaredType="Controller" start="3"/>
    </ScalarVariable>
    <!-- index 38 -->
    <ScalarVariable name="surface" valueReference="1" description="sliding surface: NTSM, FTSM or NFTSM" causality="parameter" variability="fixed" initial="exact">
      <Enumeration declaredType="Surface" start="3"/>
    </ScalarVariable>
    <!-- index 39 -->
    <ScalarVariable name="reaching" valueReference="2" description="reaching law: sign, continuous, sigmoid or superTwisting" causality="parameter" variability="fixed" initial="exact">
      <Enumeration declaredType="ReachingLaw" start="4"/>
    </ScalarVariable>
    <!-- index 40 -->
    <ScalarVariable name="velocity_source" valueReference="3" description="velocity and acceleration: measured, backwardDifference or SOED" causality="parameter" variability="fixed" initial="exact">
      <Enumeration declaredType="VelocitySource" start="3"/>
    </ScalarVariable>
    <!-- index 41 -->
    <ScalarVariable name="soed_discretization" valueReference="6" description="SOED step: euler ((45) as written) or taylor (default; see documentation)" causality="parameter" variability="fixed" initial="exact">
      <Enumeration declaredType="SoedDiscretization" start="2"/>
    </ScalarVariable>
    <!-- index 42 -->
    <ScalarVariable name="soed_acceleration" valueReference="7" description="SOED acceleration estimate used by the TDE: z2 ((45) as written) or v1 (default; see documentation)" causality="parameter" variability="fixed" initial="exact">
      <Enumeration declaredType="SoedAcceleration" start="2"/>
    </ScalarVariable>
    <!-- index 43 -->
    <ScalarVariable name="predict_held_measurement" valueReference="3" description="outputs read at a new communication point while q still holds the last sample&apos;s value (a Jacobi master reads before it sets) are computed from the controller&apos;s prediction of q; the step always uses q as set" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="true"/>
    </ScalarVariable>
    <!-- index 44 -->
    <ScalarVariable name="reference" valueReference="4" description="reference trajectory: paper or external" causality="parameter" variability="fixed" initial="exact">
      <Enumeration declaredType="Reference" start="1"/>
    </ScalarVariable>
    <!-- index 45 -->
    <ScalarVariable name="detection" valueReference="5" description="fault detection test: torque (default, fixed thresholds), adaptive (widened where the command changes fast) or acceleration (the paper&apos;s (30))" causality="parameter" variability="fixed" initial="exact">
      <Enumeration declaredType="Detection" start="1"/>
    </ScalarVariable>
    <!-- index 46 -->
    <ScalarVariable name="omega" valueReference="30" description="frequency of the paper trajectory; pi/5 reads the printed t/5pi as (t/5) pi, 1/(5 pi) is the other reading" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" start="0.6283185307179586"/>
    </ScalarVariable>
    <!-- index 47 -->
    <ScalarVariable name="threshold[1]" valueReference="31" description="threshold H_th on |residual[1]| (detection = acceleration); from a fault-free run with a margin" causality="parameter" variability="tunable" initial="exact">
      <Real unit="rad/s2" start="2.0"/>
    </ScalarVariable>
    <!-- index 48 -->
    <ScalarVariable name="threshold[2]" valueReference="32" description="threshold H_th on |residual[2]| (detection = acceleration); from a fault-free run with a margin" causality="parameter" variability="tunable" initial="exact">
      <Real unit="rad/s2" start="2.0"/>
    </ScalarVariable>
    <!-- index 49 -->
    <ScalarVariable name="threshold[3]" valueReference="33" description="threshold H_th on |residual[3]| (detection = acceleration); from a fault-free run with a margin" causality="parameter" variability="tunable" initial="exact">
      <Real unit="rad/s2" start="5.0"/>
    </ScalarVariable>
    <!-- index 50 -->
    <ScalarVariable name="torque_threshold[1]" valueReference="34" description="threshold on |fault_estimate[1]| (detection = torque and adaptive), at any step; from fault-free runs with a margin" causality="parameter" variability="tunable" initial="exact">
      <Real unit="N.m" start="3.0"/>
    </ScalarVariable>
    <!-- index 51 -->
    <ScalarVariable name="torque_threshold[2]" valueReference="35" description="threshold on |fault_estimate[2]| (detection = torque and adaptive), at any step; from fault-free runs with a margin" causality="parameter" variability="tunable" initial="exact">
      <Real unit="N.m" start="5.0"/>
    </ScalarVariable>
    <!-- index 52 -->
    <ScalarVariable name="torque_threshold[3]" valueReference="36" description="threshold on |fault_estimate[3]| (detection = torque and adaptive), at any step; from fault-free runs with a margin" causality="parameter" variability="tunable" initial="exact">
      <Real unit="N.m" start="5.0"/>
    </ScalarVariable>
    <!-- index 53 -->
    <ScalarVariable name="l" valueReference="37" description="NFTSM exponent numerator l (odd, 1 &lt; l/p &lt; 2); section V: 9" causality="parameter" variability="fixed" initial="exact">
      <Real start="9.0"/>
    </ScalarVariable>
    <!-- index 54 -->
    <ScalarVariable name="p" valueReference="38" description="NFTSM exponent denominator p (odd); section V: 7" causality="parameter" variability="fixed" initial="exact">
      <Real start="7.0"/>
    </ScalarVariable>
    <!-- index 55 -->
    <ScalarVariable name="phi" valueReference="39" description="NFTSM exponent phi (&gt; l/p); section V: 1.5" causality="parameter" variability="fixed" initial="exact">
      <Real start="1.5"/>
    </ScalarVariable>
    <!-- index 56 -->
    <ScalarVariable name="sigma1" valueReference="40" description="NFTSM gain sigma1 (times identity); section V: 0.8" causality="parameter" variability="tunable" initial="exact">
      <Real start="0.8"/>
    </ScalarVariable>
    <!-- index 57 -->
    <ScalarVariable name="sigma2" valueReference="41" description="NFTSM gain sigma2 (times identity); section V: 1" causality="parameter" variability="tunable" initial="exact">
      <Real start="1.0"/>
    </ScalarVariable>
    <!-- index 58 -->
    <ScalarVariable name="ntsm_k" valueReference="42" description="NTSM gain k of (10b); not in the paper: 1, so that NTSM is NFTSM without its sigma1 term" causality="parameter" variability="tunable" initial="exact">
      <Real start="1.0"/>
    </ScalarVariable>
    <!-- index 59 -->
    <ScalarVariable name="ntsm_a" valueReference="43" description="NTSM exponent a of (10b), 1 &lt; a &lt; 2; not in the paper: l/p = 9/7" causality="parameter" variability="fixed" initial="exact">
      <Real start="1.2857142857142858"/>
    </ScalarVariable>
    <!-- index 60 -->
    <ScalarVariable name="ftsm_k1" valueReference="44" description="FTSM gain k1 of (11); not in the paper: 1" causality="parameter" variability="tunable" initial="exact">
      <Real start="1.0"/>
    </ScalarVariable>
    <!-- index 61 -->
    <ScalarVariable name="ftsm_a1" valueReference="45" description="FTSM exponent a1 of (11), &gt;= 1; not in the paper: 1" causality="parameter" variability="fixed" initial="exact">
      <Real start="1.0"/>
    </ScalarVariable>
    <!-- index 62 -->
    <ScalarVariable name="ftsm_k2" valueReference="46" description="FTSM gain k2 of (11); not in the paper: 1" causality="parameter" variability="tunable" initial="exact">
      <Real start="1.0"/>
    </ScalarVariable>
    <!-- index 63 -->
    <ScalarVariable name="ftsm_a2" valueReference="47" description="FTSM exponent a2 of (11), 0 &lt; a2 &lt; 1; not in the paper: p/l = 7/9" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.7777777777777778"/>
    </ScalarVariable>
    <!-- index 64 -->
    <ScalarVariable name="k1" valueReference="48" description="continuous reaching law (39) gain k1; section V: 7" causality="parameter" variability="tunable" initial="exact">
      <Real start="7.0"/>
    </ScalarVariable>
    <!-- index 65 -->
    <ScalarVariable name="k2" valueReference="49" description="continuous reaching law (39) gain k2; section V: 7" causality="parameter" variability="tunable" initial="exact">
      <Real start="7.0"/>
    </ScalarVariable>
    <!-- index 66 -->
    <ScalarVariable name="nu" valueReference="50" description="continuous reaching law (39) exponent nu, 0 &lt; nu &lt; 1; not in the paper: 0.5" causality="parameter" variability="tunable" initial="exact">
      <Real start="0.5"/>
    </ScalarVariable>
    <!-- index 67 -->
    <ScalarVariable name="K1" valueReference="51" description="super-twisting gain K1 of (41); section V: 5" causality="parameter" variability="tunable" initial="exact">
      <Real start="5.0"/>
    </ScalarVariable>
    <!-- index 68 -->
    <ScalarVariable name="K2" valueReference="52" description="super-twisting gain K2 of (41); section V: 6" causality="parameter" variability="tunable" initial="exact">
      <Real start="6.0"/>
    </ScalarVariable>
    <!-- index 69 -->
    <ScalarVariable name="eta" valueReference="53" description="eta of the AFTC sign law gain eta + epsilon_bar (37); not in the paper: 0.1" causality="parameter" variability="tunable" initial="exact">
      <Real start="0.1"/>
    </ScalarVariable>
    <!-- index 70 -->
    <ScalarVariable name="epsilon_bar" valueReference="54" description="bound epsilon_bar of the TDE error; not in the paper: 0.3, so that K1 = 5, K2 = 6 satisfy the gain rule (42)" causality="parameter" variability="tunable" initial="exact">
      <Real start="0.3"/>
    </ScalarVariable>
    <!-- index 71 -->
    <ScalarVariable name="pftc_gain" valueReference="55" description="PFTC sign law gain delta + eta of (18), a bound of the uncertainty plus fault; not in the paper: 6" causality="parameter" variability="tunable" initial="exact">
      <Real start="6.0"/>
    </ScalarVariable>
    <!-- index 72 -->
    <ScalarVariable name="sigmoid_gain" valueReference="56" description="sigmoid reaching law (40) gain; section V: rho + eta = 6" causality="parameter" variability="tunable" initial="exact">
      <Real start="6.0"/>
    </ScalarVariable>
    <!-- index 73 -->
    <ScalarVariable name="b" valueReference="57" description="sigmoid reaching law (40) slope b; section V: 1000" causality="parameter" variability="tunable" initial="exact">
      <Real start="1000.0"/>
    </ScalarVariable>
    <!-- index 74 -->
    <ScalarVariable name="Kp" valueReference="58" description="CTC position gain Kp (times identity); section V: 15" causality="parameter" variability="tunable" initial="exact">
      <Real start="15.0"/>
    </ScalarVariable>
    <!-- index 75 -->
    <ScalarVariable name="Kv" valueReference="59" description="CTC velocity gain Kv (times identity); section V: 10" causality="parameter" variability="tunable" initial="exact">
      <Real start="10.0"/>
    </ScalarVariable>
    <!-- index 76 -->
    <ScalarVariable name="lambda1" valueReference="60" description="SOED (45) gain lambda1; printed 5, default 3 C^(1/3) with C = 2000 rad/s3 (see documentation)" causality="parameter" variability="tunable" initial="exact">
      <Real start="37.8"/>
    </ScalarVariable>
    <!-- index 77 -->
    <ScalarVariable name="lambda2" valueReference="61" description="SOED (45) gain lambda2; printed 5, default 1.5 C^(1/2) with C = 2000 rad/s3" causality="parameter" variability="tunable" initial="exact">
      <Real start="67.08"/>
    </ScalarVariable>
    <!-- index 78 -->
    <ScalarVariable name="lambda3" valueReference="62" description="SOED (45) gain lambda3; printed 5, default 1.1 C with C = 2000 rad/s3" causality="parameter" variability="tunable" initial="exact">
      <Real start="2200.0"/>
    </ScalarVariable>
    <!-- index 79 -->
    <ScalarVariable name="filter_time" valueReference="63" description="time constant T_f of the residual low-pass filter (48), also the TDE&apos;s compensation; not in the paper: 10 ms (see documentation)" causality="parameter" variability="tunable" initial="exact">
      <Real unit="s" start="0.01"/>
    </ScalarVariable>
    <!-- index 80 -->
    <ScalarVariable name="detection_hysteresis" valueReference="64" description="a raised fault_detected[i] drops only when its residual, averaged over 5 filter times since it was raised, falls below (1 - detection_hysteresis) x its threshold, 0 &lt;= h &lt; 1; 0 is (30) as written (no memory); not in the paper: 0.2, so that the flag neither flickers while a fault&apos;s residual rises through the threshold nor drops with the loop&apos;s sample-to-sample chatter at long steps" causality="parameter" variability="tunable" initial="exact">
      <Real start="0.2"/>
    </ScalarVariable>
    <!-- index 81 -->
    <ScalarVariable name="q_resolution" valueReference="65" description="quantum of the measured angles q (an encoder&apos;s 2 pi / counts), 0 = ideal angles, &gt;= 0; set it equal to the plant&apos;s encoder_resolution; when &gt; 0 the TDE residual is computed in integrated form from the angles, the thresholds widen by the quantum&apos;s bound and the differentiator&apos;s gains are tuned to the quantum (see documentation); also used by detection = adaptive" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <!-- index 82 -->
    <ScalarVariable name="threshold_widening" valueReference="66" description="detection = adaptive: gain on the held change of the command without its TDE term plus the differentiator&apos;s disagreement with the chord velocity (see documentation); not in the paper" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.3"/>
    </ScalarVariable>
    <!-- index 83 -->
    <ScalarVariable name="detection_filter_time" valueReference="67" description="detection = adaptive: time constant of the detection&apos;s own low-pass of the TDE residual (filter_time serves the control); at least one sampling interval; not in the paper (see documentation)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" start="0.05"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="16" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="17" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="18" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="19" dependencies="1 2 3 4" dependenciesKind="dependent dependent dependent dependent"/>
      <Unknown index="20" dependencies="1 2 3 5" dependenciesKind="dependent dependent dependent dependent"/>
      <Unknown index="21" dependencies="1 2 3 6" dependenciesKind="dependent dependent dependent dependent"/>
      <Unknown index="22" dependencies="1 2 3 4 5 6" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="23" dependencies="1 2 3 4 5 6" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="24" dependencies="1 2 3 4 5 6" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="25" dependencies="1 2 3 4 5 6" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="26" dependencies="1 2 3 4 5 6" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="27" dependencies="1 2 3 4 5 6" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="28" dependencies="1 2 3 4 7 10 13" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="29" dependencies="1 2 3 5 8 11 14" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="30" dependencies="1 2 3 6 9 12 15" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="31" dependencies="1 2 3 7" dependenciesKind="dependent dependent dependent dependent"/>
      <Unknown index="32" dependencies="1 2 3 8" dependenciesKind="dependent dependent dependent dependent"/>
      <Unknown index="33" dependencies="1 2 3 9" dependenciesKind="dependent dependent dependent dependent"/>
      <Unknown index="34" dependencies="1 2 3 4 7 10" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="35" dependencies="1 2 3 5 8 11" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="36" dependencies="1 2 3 6 9 12" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="16" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 37 38 39 40 41 42 43 44 46 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="17" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 37 38 39 40 41 42 43 44 46 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="18" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 37 38 39 40 41 42 43 44 46 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="19" dependencies="1 2 3 4 37 38 39 40 41 42 43 44 46 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="20" dependencies="1 2 3 5 37 38 39 40 41 42 43 44 46 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="21" dependencies="1 2 3 6 37 38 39 40 41 42 43 44 46 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="22" dependencies="1 2 3 4 5 6 37 38 39 40 41 42 43 44 46 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="23" dependencies="1 2 3 4 5 6 37 38 39 40 41 42 43 44 46 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="24" dependencies="1 2 3 4 5 6 37 38 39 40 41 42 43 44 46 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="25" dependencies="1 2 3 4 5 6 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="26" dependencies="1 2 3 4 5 6 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="27" dependencies="1 2 3 4 5 6 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="28" dependencies="1 2 3 4 7 10 13 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="29" dependencies="1 2 3 5 8 11 14 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="30" dependencies="1 2 3 6 9 12 15 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="31" dependencies="1 2 3 7 43 44 46" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="32" dependencies="1 2 3 8 43 44 46" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="33" dependencies="1 2 3 9 43 44 46" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="34" dependencies="1 2 3 4 7 10 37 38 39 40 41 42 43 44 46 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="35" dependencies="1 2 3 5 8 11 37 38 39 40 41 42 43 44 46 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="36" dependencies="1 2 3 6 9 12 37 38 39 40 41 42 43 44 46 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
