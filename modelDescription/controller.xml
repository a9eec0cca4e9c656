<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="Hybrid force/position controller" guid="{27cec94e-4dd2-eac9-9e37-1ca64f0297e6}" description="Feedback-linearized hybrid control of a 2-link arm against a wall: double-S position tracking along the wall, force regulation along its normal, damped least squares near singularities." author="robot-contact co-simulation project" version="0.1.0" license="MIT" generationTool="fmi-export 0.1.0" variableNamingConvention="structured" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="controller" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
  <UnitDefinitions>
    <Unit name="s">
      <BaseUnit s="1"/>
    </Unit>
    <Unit name="m">
      <BaseUnit m="1"/>
      <DisplayUnit name="mm" factor="1000" offset="0"/>
    </Unit>
    <Unit name="m/s">
      <BaseUnit m="1" s="-1"/>
      <DisplayUnit name="mm/s" factor="1000" offset="0"/>
    </Unit>
    <Unit name="m/s2">
      <BaseUnit m="1" s="-2"/>
    </Unit>
    <Unit name="m/s3">
      <BaseUnit m="1" s="-3"/>
    </Unit>
    <Unit name="m2">
      <BaseUnit m="2"/>
    </Unit>
    <Unit name="rad">
      <BaseUnit rad="1"/>
      <DisplayUnit name="deg" factor="57.29577951308232" offset="0"/>
    </Unit>
    <Unit name="rad/s">
      <BaseUnit s="-1" rad="1"/>
      <DisplayUnit name="deg/s" factor="57.29577951308232" offset="0"/>
    </Unit>
    <Unit name="kg">
      <BaseUnit kg="1"/>
    </Unit>
    <Unit name="kg.m2">
      <BaseUnit kg="1" m="2"/>
    </Unit>
    <Unit name="N">
      <BaseUnit kg="1" m="1" s="-2"/>
    </Unit>
    <Unit name="N.m">
      <BaseUnit kg="1" m="2" s="-2"/>
    </Unit>
    <Unit name="N.m/s">
      <BaseUnit kg="1" m="2" s="-3"/>
    </Unit>
    <Unit name="N.m/rad">
      <BaseUnit kg="1" m="2" s="-2" rad="-1"/>
    </Unit>
    <Unit name="N/m">
      <BaseUnit kg="1" s="-2"/>
    </Unit>
    <Unit name="N.m.s/rad">
      <BaseUnit kg="1" m="2" s="-1" rad="-1"/>
    </Unit>
    <Unit name="1/s">
      <BaseUnit s="-1"/>
    </Unit>
    <Unit name="1/s2">
      <BaseUnit s="-2"/>
    </Unit>
  </UnitDefinitions>
  <LogCategories>
    <Category name="logStatusWarning" description="Messages of calls that return fmi2Warning"/>
    <Category name="logStatusDiscard" description="Messages of calls that return fmi2Discard"/>
    <Category name="logStatusError" description="Messages of calls that return fmi2Error"/>
    <Category name="logStatusFatal" description="Messages of calls that return fmi2Fatal"/>
    <Category name="logAll" description="Every message, including information on each call"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="2" stepSize="0.001"/>
  <ModelVariables>
    <ScalarVariable name="q1" valueReference="0" description="Measured joint 1 angle (encoder)" causality="input" variability="continuous">
      <Real unit="rad" displayUnit="deg" start="0.10919"/>
    </ScalarVariable>
    <ScalarVariable name="q2" valueReference="1" description="Measured joint 2 angle (encoder)" causality="input" variability="continuous">
      <Real unit="rad" displayUnit="deg" start="1.570883"/>
    </ScalarVariable>
    <ScalarVariable name="qd1" valueReference="2" description="Measured joint 1 velocity" causality="input" variability="continuous">
      <Real unit="rad/s" displayUnit="deg/s" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="qd2" valueReference="3" description="Measured joint 2 velocity" causality="input" variability="continuous">
      <Real unit="rad/s" displayUnit="deg/s" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="force.fx" valueReference="4" description="Measured interaction force f, x (force sensor; pushing the wall gives fx &gt; 0)" causality="input" variability="continuous">
      <Real unit="N" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="force.fy" valueReference="5" description="Measured interaction force f, y" causality="input" variability="continuous">
      <Real unit="N" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="tau1" valueReference="6" description="Joint 1 torque command (after limits.tau1)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="tau2" valueReference="7" description="Joint 2 torque command (after limits.tau2)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="ref.x" valueReference="8" description="Desired normal position x_D = wall.x (reported only: the normal axis is force-controlled)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="ref.y" valueReference="9" description="Desired tangential position y_D(t) (double-S profile)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="ref.vy" valueReference="10" description="Desired tangential velocity" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="ref.ay" valueReference="11" description="Desired tangential acceleration" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="ref.fx" valueReference="12" description="Desired normal force f_D = ref.fN" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="error.x" valueReference="13" description="Normal position error wall.x - x at the wrist estimate W(q)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="error.y" valueReference="14" description="Tangential position error y_D - y at the wrist estimate" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="error.vx" valueReference="15" description="Normal velocity error 0 - xdot at the wrist estimate" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="error.vy" valueReference="16" description="Tangential velocity error ydot_D - ydot at the wrist estimate" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="error.fx" valueReference="17" description="Normal force error f_D - fx" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="error.fy" valueReference="18" description="Tangential force error 0 - fy" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="command.ax" valueReference="19" description="Task command a_x of the normal force law (Eq. 24)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="command.ay" valueReference="20" description="Task command a_y of the tangential position law (Eq. 16)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="taskForce.fx" valueReference="21" description="Task-space force J^-T tau, x" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="taskForce.fy" valueReference="22" description="Task-space force J^-T tau, y (the paper's tangential 'force')" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="tau1.c0" valueReference="23" description="Torque model (docs/model.md §11.2): tau1 = c0 + sum_j dtau1/dy_j y_j + dtau1/dt t, y = (q1, q2, qd1, qd2, fx, fy), absolute time t; the limit where tau1 is clipped" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="dtau1.dq1" valueReference="24" description="Torque model: d tau1 / d q1 (0 where tau1 is clipped)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m/rad"/>
    </ScalarVariable>
    <ScalarVariable name="dtau1.dq2" valueReference="25" description="Torque model: d tau1 / d q2" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m/rad"/>
    </ScalarVariable>
    <ScalarVariable name="dtau1.dqd1" valueReference="26" description="Torque model: d tau1 / d qd1" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m.s/rad"/>
    </ScalarVariable>
    <ScalarVariable name="dtau1.dqd2" valueReference="27" description="Torque model: d tau1 / d qd2" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m.s/rad"/>
    </ScalarVariable>
    <ScalarVariable name="dtau1.dfx" valueReference="28" description="Torque model: d tau1 / d fx" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="dtau1.dfy" valueReference="29" description="Torque model: d tau1 / d fy" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="dtau1.dt" valueReference="30" description="Torque model: d tau1 / d t (the tangential reference and the force-rate filter)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m/s"/>
    </ScalarVariable>
    <ScalarVariable name="tau2.c0" valueReference="31" description="Torque model: tau2 = c0 + sum_j dtau2/dy_j y_j + dtau2/dt t" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="dtau2.dq1" valueReference="32" description="Torque model: d tau2 / d q1 (0 where tau2 is clipped)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m/rad"/>
    </ScalarVariable>
    <ScalarVariable name="dtau2.dq2" valueReference="33" description="Torque model: d tau2 / d q2" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m/rad"/>
    </ScalarVariable>
    <ScalarVariable name="dtau2.dqd1" valueReference="34" description="Torque model: d tau2 / d qd1" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m.s/rad"/>
    </ScalarVariable>
    <ScalarVariable name="dtau2.dqd2" valueReference="35" description="Torque model: d tau2 / d qd2" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m.s/rad"/>
    </ScalarVariable>
    <ScalarVariable name="dtau2.dfx" valueReference="36" description="Torque model: d tau2 / d fx" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="dtau2.dfy" valueReference="37" description="Torque model: d tau2 / d fy" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="dtau2.dt" valueReference="38" description="Torque model: d tau2 / d t" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m/s"/>
    </ScalarVariable>
    <ScalarVariable name="sample.tau1" valueReference="39" description="Sampled controller: joint 1 torque held since the last sample" causality="local" variability="discrete" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="sample.tau2" valueReference="40" description="Sampled controller: joint 2 torque held since the last sample" causality="local" variability="discrete" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="sample.next" valueReference="41" description="Sampled controller: index k of the next sample instant k * sample.period" causality="local" variability="discrete" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="forceRate.filterState" valueReference="42" description="Memory of the low-pass filter of the measured force (forceRate.source = 1)" causality="local" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="gain.kTP" valueReference="43" description="Tangential position gain k_TP" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s2" min="0" start="1000"/>
    </ScalarVariable>
    <ScalarVariable name="gain.kTV" valueReference="44" description="Tangential velocity gain k_TV" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s" min="0" start="100"/>
    </ScalarVariable>
    <ScalarVariable name="gain.kNP" valueReference="45" description="Normal force gain k_NP (fixed set 1e7; published variable set 10)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s2" min="0" start="1e7"/>
    </ScalarVariable>
    <ScalarVariable name="gain.kNV" valueReference="46" description="Normal force-rate gain k_NV (fixed set 1e3; published variable set 0.01)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s" min="0" start="1000"/>
    </ScalarVariable>
    <ScalarVariable name="kEnv" valueReference="47" description="The controller's estimate of the wall stiffness (&gt; 0)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N/m" min="0" start="1000000"/>
    </ScalarVariable>
    <ScalarVariable name="forceRate.tau" valueReference="48" description="Time constant of the measured-force derivative filter (&gt; 0)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0" start="0.001"/>
    </ScalarVariable>
    <ScalarVariable name="ref.fN" valueReference="49" description="Desired normal force f_D" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N" start="10"/>
    </ScalarVariable>
    <ScalarVariable name="wall.x" valueReference="50" description="Wall position x_D, reported as ref.x" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="0.5"/>
    </ScalarVariable>
    <ScalarVariable name="traj.y0" valueReference="51" description="Start of the tangential double-S profile" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="traj.y1" valueReference="52" description="End of the tangential double-S profile" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="0.45"/>
    </ScalarVariable>
    <ScalarVariable name="traj.vmax" valueReference="53" description="Velocity limit of the profile (&gt; 0)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s" min="0" start="0.04"/>
    </ScalarVariable>
    <ScalarVariable name="traj.amax" valueReference="54" description="Acceleration limit of the profile (&gt; 0)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s2" min="0" start="0.01"/>
    </ScalarVariable>
    <ScalarVariable name="traj.jmax" valueReference="55" description="Jerk limit of the profile (&gt; 0)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s3" min="0" start="0.005"/>
    </ScalarVariable>
    <ScalarVariable name="traj.tStart" valueReference="56" description="Start time of the profile" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="dls.threshold" valueReference="57" description="|det J| below which damped least squares replaces the inverse" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m2" min="0" start="0.001"/>
    </ScalarVariable>
    <ScalarVariable name="dls.lambda" valueReference="58" description="Damping lambda of the damped least-squares inverse (&gt; 0)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="0" start="0.01"/>
    </ScalarVariable>
    <ScalarVariable name="model.L1" valueReference="59" description="Controller model: length of link 1 (&gt; 0)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="0" start="0.4"/>
    </ScalarVariable>
    <ScalarVariable name="model.L2" valueReference="60" description="Controller model: length of link 2 (&gt; 0)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="0" start="0.3"/>
    </ScalarVariable>
    <ScalarVariable name="model.m1" valueReference="61" description="Controller model: mass of link 1 (&gt; 0)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg" min="0" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="model.m2" valueReference="62" description="Controller model: mass of link 2 (&gt; 0)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg" min="0" start="0.5"/>
    </ScalarVariable>
    <ScalarVariable name="model.lc1" valueReference="63" description="Controller model: centre of mass of link 1" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="0" start="0.2"/>
    </ScalarVariable>
    <ScalarVariable name="model.lc2" valueReference="64" description="Controller model: centre of mass of link 2" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="0" start="0.15"/>
    </ScalarVariable>
    <ScalarVariable name="model.I1" valueReference="65" description="Controller model: inertia of link 1" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg.m2" min="0" start="0.013333333333333336"/>
    </ScalarVariable>
    <ScalarVariable name="model.I2" valueReference="66" description="Controller model: inertia of link 2" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg.m2" min="0" start="0.00375"/>
    </ScalarVariable>
    <ScalarVariable name="model.g" valueReference="67" description="Controller model: gravity along -y" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s2" start="9.81"/>
    </ScalarVariable>
    <ScalarVariable name="model.toolMass" valueReference="68" description="Controller model: tool mass, lumped at the wrist" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg" min="0" start="0.1"/>
    </ScalarVariable>
    <ScalarVariable name="sample.period" valueReference="69" description="Sample period of a digital controller: the torques are computed at the instants k * sample.period from the inputs of the communication point and held in between, and torqueModel.valid is false (a held torque has no sensitivities); 0 = continuous. Exact when the communication step divides it" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="limits.tau1" valueReference="70" description="Torque limit |tau1| of the command (0 = no limit)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m" min="0" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="limits.tau2" valueReference="71" description="Torque limit |tau2| of the command (0 = no limit)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m" min="0" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="forceRate.source" valueReference="0" description="Force rate used by the normal law (0 = model: kEnv * xdot (Eq. 20 differentiated), 1 = measured: filtered derivative of force.fx)" causality="parameter" variability="fixed" initial="exact">
      <Integer min="0" max="1" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="singular" valueReference="0" description="True while |det J| &lt; dls.threshold and damped least squares is used" causality="output" variability="discrete" initial="calculated">
      <Boolean/>
    </ScalarVariable>
    <ScalarVariable name="torqueModel.valid" valueReference="1" description="Torque model: true, tau&lt;i&gt;.c0 and dtau&lt;i&gt;.* model the torques (connect to robot.torqueModel.valid)" causality="output" variability="discrete" initial="calculated">
      <Boolean/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="7" dependencies="1 2 3 4 5 6"/>
      <Unknown index="8" dependencies="1 2 3 4 5 6"/>
      <Unknown index="9" dependencies=""/>
      <Unknown index="10" dependencies=""/>
      <Unknown index="11" dependencies=""/>
      <Unknown index="12" dependencies=""/>
      <Unknown index="13" dependencies=""/>
      <Unknown index="14" dependencies="1 2"/>
      <Unknown index="15" dependencies="1 2"/>
      <Unknown index="16" dependencies="1 2 3 4"/>
      <Unknown index="17" dependencies="1 2 3 4"/>
      <Unknown index="18" dependencies="5"/>
      <Unknown index="19" dependencies="6"/>
      <Unknown index="20" dependencies="1 2 3 4 5"/>
      <Unknown index="21" dependencies="1 2 3 4"/>
      <Unknown index="22" dependencies="1 2 3 4 5 6"/>
      <Unknown index="23" dependencies="1 2 3 4 5 6"/>
      <Unknown index="24" dependencies="1 2 3 4 5 6"/>
      <Unknown index="25" dependencies="1 2 3 4 5 6"/>
      <Unknown index="26" dependencies="1 2 3 4 5 6"/>
      <Unknown index="27" dependencies="1 2 3 4 5 6"/>
      <Unknown index="28" dependencies="1 2 3 4 5 6"/>
      <Unknown index="29" dependencies="1 2 3 4 5 6"/>
      <Unknown index="30" dependencies="1 2 3 4 5 6"/>
      <Unknown index="31" dependencies="1 2 3 4 5 6"/>
      <Unknown index="32" dependencies="1 2 3 4 5 6"/>
      <Unknown index="33" dependencies="1 2 3 4 5 6"/>
      <Unknown index="34" dependencies="1 2 3 4 5 6"/>
      <Unknown index="35" dependencies="1 2 3 4 5 6"/>
      <Unknown index="36" dependencies="1 2 3 4 5 6"/>
      <Unknown index="37" dependencies="1 2 3 4 5 6"/>
      <Unknown index="38" dependencies="1 2 3 4 5 6"/>
      <Unknown index="39" dependencies="1 2 3 4 5 6"/>
      <Unknown index="74" dependencies="1 2"/>
      <Unknown index="75" dependencies=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="7" dependencies="1 2 3 4 5 6 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73"/>
      <Unknown index="8" dependencies="1 2 3 4 5 6 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73"/>
      <Unknown index="9" dependencies="44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73"/>
      <Unknown index="10" dependencies="44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73"/>
      <Unknown index="11" dependencies="44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73"/>
      <Unknown index="12" dependencies="44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73"/>
      <Unknown index="13" dependencies="44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73"/>
      <Unknown index="14" dependencies="1 2 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73"/>
      <Unknown index="15" dependencies="1 2 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73"/>
      <Unknown index="16" dependencies="1 2 3 4 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73"/>
      <Unknown index="17" dependencies="1 2 3 4 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73"/>
      <Unknown index="18" dependencies="5 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73"/>
      <Unknown index="19" dependencies="6 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73"/>
      <Unknown index="20" dependencies="1 2 3 4 5 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73"/>
      <Unknown index="21" dependencies="1 2 3 4 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73"/>
      <Unknown index="22" dependencies="1 2 3 4 5 6 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73"/>
      <Unknown index="23" dependencies="1 2 3 4 5 6 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73"/>
      <Unknown index="24" dependencies="1 2 3 4 5 6 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73"/>
      <Unknown index="25" dependencies="1 2 3 4 5 6 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73"/>
      <Unknown index="26" dependencies="1 2 3 4 5 6 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73"/>
      <Unknown index="27" dependencies="1 2 3 4 5 6 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73"/>
      <Unknown index="28" dependencies="1 2 3 4 5 6 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73"/>
      <Unknown index="29" dependencies="1 2 3 4 5 6 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73"/>
      <Unknown index="30" dependencies="1 2 3 4 5 6 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73"/>
      <Unknown index="31" dependencies="1 2 3 4 5 6 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73"/>
      <Unknown index="32" dependencies="1 2 3 4 5 6 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73"/>
      <Unknown index="33" dependencies="1 2 3 4 5 6 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73"/>
      <Unknown index="34" dependencies="1 2 3 4 5 6 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73"/>
      <Unknown index="35" dependencies="1 2 3 4 5 6 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73"/>
      <Unknown index="36" dependencies="1 2 3 4 5 6 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73"/>
      <Unknown index="37" dependencies="1 2 3 4 5 6 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73"/>
      <Unknown index="38" dependencies="1 2 3 4 5 6 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73"/>
      <Unknown index="39" dependencies="1 2 3 4 5 6 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73"/>
      <Unknown index="74" dependencies="1 2 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73"/>
      <Unknown index="75" dependencies="44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
