<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="Two-link robot arm with passive compliant tool" guid="{b0b45cac-6690-0530-4793-10c575d6feba}" description="A 2-DOF planar arm in a vertical plane carrying a tool that is rigid, spring-mounted or spring-damper-mounted along the wall normal; outputs joint states, tip motion and the measured interaction force." author="robot-contact co-simulation project" version="0.1.0" license="MIT" generationTool="fmi-export 0.1.0" variableNamingConvention="structured" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="robot" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="true" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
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
    <Unit name="N/s">
      <BaseUnit kg="1" m="1" s="-3"/>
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
  <DefaultExperiment startTime="0" stopTime="2" stepSize="0.001"/>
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
    <ScalarVariable name="law.x" valueReference="6" description="Normal-law model (docs/model.md §11.1, from environment.law.x): the surface x_s" causality="input" variability="continuous">
      <Real unit="m" start="0.5"/>
    </ScalarVariable>
    <ScalarVariable name="law.c0" valueReference="7" description="Normal-law model: Fn = max(0, c0 + k delta + d delta_dot) while delta = tip.x - law.x &gt; 0" causality="input" variability="continuous">
      <Real unit="N" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="law.k" valueReference="8" description="Normal-law model: stiffness k (&gt;= 0)" causality="input" variability="continuous">
      <Real unit="N/m" min="0" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="law.d" valueReference="9" description="Normal-law model: damping d (&gt;= 0)" causality="input" variability="continuous">
      <Real unit="N.s/m" min="0" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="law.offset" valueReference="10" description="Normal-law model: disturbance offset + offsetRate * t added to Fn" causality="input" variability="continuous">
      <Real unit="N" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="law.offsetRate" valueReference="11" description="Normal-law model: disturbance rate" causality="input" variability="continuous">
      <Real unit="N/s" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="law.mu" valueReference="12" description="Normal-law model: friction coefficient (&gt;= 0)" causality="input" variability="continuous">
      <Real min="0" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="law.vEps" valueReference="13" description="Normal-law model: velocity scale of the friction tanh (&gt; 0)" causality="input" variability="continuous">
      <Real unit="m/s" min="0" start="0.001"/>
    </ScalarVariable>
    <ScalarVariable name="tau1.c0" valueReference="14" description="Torque model (docs/model.md §11.2, from the controller): tau1 = c0 + sum_j dtau1/dy_j y_j + dtau1/dt t at this FMU's own q, qd, sensor force and time" causality="input" variability="continuous">
      <Real unit="N.m" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="dtau1.dq1" valueReference="15" description="Torque model: d tau1 / d q1" causality="input" variability="continuous">
      <Real unit="N.m/rad" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="dtau1.dq2" valueReference="16" description="Torque model: d tau1 / d q2" causality="input" variability="continuous">
      <Real unit="N.m/rad" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="dtau1.dqd1" valueReference="17" description="Torque model: d tau1 / d qd1" causality="input" variability="continuous">
      <Real unit="N.m.s/rad" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="dtau1.dqd2" valueReference="18" description="Torque model: d tau1 / d qd2" causality="input" variability="continuous">
      <Real unit="N.m.s/rad" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="dtau1.dfx" valueReference="19" description="Torque model: d tau1 / d fx" causality="input" variability="continuous">
      <Real unit="m" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="dtau1.dfy" valueReference="20" description="Torque model: d tau1 / d fy" causality="input" variability="continuous">
      <Real unit="m" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="dtau1.dt" valueReference="21" description="Torque model: d tau1 / d t" causality="input" variability="continuous">
      <Real unit="N.m/s" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="tau2.c0" valueReference="22" description="Torque model: tau2 = c0 + ..." causality="input" variability="continuous">
      <Real unit="N.m" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="dtau2.dq1" valueReference="23" description="Torque model: d tau2 / d q1" causality="input" variability="continuous">
      <Real unit="N.m/rad" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="dtau2.dq2" valueReference="24" description="Torque model: d tau2 / d q2" causality="input" variability="continuous">
      <Real unit="N.m/rad" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="dtau2.dqd1" valueReference="25" description="Torque model: d tau2 / d qd1" causality="input" variability="continuous">
      <Real unit="N.m.s/rad" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="dtau2.dqd2" valueReference="26" description="Torque model: d tau2 / d qd2" causality="input" variability="continuous">
      <Real unit="N.m.s/rad" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="dtau2.dfx" valueReference="27" description="Torque model: d tau2 / d fx" causality="input" variability="continuous">
      <Real unit="m" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="dtau2.dfy" valueReference="28" description="Torque model: d tau2 / d fy" causality="input" variability="continuous">
      <Real unit="m" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="dtau2.dt" valueReference="29" description="Torque model: d tau2 / d t" causality="input" variability="continuous">
      <Real unit="N.m/s" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="q1" valueReference="30" description="Joint 1 angle, from +x" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <ScalarVariable name="q2" valueReference="31" description="Joint 2 angle, relative to link 1" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <ScalarVariable name="qd1" valueReference="32" description="Joint 1 velocity" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s" displayUnit="deg/s"/>
    </ScalarVariable>
    <ScalarVariable name="qd2" valueReference="33" description="Joint 2 velocity" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s" displayUnit="deg/s"/>
    </ScalarVariable>
    <ScalarVariable name="tip.x" valueReference="34" description="Tool tip position x (wall normal): T = W(q) - (s, 0)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="tip.y" valueReference="35" description="Tool tip position y (along the wall)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="tip.vx" valueReference="36" description="Tool tip velocity x" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="tip.vy" valueReference="37" description="Tool tip velocity y" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="sensor.fx" valueReference="38" description="Measured interaction force f on the environment, x (pushing the wall gives fx &gt; 0); from the normal-law model at this FMU's own state while law.valid" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="sensor.fy" valueReference="39" description="Measured interaction force f on the environment, y" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="passive.s" valueReference="40" description="Compression s of the passive element (0 for the rigid tool)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m" displayUnit="mm"/>
    </ScalarVariable>
    <ScalarVariable name="passive.sd" valueReference="41" description="Compression rate of the passive element" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="applied.tau1" valueReference="42" description="Torque applied at joint 1 after the actuator limit and lag (from the torque model at this FMU's own state while torqueModel.valid and there is no lag)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="applied.tau2" valueReference="43" description="Torque applied at joint 2 after the actuator limit and lag" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="energy.kinetic" valueReference="44" description="Kinetic energy of arm and tool" causality="output" variability="continuous" initial="calculated">
      <Real unit="J"/>
    </ScalarVariable>
    <ScalarVariable name="energy.potential" valueReference="45" description="Potential energy: gravity of links and tool, the passive spring and end stops" causality="output" variability="continuous" initial="calculated">
      <Real unit="J"/>
    </ScalarVariable>
    <ScalarVariable name="event.firstOnset" valueReference="46" description="Time of the first contact onset (delta rising through 0) located inside a step with law.valid (the start time while event.onsets = 0)" causality="output" variability="continuous" initial="calculated">
      <Real unit="s"/>
    </ScalarVariable>
    <ScalarVariable name="event.lastOnset" valueReference="47" description="Time of the latest located contact onset (the start time while event.onsets = 0)" causality="output" variability="continuous" initial="calculated">
      <Real unit="s"/>
    </ScalarVariable>
    <ScalarVariable name="event.lastLiftOff" valueReference="48" description="Time of the latest located lift-off (delta falling through 0; the start time while event.liftOffs = 0)" causality="output" variability="continuous" initial="calculated">
      <Real unit="s"/>
    </ScalarVariable>
    <ScalarVariable name="solver.step" valueReference="49" description="The error control's proposal for its next internal step (carried from one communication step to the next)" causality="local" variability="continuous" initial="calculated">
      <Real unit="s"/>
    </ScalarVariable>
    <ScalarVariable name="solver.error" valueReference="50" description="The error estimate of the last accepted internal step, relative to the tolerance (the step control's memory)" causality="local" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="solver.holdUntil" valueReference="51" description="Until when the contact mode is held after its last switch (solver.minDwell)" causality="local" variability="continuous" initial="calculated">
      <Real unit="s"/>
    </ScalarVariable>
    <ScalarVariable name="L1" valueReference="52" description="Length of link 1 (&gt; 0)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="0" start="0.4"/>
    </ScalarVariable>
    <ScalarVariable name="L2" valueReference="53" description="Length of link 2 (&gt; 0)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="0" start="0.3"/>
    </ScalarVariable>
    <ScalarVariable name="m1" valueReference="54" description="Mass of link 1 (&gt; 0)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg" min="0" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="m2" valueReference="55" description="Mass of link 2 (&gt; 0)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg" min="0" start="0.5"/>
    </ScalarVariable>
    <ScalarVariable name="lc1" valueReference="56" description="Distance of link 1's centre of mass from joint 1 (uniform rod: L1/2)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="0" start="0.2"/>
    </ScalarVariable>
    <ScalarVariable name="lc2" valueReference="57" description="Distance of link 2's centre of mass from joint 2 (uniform rod: L2/2)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="0" start="0.15"/>
    </ScalarVariable>
    <ScalarVariable name="I1" valueReference="58" description="Inertia of link 1 about its centre of mass (uniform rod: m1 L1^2/12)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg.m2" min="0" start="0.013333333333333336"/>
    </ScalarVariable>
    <ScalarVariable name="I2" valueReference="59" description="Inertia of link 2 about its centre of mass (uniform rod: m2 L2^2/12)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg.m2" min="0" start="0.00375"/>
    </ScalarVariable>
    <ScalarVariable name="g" valueReference="60" description="Gravity, acting along -y" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s2" start="9.81"/>
    </ScalarVariable>
    <ScalarVariable name="friction.b1" valueReference="61" description="Viscous friction of joint 1" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m.s/rad" min="0" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="friction.b2" valueReference="62" description="Viscous friction of joint 2" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m.s/rad" min="0" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="friction.fc1" valueReference="63" description="Coulomb friction of joint 1 (smoothed by tanh(qd / friction.vEps))" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m" min="0" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="friction.fc2" valueReference="64" description="Coulomb friction of joint 2" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m" min="0" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="friction.vEps" valueReference="65" description="Velocity scale of the smoothed Coulomb friction (&gt; 0)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" min="0" start="0.001"/>
    </ScalarVariable>
    <ScalarVariable name="tool.mass" valueReference="66" description="Tool mass m_t carried at the tip (&gt; 0 for a compliant tool)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg" min="0" start="0.1"/>
    </ScalarVariable>
    <ScalarVariable name="tool.k" valueReference="67" description="Passive spring stiffness K_p (fixed scenarios 1e3, variable 1e4)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N/m" min="0" start="1000"/>
    </ScalarVariable>
    <ScalarVariable name="tool.d" valueReference="68" description="Passive damper B_p, used by tool.kind = 2 only (fixed scenarios 75, variable 1e3)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.s/m" min="0" start="75"/>
    </ScalarVariable>
    <ScalarVariable name="tool.sMin" valueReference="69" description="Lower stroke limit of the passive element (stiff end stop beyond it; the default is effectively unlimited)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="-1000"/>
    </ScalarVariable>
    <ScalarVariable name="tool.sMax" valueReference="70" description="Upper stroke limit of the passive element" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="1000"/>
    </ScalarVariable>
    <ScalarVariable name="init.q1" valueReference="71" description="Initial joint 1 angle (tip 0.1351 m from the wall)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" displayUnit="deg" start="0.10919"/>
    </ScalarVariable>
    <ScalarVariable name="init.q2" valueReference="72" description="Initial joint 2 angle" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" displayUnit="deg" start="1.570883"/>
    </ScalarVariable>
    <ScalarVariable name="init.qd1" valueReference="73" description="Initial joint 1 velocity" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="init.qd2" valueReference="74" description="Initial joint 2 velocity" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="limits.tau1" valueReference="75" description="Actuator limit |tau1| (0 = no limit)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m" min="0" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="limits.tau2" valueReference="76" description="Actuator limit |tau2| (0 = no limit)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m" min="0" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="sensor.bias.fx" valueReference="77" description="Force sensor: constant offset added to sensor.fx" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="sensor.bias.fy" valueReference="78" description="Force sensor: constant offset added to sensor.fy" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="sensor.period" valueReference="79" description="Force sensor: sample period of a sampled sensor (used while sensor.noise.std, sensor.filter.tau or sensor.delay is set; the ideal sensor reads continuously) (&gt; 0)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0" start="0.0001"/>
    </ScalarVariable>
    <ScalarVariable name="sensor.noise.std" valueReference="80" description="Force sensor: standard deviation of the white noise added to each sample of each axis (seeded by sensor.noise.seed; a pure function of the seed and the sample's instant)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N" min="0" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="sensor.filter.tau" valueReference="81" description="Force sensor: time constant of its first-order low-pass filter (0 = none), exact for the samples joined by straight lines" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="sensor.delay" valueReference="82" description="Force sensor: transport delay (0 = none); a fraction of sensor.period interpolates linearly between the samples around it" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="solver.maxStep" valueReference="83" description="Longest RK4 substep inside a communication step with every input held (&gt; 0)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0" start="1e-5"/>
    </ScalarVariable>
    <ScalarVariable name="solver.minDwell" valueReference="84" description="Least time a contact phase is held after a located switch while law.valid (&gt;= 0): a safeguard against switches accumulating without end (a crossing within it switches when it is over)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0" start="1e-7"/>
    </ScalarVariable>
    <ScalarVariable name="contact.restTime" valueReference="85" description="An impact whose contact would last less than this comes to rest on the surface where the free and the contact dynamics both press the tip on (the contact-gated disturbance against the force loop): the Filippov sliding contact, whose measured force is the mix of the two (&gt;= 0; 0 never rests). Longer bounces are located one by one" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0" start="0.0001"/>
    </ScalarVariable>
    <ScalarVariable name="solver.tolerance" valueReference="86" description="Error tolerance of the Dormand-Prince 5(4) steps taken while an interface model is valid or an input derivative is set: the local error of each state is held below tolerance * (1 + |state|) (&gt; 0)" causality="parameter" variability="fixed" initial="exact">
      <Real min="0" start="1e-10"/>
    </ScalarVariable>
    <ScalarVariable name="actuator.lag" valueReference="87" description="Time constant T of the actuators' first-order torque lag (0 = none): the applied torque follows T d(applied.tau)/dt = limited command - applied.tau, starting settled on the first step's command; 0 or &gt;= solver.maxStep" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="actuator.tau1" valueReference="88" description="The lagging actuator's state: the torque it applies at joint 1 (while actuator.lag &gt; 0 and actuator.started)" causality="local" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="actuator.tau2" valueReference="89" description="The lagging actuator's state at joint 2" causality="local" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="tool.kind" valueReference="0" description="End-effector (0 = rigid, 1 = spring, 2 = spring-damper)" causality="parameter" variability="fixed" initial="exact">
      <Integer min="0" max="2" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="sensor.location" valueReference="1" description="Force sensor location (0 = tool tip, 1 = wrist, between flange and passive module)" causality="parameter" variability="fixed" initial="exact">
      <Integer min="0" max="1" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="sensor.noise.seed" valueReference="2" description="Force sensor: seed of the noise (same seed, same numbers)" causality="parameter" variability="fixed" initial="exact">
      <Integer min="0" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="event.onsets" valueReference="3" description="Contact onsets located so far (delta rising through 0 inside a step with law.valid)" causality="output" variability="discrete" initial="calculated">
      <Integer/>
    </ScalarVariable>
    <ScalarVariable name="event.liftOffs" valueReference="4" description="Lift-offs located so far (delta falling through 0)" causality="output" variability="discrete" initial="calculated">
      <Integer/>
    </ScalarVariable>
    <ScalarVariable name="solver.mode" valueReference="5" description="The contact phase the steps hold: 0 free, 1 pushing, 2 clipped, 3 resting on the surface (-1 before the first driven step)" causality="local" variability="discrete" initial="calculated">
      <Integer/>
    </ScalarVariable>
    <ScalarVariable name="solver.maxSteps" valueReference="6" description="The most Dormand-Prince steps one communication step may take; more discard the step (a diverging run then fails in a fraction of a second instead of minutes)" causality="parameter" variability="fixed" initial="exact">
      <Integer min="1" start="100000"/>
    </ScalarVariable>
    <ScalarVariable name="solver.steps" valueReference="7" description="Internal Dormand-Prince steps taken so far (0 while every input is held and RK4 substeps are taken)" causality="output" variability="discrete" initial="calculated">
      <Integer/>
    </ScalarVariable>
    <ScalarVariable name="applied.saturated" valueReference="0" description="True while an actuator limit clips the commanded torque" causality="output" variability="discrete" initial="calculated">
      <Boolean/>
    </ScalarVariable>
    <ScalarVariable name="event.inContact" valueReference="1" description="True while the tip touches the wall in the driven steps: pushing, let go of inside it, or resting on it (false while every input is held)" causality="output" variability="discrete" initial="calculated">
      <Boolean/>
    </ScalarVariable>
    <ScalarVariable name="law.valid" valueReference="2" description="Normal-law model valid (from environment.law.valid): the contact force comes from law.* at this FMU's own state inside its steps; false holds contact.*" causality="input" variability="discrete">
      <Boolean start="false"/>
    </ScalarVariable>
    <ScalarVariable name="law.offsetGated" valueReference="3" description="Normal-law model: the disturbance acts only while delta &gt; 0" causality="input" variability="discrete">
      <Boolean start="true"/>
    </ScalarVariable>
    <ScalarVariable name="torqueModel.valid" valueReference="4" description="Torque model valid (from controller.torqueModel.valid): the torques come from tau&lt;i&gt;.c0 and dtau&lt;i&gt;.* inside the steps; false holds tau1, tau2" causality="input" variability="discrete">
      <Boolean start="false"/>
    </ScalarVariable>
    <ScalarVariable name="actuator.started" valueReference="5" description="Whether the lagging actuator's state was set (on the first step's command; false before the first step)" causality="local" variability="discrete" initial="calculated">
      <Boolean/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="31" dependencies=""/>
      <Unknown index="32" dependencies=""/>
      <Unknown index="33" dependencies=""/>
      <Unknown index="34" dependencies=""/>
      <Unknown index="35" dependencies=""/>
      <Unknown index="36" dependencies=""/>
      <Unknown index="37" dependencies=""/>
      <Unknown index="38" dependencies=""/>
      <Unknown index="39" dependencies="3 7 8 9 10 11 12 101 102"/>
      <Unknown index="40" dependencies="4 7 8 9 10 11 12 13 14 101 102"/>
      <Unknown index="41" dependencies=""/>
      <Unknown index="42" dependencies=""/>
      <Unknown index="43" dependencies="1 2 3 4 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 101 102 103"/>
      <Unknown index="44" dependencies="1 2 3 4 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 101 102 103"/>
      <Unknown index="45" dependencies=""/>
      <Unknown index="46" dependencies=""/>
      <Unknown index="47" dependencies=""/>
      <Unknown index="48" dependencies=""/>
      <Unknown index="49" dependencies=""/>
      <Unknown index="94" dependencies=""/>
      <Unknown index="95" dependencies=""/>
      <Unknown index="98" dependencies=""/>
      <Unknown index="99" dependencies="1 2 3 4 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 101 102 103"/>
      <Unknown index="100" dependencies=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="31" dependencies="53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 91 92 93 97"/>
      <Unknown index="32" dependencies="53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 91 92 93 97"/>
      <Unknown index="33" dependencies="53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 91 92 93 97"/>
      <Unknown index="34" dependencies="53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 91 92 93 97"/>
      <Unknown index="35" dependencies="53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 91 92 93 97"/>
      <Unknown index="36" dependencies="53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 91 92 93 97"/>
      <Unknown index="37" dependencies="53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 91 92 93 97"/>
      <Unknown index="38" dependencies="53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 91 92 93 97"/>
      <Unknown index="39" dependencies="3 7 8 9 10 11 12 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 91 92 93 97 101 102"/>
      <Unknown index="40" dependencies="4 7 8 9 10 11 12 13 14 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 91 92 93 97 101 102"/>
      <Unknown index="41" dependencies="53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 91 92 93 97"/>
      <Unknown index="42" dependencies="53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 91 92 93 97"/>
      <Unknown index="43" dependencies="1 2 3 4 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 91 92 93 97 101 102 103"/>
      <Unknown index="44" dependencies="1 2 3 4 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 91 92 93 97 101 102 103"/>
      <Unknown index="45" dependencies="53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 91 92 93 97"/>
      <Unknown index="46" dependencies="53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 91 92 93 97"/>
      <Unknown index="47" dependencies="53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 91 92 93 97"/>
      <Unknown index="48" dependencies="53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 91 92 93 97"/>
      <Unknown index="49" dependencies="53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 91 92 93 97"/>
      <Unknown index="94" dependencies="53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 91 92 93 97"/>
      <Unknown index="95" dependencies="53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 91 92 93 97"/>
      <Unknown index="98" dependencies="53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 91 92 93 97"/>
      <Unknown index="99" dependencies="1 2 3 4 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 91 92 93 97 101 102 103"/>
      <Unknown index="100" dependencies="53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 91 92 93 97"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
