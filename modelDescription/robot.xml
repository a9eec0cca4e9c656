<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="Two-link robot arm with passive compliant tool" guid="{43013d57-1c6b-41e0-356a-689c391944c9}" description="A 2-DOF planar arm in a vertical plane carrying a tool that is rigid, spring-mounted or spring-damper-mounted along the wall normal; outputs joint states, tip motion and the measured interaction force." author="robot-contact co-simulation project" version="0.1.0" license="MIT" generationTool="fmi-export 0.1.0" variableNamingConvention="structured" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="robot" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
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
    <Unit name="N/m">
      <BaseUnit kg="1" s="-2"/>
    </Unit>
    <Unit name="N.s/m">
      <BaseUnit kg="1" s="-1"/>
    </Unit>
    <Unit name="N.m.s/rad">
      <BaseUnit kg="1" m="2" s="-1" rad="-1"/>
    </Unit>
    <Unit name="J">
      <BaseUnit kg="1" m="2" s="-2"/>
    </Unit>
  </UnitDefinitions>
  <LogCategories>
    <Category name="logStatusWarning" description="Messages of calls that return fmi2Warning"/>
    <Category name="logStatusDiscard" description="Messages of calls that return fmi2Discard"/>
    <Category name="logStatusError" description="Messages of calls that return fmi2Error"/>
    <Category name="logStatusFatal" description="Messages of calls that return fmi2Fatal"/>
    <Category name="logAll" description="Every message, including information on each call"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="2" stepSize="1e-5"/>
  <ModelVariables>
    <ScalarVariable name="tau1" valueReference="0" description="Commanded torque of joint 1" causality="input" variability="continuous">
      <Real unit="N.m" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="tau2" valueReference="1" description="Commanded torque of joint 2" causality="input" variability="continuous">
      <Real unit="N.m" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="contact.fx" valueReference="2" description="Contact force F on the tool tip, x (from the environment; negative when the wall pushes back)" causality="input" variability="continuous">
      <Real unit="N" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="contact.fy" valueReference="3" description="Contact force F on the tool tip, y" causality="input" variability="continuous">
      <Real unit="N" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="disturbance.tau1" valueReference="4" description="Joint disturbance torque tau_d of joint 1 (the paper's Eq. 1)" causality="input" variability="continuous">
      <Real unit="N.m" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="disturbance.tau2" valueReference="5" description="Joint disturbance torque tau_d of joint 2" causality="input" variability="continuous">
      <Real unit="N.m" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="q1" valueReference="6" description="Joint 1 angle, from +x" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <ScalarVariable name="q2" valueReference="7" description="Joint 2 angle, relative to link 1" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <ScalarVariable name="qd1" valueReference="8" description="Joint 1 velocity" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s" displayUnit="deg/s"/>
    </ScalarVariable>
    <ScalarVariable name="qd2" valueReference="9" description="Joint 2 velocity" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s" displayUnit="deg/s"/>
    </ScalarVariable>
    <ScalarVariable name="tip.x" valueReference="10" description="Tool tip position x (wall normal): T = W(q) - (s, 0)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="tip.y" valueReference="11" description="Tool tip position y (along the wall)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="tip.vx" valueReference="12" description="Tool tip velocity x" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="tip.vy" valueReference="13" description="Tool tip velocity y" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="sensor.fx" valueReference="14" description="Measured interaction force f on the environment, x (pushing the wall gives fx &gt; 0)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="sensor.fy" valueReference="15" description="Measured interaction force f on the environment, y" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="passive.s" valueReference="16" description="Compression s of the passive element (0 for the rigid tool)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m" displayUnit="mm"/>
    </ScalarVariable>
    <ScalarVariable name="passive.sd" valueReference="17" description="Compression rate of the passive element" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="applied.tau1" valueReference="18" description="Torque applied at joint 1 after the actuator limit" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="applied.tau2" valueReference="19" description="Torque applied at joint 2 after the actuator limit" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="energy.kinetic" valueReference="20" description="Kinetic energy of arm and tool" causality="output" variability="continuous" initial="calculated">
      <Real unit="J"/>
    </ScalarVariable>
    <ScalarVariable name="energy.potential" valueReference="21" description="Potential energy: gravity of links and tool, the passive spring and end stops" causality="output" variability="continuous" initial="calculated">
      <Real unit="J"/>
    </ScalarVariable>
    <ScalarVariable name="L1" valueReference="22" description="Length of link 1 (&gt; 0)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="0" start="0.4"/>
    </ScalarVariable>
    <ScalarVariable name="L2" valueReference="23" description="Length of link 2 (&gt; 0)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="0" start="0.3"/>
    </ScalarVariable>
    <ScalarVariable name="m1" valueReference="24" description="Mass of link 1 (&gt; 0)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg" min="0" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="m2" valueReference="25" description="Mass of link 2 (&gt; 0)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg" min="0" start="0.5"/>
    </ScalarVariable>
    <ScalarVariable name="lc1" valueReference="26" description="Distance of link 1's centre of mass from joint 1 (uniform rod: L1/2)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="0" start="0.2"/>
    </ScalarVariable>
    <ScalarVariable name="lc2" valueReference="27" description="Distance of link 2's centre of mass from joint 2 (uniform rod: L2/2)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="0" start="0.15"/>
    </ScalarVariable>
    <ScalarVariable name="I1" valueReference="28" description="Inertia of link 1 about its centre of mass (uniform rod: m1 L1^2/12)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg.m2" min="0" start="0.013333333333333336"/>
    </ScalarVariable>
    <ScalarVariable name="I2" valueReference="29" description="Inertia of link 2 about its centre of mass (uniform rod: m2 L2^2/12)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg.m2" min="0" start="0.00375"/>
    </ScalarVariable>
    <ScalarVariable name="g" valueReference="30" description="Gravity, acting along -y" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s2" start="9.81"/>
    </ScalarVariable>
    <ScalarVariable name="friction.b1" valueReference="31" description="Viscous friction of joint 1" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m.s/rad" min="0" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="friction.b2" valueReference="32" description="Viscous friction of joint 2" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m.s/rad" min="0" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="friction.fc1" valueReference="33" description="Coulomb friction of joint 1 (smoothed by tanh(qd / friction.vEps))" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m" min="0" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="friction.fc2" valueReference="34" description="Coulomb friction of joint 2" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m" min="0" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="friction.vEps" valueReference="35" description="Velocity scale of the smoothed Coulomb friction (&gt; 0)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" min="0" start="0.001"/>
    </ScalarVariable>
    <ScalarVariable name="tool.mass" valueReference="36" description="Tool mass m_t carried at the tip (&gt; 0 for a compliant tool)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg" min="0" start="0.1"/>
    </ScalarVariable>
    <ScalarVariable name="tool.k" valueReference="37" description="Passive spring stiffness K_p (fixed scenarios 1e3, variable 1e4)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N/m" min="0" start="1000"/>
    </ScalarVariable>
    <ScalarVariable name="tool.d" valueReference="38" description="Passive damper B_p, used by tool.kind = 2 only (fixed scenarios 75, variable 1e3)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.s/m" min="0" start="75"/>
    </ScalarVariable>
    <ScalarVariable name="tool.sMin" valueReference="39" description="Lower stroke limit of the passive element (stiff end stop beyond it; the default is effectively unlimited)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="-1000"/>
    </ScalarVariable>
    <ScalarVariable name="tool.sMax" valueReference="40" description="Upper stroke limit of the passive element" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="1000"/>
    </ScalarVariable>
    <ScalarVariable name="init.q1" valueReference="41" description="Initial joint 1 angle (tip 0.1351 m from the wall)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" displayUnit="deg" start="0.10919"/>
    </ScalarVariable>
    <ScalarVariable name="init.q2" valueReference="42" description="Initial joint 2 angle" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" displayUnit="deg" start="1.570883"/>
    </ScalarVariable>
    <ScalarVariable name="init.qd1" valueReference="43" description="Initial joint 1 velocity" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="init.qd2" valueReference="44" description="Initial joint 2 velocity" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="limits.tau1" valueReference="45" description="Actuator limit |tau1| (0 = no limit)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m" min="0" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="limits.tau2" valueReference="46" description="Actuator limit |tau2| (0 = no limit)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m" min="0" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="solver.maxStep" valueReference="47" description="Longest RK4 substep inside a communication step (&gt; 0)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0" start="1e-5"/>
    </ScalarVariable>
    <ScalarVariable name="tool.kind" valueReference="0" description="End-effector (0 = rigid, 1 = spring, 2 = spring-damper)" causality="parameter" variability="fixed" initial="exact">
      <Integer min="0" max="2" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="sensor.location" valueReference="1" description="Force sensor location (0 = tool tip, 1 = wrist, between flange and passive module)" causality="parameter" variability="fixed" initial="exact">
      <Integer min="0" max="1" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="applied.saturated" valueReference="0" description="True while an actuator limit clips the commanded torque" causality="output" variability="discrete" initial="calculated">
      <Boolean/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="7" dependencies=""/>
      <Unknown index="8" dependencies=""/>
      <Unknown index="9" dependencies=""/>
      <Unknown index="10" dependencies=""/>
      <Unknown index="11" dependencies=""/>
      <Unknown index="12" dependencies=""/>
      <Unknown index="13" dependencies=""/>
      <Unknown index="14" dependencies=""/>
      <Unknown index="15" dependencies="3"/>
      <Unknown index="16" dependencies="4"/>
      <Unknown index="17" dependencies=""/>
      <Unknown index="18" dependencies=""/>
      <Unknown index="19" dependencies="1"/>
      <Unknown index="20" dependencies="2"/>
      <Unknown index="21" dependencies=""/>
      <Unknown index="22" dependencies=""/>
      <Unknown index="51" dependencies="1 2"/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="7" dependencies="23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50"/>
      <Unknown index="8" dependencies="23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50"/>
      <Unknown index="9" dependencies="23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50"/>
      <Unknown index="10" dependencies="23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50"/>
      <Unknown index="11" dependencies="23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50"/>
      <Unknown index="12" dependencies="23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50"/>
      <Unknown index="13" dependencies="23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50"/>
      <Unknown index="14" dependencies="23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50"/>
      <Unknown index="15" dependencies="3 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50"/>
      <Unknown index="16" dependencies="4 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50"/>
      <Unknown index="17" dependencies="23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50"/>
      <Unknown index="18" dependencies="23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50"/>
      <Unknown index="19" dependencies="1 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50"/>
      <Unknown index="20" dependencies="2 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50"/>
      <Unknown index="21" dependencies="23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50"/>
      <Unknown index="22" dependencies="23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50"/>
      <Unknown index="51" dependencies="1 2 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
