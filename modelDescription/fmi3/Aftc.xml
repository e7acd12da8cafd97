<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="Aftc" instantiationToken="{061af142-4aa9-3437-be7a-94ab666157c1}" description="NFTSM fault tolerant controller with super-twisting reaching law and TDE fault diagnosis, with the CTC and PFTC baselines (Van, Ge, Ren)" author="puma560-ftc-fmu contributors" version="0.1.0" copyright="Copyright the puma560-ftc-fmu contributors" license="MIT OR Apache-2.0" generationTool="fmi3-export 0.1.0" variableNamingConvention="structured">
  <CoSimulation modelIdentifier="Aftc" needsExecutionTool="false" canBeInstantiatedOnlyOncePerProcess="false" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="false" providesAdjointDerivatives="false" providesPerElementDependencies="false" canHandleVariableCommunicationStepSize="true" maxOutputDerivativeOrder="0" providesIntermediateUpdate="false" mightReturnEarlyFromDoStep="false" canReturnEarlyAfterIntermediateUpdate="false" hasEventMode="false" providesEvaluateDiscreteStates="false"/>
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
    <Float64Type name="rad" unit="rad"/>
    <Float64Type name="rad/s" unit="rad/s"/>
    <Float64Type name="rad/s2" unit="rad/s2"/>
    <Float64Type name="N.m" unit="N.m"/>
    <EnumerationType name="Controller" description="control law">
      <Item name="CTC" value="1" description="computed-torque control (51), the baseline"/>
      <Item name="PFTC" value="2" description="passive fault tolerant control (16)-(18): equivalent control plus reaching law"/>
      <Item name="AFTC" value="3" description="active fault tolerant control (35)-(37): with time delay estimation of uncertainty and faults"/>
    </EnumerationType>
    <EnumerationType name="Surface" description="sliding surface">
      <Item name="NTSM" value="1" description="nonsingular terminal sliding mode (10b)"/>
      <Item name="FTSM" value="2" description="fast terminal sliding mode (11); singular when e = 0 with de/dt != 0"/>
      <Item name="NFTSM" value="3" description="nonsingular fast terminal sliding mode (12)"/>
    </EnumerationType>
    <EnumerationType name="ReachingLaw" description="reaching law">
      <Item name="sign" value="1" description="discontinuous sign law (18)/(37)"/>
      <Item name="continuous" value="2" description="continuous law (39)"/>
      <Item name="sigmoid" value="3" description="sigmoid law (40)"/>
      <Item name="superTwisting" value="4" description="super-twisting law (41)"/>
    </EnumerationType>
    <EnumerationType name="VelocitySource" description="source of velocity and acceleration">
      <Item name="measured" value="1" description="velocity input qd; acceleration by its backward difference"/>
      <Item name="backwardDifference" value="2" description="backward differences (43), (44) of q"/>
      <Item name="SOED" value="3" description="second-order exact (Levant) differentiator (45) of q"/>
    </EnumerationType>
    <EnumerationType name="SoedDiscretization" description="how the SOED (45) is stepped over a sampling interval">
      <Item name="euler" value="1" description="explicit Euler step of (45), as written"/>
      <Item name="taylor" value="2" description="Euler plus the second-order term dt^2/2 z2 in z0 (Livne and Levant); default"/>
    </EnumerationType>
    <EnumerationType name="SoedAcceleration" description="which SOED estimate is the acceleration the TDE uses">
      <Item name="z2" value="1" description="z2 of (45), as written"/>
      <Item name="v1" value="2" description="v1 = dz1/dt of (45): the same limit, one integration less lag; default"/>
    </EnumerationType>
    <EnumerationType name="Reference" description="reference trajectory">
      <Item name="paper" value="1" description="the section V trajectory with frequency omega"/>
      <Item name="external" value="2" description="the q_ref, qd_ref, qdd_ref inputs"/>
    </EnumerationType>
    <EnumerationType name="Detection" description="fault detection test">
      <Item name="torque" value="1" description="compare |fault_estimate[i]|, the motion residual (the torque the measured angles need minus the commands applied, no differentiator), with torque_threshold[i], widened after the start by the differentiator&apos;s prior mismatch (see documentation)"/>
      <Item name="acceleration" value="2" description="the paper&apos;s (30): compare |residual[i]| with threshold[i]"/>
      <Item name="adaptive" value="3" description="compare |fault_estimate[i]| (the residual filtered over detection_filter_time) with torque_threshold[i] widened by Levant&apos;s accuracy bounds for the step and q_resolution, by the held command change and after the start by the differentiator&apos;s prior mismatch (see documentation)"/>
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
    <Float64 name="q" valueReference="1" description="element i: measured angle of joint i" causality="input" variability="continuous" declaredType="rad" start="0.0 0.0 0.0">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="qd" valueReference="2" description="element i: measured velocity (used only when velocity_source = measured) of joint i" causality="input" variability="continuous" declaredType="rad/s" start="0.0 0.0 0.0">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="q_ref" valueReference="3" description="element i: reference angle (used only when reference = external) of joint i" causality="input" variability="continuous" declaredType="rad" start="0.0 0.0 0.0">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="qd_ref" valueReference="4" description="element i: reference velocity (used only when reference = external) of joint i" causality="input" variability="continuous" declaredType="rad/s" start="0.0 0.0 0.0">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="qdd_ref" valueReference="5" description="element i: reference acceleration (used only when reference = external) of joint i" causality="input" variability="continuous" declaredType="rad/s2" start="0.0 0.0 0.0">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="tau" valueReference="6" description="element i: torque command for the coming step, computed from the current inputs of joint i" causality="output" variability="continuous" initial="calculated" declaredType="N.m">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="residual" valueReference="7" description="element i: filtered TDE residual H (estimate of uncertainty plus fault, as an acceleration) of joint i" causality="output" variability="continuous" initial="calculated" declaredType="rad/s2">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="fault_estimate" valueReference="8" description="element i: estimated actuator fault plus uncertainty of joint i as a torque, the residual the detection test reads: detection = torque (default) with q_resolution = 0 the motion residual M(q) a + V + G - mean command (a the second difference of the angles over the true intervals, filtered with filter_time); torque with q_resolution &gt; 0 M(q) H, H the quantized TDE&apos;s residual; adaptive M(q) r, r the TDE residual filtered with detection_filter_time; acceleration (which tests residual) M(q) H" causality="output" variability="continuous" initial="calculated" declaredType="N.m">
      <Dimension start="3"/>
    </Float64>
    <Boolean name="fault_detected" valueReference="9" description="element i: actuator i is faulty: its residual is beyond its threshold (see detection)" causality="output" variability="discrete" initial="calculated">
      <Dimension start="3"/>
    </Boolean>
    <Float64 name="detection_threshold" valueReference="10" description="[1] the threshold |fault_estimate| (|residual| for detection = acceleration) is compared with at this sample, in the test&apos;s unit (N.m or rad/s2); a raised flag stays while the residual averaged since it was raised is above (1 - detection_hysteresis) x this of joint 1; [2] the threshold |fault_estimate| (|residual| for detection = acceleration) is compared with at this sample, in the test&apos;s unit (N.m or rad/s2); a raised flag stays while the residual averaged since it was raised is above (1 - detection_hysteresis) x this of joint 2; [3] the threshold |fault_estimate| (|residual| for detection = acceleration) is compared with at this sample, in the test&apos;s unit (N.m or rad/s2); a raised flag stays while the residual averaged since it was raised is above (1 - detection_hysteresis) x this of joint 3" causality="output" variability="continuous" initial="calculated">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="error" valueReference="11" description="element i: tracking error e = q - q_ref of joint i" causality="output" variability="continuous" initial="calculated" declaredType="rad">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="sliding" valueReference="12" description="element i: sliding variable s of joint i" causality="output" variability="continuous" initial="calculated">
      <Dimension start="3"/>
    </Float64>
    <Enumeration name="controller" valueReference="13" description="control law: CTC, PFTC or AFTC" causality="parameter" variability="fixed" initial="exact" declaredType="Controller" start="3"/>
    <Enumeration name="surface" valueReference="14" description="sliding surface: NTSM, FTSM or NFTSM" causality="parameter" variability="fixed" initial="exact" declaredType="Surface" start="3"/>
    <Enumeration name="reaching" valueReference="15" description="reaching law: sign, continuous, sigmoid or superTwisting" causality="parameter" variability="fixed" initial="exact" declaredType="ReachingLaw" start="4"/>
    <Enumeration name="velocity_source" valueReference="16" description="velocity and acceleration: measured, backwardDifference or SOED" causality="parameter" variability="fixed" initial="exact" declaredType="VelocitySource" start="3"/>
    <Enumeration name="soed_discretization" valueReference="17" description="SOED step: euler ((45) as written) or taylor (default; see documentation)" causality="parameter" variability="fixed" initial="exact" declaredType="SoedDiscretization" start="2"/>
    <Enumeration name="soed_acceleration" valueReference="18" description="SOED acceleration estimate used by the TDE: z2 ((45) as written) or v1 (default; see documentation)" causality="parameter" variability="fixed" initial="exact" declaredType="SoedAcceleration" start="2"/>
    <Boolean name="predict_held_measurement" valueReference="19" description="outputs read at a new communication point while q still holds the last sample&apos;s value (a Jacobi master reads before it sets) are computed from the controller&apos;s prediction of q; the step always uses q as set" causality="parameter" variability="fixed" initial="exact" start="true"/>
    <Enumeration name="reference" valueReference="20" description="reference trajectory: paper or external" causality="parameter" variability="fixed" initial="exact" declaredType="Reference" start="1"/>
    <Enumeration name="detection" valueReference="21" description="fault detection test: torque (default, fixed thresholds), adaptive (widened where the command changes fast) or acceleration (the paper&apos;s (30))" causality="parameter" variability="fixed" initial="exact" declaredType="Detection" start="1"/>
    <Float64 name="omega" valueReference="22" description="frequency of the paper trajectory; pi/5 reads the printed t/5pi as (t/5) pi, 1/(5 pi) is the other reading" causality="parameter" variability="fixed" initial="exact" declaredType="rad/s" start="0.6283185307179586"/>
    <Float64 name="threshold" valueReference="23" description="element i: threshold H_th on |residual[i]| (detection = acceleration); from a fault-free run with a margin" causality="parameter" variability="tunable" initial="exact" declaredType="rad/s2" start="2.0 2.0 5.0">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="torque_threshold" valueReference="24" description="element i: threshold on |fault_estimate[i]| (detection = torque and adaptive), at any step; from fault-free runs with a margin" causality="parameter" variability="tunable" initial="exact" declaredType="N.m" start="3.0 5.0 5.0">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="l" valueReference="25" description="NFTSM exponent numerator l (odd, 1 &lt; l/p &lt; 2); section V: 9" causality="parameter" variability="fixed" initial="exact" start="9.0"/>
    <Float64 name="p" valueReference="26" description="NFTSM exponent denominator p (odd); section V: 7" causality="parameter" variability="fixed" initial="exact" start="7.0"/>
    <Float64 name="phi" valueReference="27" description="NFTSM exponent phi (&gt; l/p); section V: 1.5" causality="parameter" variability="fixed" initial="exact" start="1.5"/>
    <Float64 name="sigma1" valueReference="28" description="NFTSM gain sigma1 (times identity); section V: 0.8" causality="parameter" variability="tunable" initial="exact" start="0.8"/>
    <Float64 name="sigma2" valueReference="29" description="NFTSM gain sigma2 (times identity); section V: 1" causality="parameter" variability="tunable" initial="exact" start="1.0"/>
    <Float64 name="ntsm_k" valueReference="30" description="NTSM gain k of (10b); not in the paper: 1, so that NTSM is NFTSM without its sigma1 term" causality="parameter" variability="tunable" initial="exact" start="1.0"/>
    <Float64 name="ntsm_a" valueReference="31" description="NTSM exponent a of (10b), 1 &lt; a &lt; 2; not in the paper: l/p = 9/7" causality="parameter" variability="fixed" initial="exact" start="1.2857142857142858"/>
    <Float64 name="ftsm_k1" valueReference="32" description="FTSM gain k1 of (11); not in the paper: 1" causality="parameter" variability="tunable" initial="exact" start="1.0"/>
    <Float64 name="ftsm_a1" valueReference="33" description="FTSM exponent a1 of (11), &gt;= 1; not in the paper: 1" causality="parameter" variability="fixed" initial="exact" start="1.0"/>
    <Float64 name="ftsm_k2" valueReference="34" description="FTSM gain k2 of (11); not in the paper: 1" causality="parameter" variability="tunable" initial="exact" start="1.0"/>
    <Float64 name="ftsm_a2" valueReference="35" description="FTSM exponent a2 of (11), 0 &lt; a2 &lt; 1; not in the paper: p/l = 7/9" causality="parameter" variability="fixed" initial="exact" start="0.7777777777777778"/>
    <Float64 name="k1" valueReference="36" description="continuous reaching law (39) gain k1; section V: 7" causality="parameter" variability="tunable" initial="exact" start="7.0"/>
    <Float64 name="k2" valueReference="37" description="continuous reaching law (39) gain k2; section V: 7" causality="parameter" variability="tunable" initial="exact" start="7.0"/>
    <Float64 name="nu" valueReference="38" description="continuous reaching law (39) exponent nu, 0 &lt; nu &lt; 1; not in the paper: 0.5" causality="parameter" variability="tunable" initial="exact" start="0.5"/>
    <Float64 name="K1" valueReference="39" description="super-twisting gain K1 of (41); section V: 5" causality="parameter" variability="tunable" initial="exact" start="5.0"/>
    <Float64 name="K2" valueReference="40" description="super-twisting gain K2 of (41); section V: 6" causality="parameter" variability="tunable" initial="exact" start="6.0"/>
    <Float64 name="eta" valueReference="41" description="eta of the AFTC sign law gain eta + epsilon_bar (37); not in the paper: 0.1" causality="parameter" variability="tunable" initial="exact" start="0.1"/>
    <Float64 name="epsilon_bar" valueReference="42" description="bound epsilon_bar of the TDE error; not in the paper: 0.3, so that K1 = 5, K2 = 6 satisfy the gain rule (42)" causality="parameter" variability="tunable" initial="exact" start="0.3"/>
    <Float64 name="pftc_gain" valueReference="43" description="PFTC sign law gain delta + eta of (18), a bound of the uncertainty plus fault; not in the paper: 6" causality="parameter" variability="tunable" initial="exact" start="6.0"/>
    <Float64 name="sigmoid_gain" valueReference="44" description="sigmoid reaching law (40) gain; section V: rho + eta = 6" causality="parameter" variability="tunable" initial="exact" start="6.0"/>
    <Float64 name="b" valueReference="45" description="sigmoid reaching law (40) slope b; section V: 1000" causality="parameter" variability="tunable" initial="exact" start="1000.0"/>
    <Float64 name="Kp" valueReference="46" description="CTC position gain Kp (times identity); section V: 15" causality="parameter" variability="tunable" initial="exact" start="15.0"/>
    <Float64 name="Kv" valueReference="47" description="CTC velocity gain Kv (times identity); section V: 10" causality="parameter" variability="tunable" initial="exact" start="10.0"/>
    <Float64 name="lambda1" valueReference="48" description="SOED (45) gain lambda1; printed 5, default 3 C^(1/3) with C = 2000 rad/s3 (see documentation)" causality="parameter" variability="tunable" initial="exact" start="37.8"/>
    <Float64 name="lambda2" valueReference="49" description="SOED (45) gain lambda2; printed 5, default 1.5 C^(1/2) with C = 2000 rad/s3" causality="parameter" variability="tunable" initial="exact" start="67.08"/>
    <Float64 name="lambda3" valueReference="50" description="SOED (45) gain lambda3; printed 5, default 1.1 C with C = 2000 rad/s3" causality="parameter" variability="tunable" initial="exact" start="2200.0"/>
    <Float64 name="filter_time" valueReference="51" description="time constant T_f of the residual low-pass filter (48), also the TDE&apos;s compensation; not in the paper: 10 ms (see documentation)" causality="parameter" variability="tunable" initial="exact" declaredType="s" start="0.01"/>
    <Float64 name="detection_hysteresis" valueReference="52" description="a raised fault_detected[i] drops only when its residual, averaged over 5 filter times since it was raised, falls below (1 - detection_hysteresis) x its threshold, 0 &lt;= h &lt; 1; 0 is (30) as written (no memory); not in the paper: 0.2, so that the flag neither flickers while a fault&apos;s residual rises through the threshold nor drops with the loop&apos;s sample-to-sample chatter at long steps" causality="parameter" variability="tunable" initial="exact" start="0.2"/>
    <Float64 name="q_resolution" valueReference="53" description="quantum of the measured angles q (an encoder&apos;s 2 pi / counts), 0 = ideal angles, &gt;= 0; set it equal to the plant&apos;s encoder_resolution; when &gt; 0 the TDE residual is computed in integrated form from the angles, the thresholds widen by the quantum&apos;s bound and the differentiator&apos;s gains are tuned to the quantum (see documentation); also used by detection = adaptive" causality="parameter" variability="fixed" initial="exact" declaredType="rad" start="0.0"/>
    <Float64 name="threshold_widening" valueReference="54" description="detection = adaptive: gain on the held change of the command without its TDE term plus the differentiator&apos;s disagreement with the chord velocity (see documentation); not in the paper" causality="parameter" variability="fixed" initial="exact" start="0.3"/>
    <Float64 name="detection_filter_time" valueReference="55" description="detection = adaptive: time constant of the detection&apos;s own low-pass of the TDE residual (filter_time serves the control); at least one sampling interval; not in the paper (see documentation)" causality="parameter" variability="fixed" initial="exact" declaredType="s" start="0.05"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="6" dependencies="1 2 3 4 5" dependenciesKind="dependent dependent dependent dependent dependent"/>
    <Output valueReference="7" dependencies="1 2" dependenciesKind="dependent dependent"/>
    <Output valueReference="8" dependencies="1 2" dependenciesKind="dependent dependent"/>
    <Output valueReference="9" dependencies="1 2" dependenciesKind="dependent dependent"/>
    <Output valueReference="10" dependencies="1 2 3 4 5" dependenciesKind="dependent dependent dependent dependent dependent"/>
    <Output valueReference="11" dependencies="1 3" dependenciesKind="dependent dependent"/>
    <Output valueReference="12" dependencies="1 2 3 4" dependenciesKind="dependent dependent dependent dependent"/>
    <InitialUnknown valueReference="6" dependencies="1 2 3 4 5 13 14 15 16 17 18 19 20 22 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
    <InitialUnknown valueReference="7" dependencies="1 2 13 14 15 16 17 18 19 20 22 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
    <InitialUnknown valueReference="8" dependencies="1 2 13 14 15 16 17 18 19 20 22 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
    <InitialUnknown valueReference="9" dependencies="1 2 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
    <InitialUnknown valueReference="10" dependencies="1 2 3 4 5 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
    <InitialUnknown valueReference="11" dependencies="1 3 19 20 22" dependenciesKind="dependent dependent dependent dependent dependent"/>
    <InitialUnknown valueReference="12" dependencies="1 2 3 4 13 14 15 16 17 18 19 20 22 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
  </ModelStructure>
</fmiModelDescription>
