<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="Contact environment" guid="{373b0bea-8d43-522d-4be2-9e1fd8987680}" description="A wall at x = wall.x pushing back on a tool tip that penetrates it (elastic, Kelvin-Voigt or Hunt-Crossley), with an optional sinusoidal normal disturbance and tangential friction." author="robot-contact co-simulation project" version="0.1.0" license="MIT" generationTool="fmi-export 0.1.0" variableNamingConvention="structured" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="environment" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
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
    <Unit name="rad">
      <BaseUnit rad="1"/>
      <DisplayUnit name="deg" factor="57.29577951308232" offset="0"/>
    </Unit>
    <Unit name="N">
      <BaseUnit kg="1" m="1" s="-2"/>
    </Unit>
    <Unit name="N/s">
      <BaseUnit kg="1" m="1" s="-3"/>
    </Unit>
    <Unit name="N/m">
      <BaseUnit kg="1" s="-2"/>
    </Unit>
    <Unit name="N.s/m">
      <BaseUnit kg="1" s="-1"/>
    </Unit>
    <Unit name="W">
      <BaseUnit kg="1" m="2" s="-3"/>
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
    <ScalarVariable name="tip.x" valueReference="0" description="Tool tip position along the wall normal" causality="input" variability="continuous">
      <Real unit="m" start="0.3649"/>
    </ScalarVariable>
    <ScalarVariable name="tip.y" valueReference="1" description="Tool tip position along the wall" causality="input" variability="continuous">
      <Real unit="m" start="0.3418"/>
    </ScalarVariable>
    <ScalarVariable name="tip.vx" valueReference="2" description="Tool tip velocity along the wall normal" causality="input" variability="continuous">
      <Real unit="m/s" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="tip.vy" valueReference="3" description="Tool tip velocity along the wall" causality="input" variability="continuous">
      <Real unit="m/s" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="force.fx" valueReference="4" description="Normal contact force on the tool, F_x = -(F_n + d) (negative: the wall pushes back)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="force.fy" valueReference="5" description="Tangential friction force on the tool, F_t = -mu (F_n + d) tanh(v_y / v_eps)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="force.normal" valueReference="6" description="Normal force magnitude F_n + d (wall force plus the disturbance where it applies)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="penetration" valueReference="7" description="Penetration delta = tip.x - wall.x (negative: in free space)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="power" valueReference="8" description="Power F . v delivered by the environment to the tool" causality="output" variability="continuous" initial="calculated">
      <Real unit="W"/>
    </ScalarVariable>
    <ScalarVariable name="law.x" valueReference="9" description="Interface model (docs/model.md §11.1): the surface x_s; delta = tip.x - law.x" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="law.c0" valueReference="10" description="Interface model: Fn = max(0, c0 + k delta + d delta_dot) while delta &gt; 0 (0 for the linear walls; Hunt-Crossley's tangent or chord)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="law.k" valueReference="11" description="Interface model: stiffness k of the normal law (wall.k for the linear walls)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N/m"/>
    </ScalarVariable>
    <ScalarVariable name="law.d" valueReference="12" description="Interface model: damping d of the normal law (wall.d for kelvin-voigt)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.s/m"/>
    </ScalarVariable>
    <ScalarVariable name="law.offset" valueReference="13" description="Interface model: the disturbance as offset + offsetRate * t (its tangent at the communication point, absolute time)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="law.offsetRate" valueReference="14" description="Interface model: rate of the disturbance's tangent" causality="output" variability="continuous" initial="calculated">
      <Real unit="N/s"/>
    </ScalarVariable>
    <ScalarVariable name="law.mu" valueReference="15" description="Interface model: friction coefficient of Ft = -mu (Fn + d) tanh(v_y / vEps) on the surface" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="law.vEps" valueReference="16" description="Interface model: velocity scale of the friction law" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="law.horizon" valueReference="17" description="The last communication step: how far ahead the free-space Hunt-Crossley chord looks" causality="local" variability="continuous" initial="calculated">
      <Real unit="s"/>
    </ScalarVariable>
    <ScalarVariable name="wall.x" valueReference="18" description="Position of the wall surface (the wall occupies x &gt; wall.x)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="0.5"/>
    </ScalarVariable>
    <ScalarVariable name="wall.k" valueReference="19" description="Wall stiffness K_env (N/m^n for hunt-crossley)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N/m" min="0" start="1000000"/>
    </ScalarVariable>
    <ScalarVariable name="wall.d" valueReference="20" description="Wall damping D_env of the kelvin-voigt model" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.s/m" min="0" start="100"/>
    </ScalarVariable>
    <ScalarVariable name="wall.n" valueReference="21" description="Hunt-Crossley exponent n (&gt; 0)" causality="parameter" variability="fixed" initial="exact">
      <Real min="0" start="1.5"/>
    </ScalarVariable>
    <ScalarVariable name="wall.lambda" valueReference="22" description="Hunt-Crossley damping lambda (N.s/m^(n+1))" causality="parameter" variability="fixed" initial="exact">
      <Real min="0" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="disturbance.A" valueReference="23" description="Disturbance amplitude A of d(t) = A sin(2 pi t / T + phi) + B" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N" start="10"/>
    </ScalarVariable>
    <ScalarVariable name="disturbance.B" valueReference="24" description="Disturbance offset B" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N" start="50"/>
    </ScalarVariable>
    <ScalarVariable name="disturbance.T" valueReference="25" description="Disturbance period T (&gt; 0)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0" start="22"/>
    </ScalarVariable>
    <ScalarVariable name="disturbance.phi" valueReference="26" description="Disturbance phase phi" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" displayUnit="deg" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="friction.mu" valueReference="27" description="Tangential friction coefficient mu (0: frictionless wall)" causality="parameter" variability="fixed" initial="exact">
      <Real min="0" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="friction.vEps" valueReference="28" description="Velocity scale v_eps of the tanh friction law (&gt; 0)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s" min="0" start="0.001"/>
    </ScalarVariable>
    <ScalarVariable name="wall.model" valueReference="0" description="Normal contact law (0 = none, 1 = elastic, 2 = kelvin-voigt, 3 = hunt-crossley)" causality="parameter" variability="fixed" initial="exact">
      <Integer min="0" max="3" start="2"/>
    </ScalarVariable>
    <ScalarVariable name="disturbance.gating" valueReference="1" description="Where the disturbance acts (0 = only while in contact, 1 = always)" causality="parameter" variability="fixed" initial="exact">
      <Integer min="0" max="1" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="inContact" valueReference="0" description="True while the tip penetrates the wall (penetration &gt; 0)" causality="output" variability="discrete" initial="calculated">
      <Boolean/>
    </ScalarVariable>
    <ScalarVariable name="law.valid" valueReference="1" description="Interface model: true, the law.* signals model the normal law (connect to robot.law.valid)" causality="output" variability="discrete" initial="calculated">
      <Boolean/>
    </ScalarVariable>
    <ScalarVariable name="law.offsetGated" valueReference="2" description="Interface model: the disturbance acts only while delta &gt; 0" causality="output" variability="discrete" initial="calculated">
      <Boolean/>
    </ScalarVariable>
    <ScalarVariable name="disturbance.enabled" valueReference="3" description="Switches the normal disturbance d(t) of the variable-environment scenarios on" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="false"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="5" dependencies="1 3"/>
      <Unknown index="6" dependencies="1 3 4"/>
      <Unknown index="7" dependencies="1 3"/>
      <Unknown index="8" dependencies="1"/>
      <Unknown index="9" dependencies="1 3 4"/>
      <Unknown index="10" dependencies=""/>
      <Unknown index="11" dependencies="1 3"/>
      <Unknown index="12" dependencies="1 3"/>
      <Unknown index="13" dependencies="1 3"/>
      <Unknown index="14" dependencies=""/>
      <Unknown index="15" dependencies=""/>
      <Unknown index="16" dependencies=""/>
      <Unknown index="17" dependencies=""/>
      <Unknown index="32" dependencies="1"/>
      <Unknown index="33" dependencies=""/>
      <Unknown index="34" dependencies=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="5" dependencies="1 3 19 20 21 22 23 24 25 26 27 28 29 30 31 35"/>
      <Unknown index="6" dependencies="1 3 4 19 20 21 22 23 24 25 26 27 28 29 30 31 35"/>
      <Unknown index="7" dependencies="1 3 19 20 21 22 23 24 25 26 27 28 29 30 31 35"/>
      <Unknown index="8" dependencies="1 19 20 21 22 23 24 25 26 27 28 29 30 31 35"/>
      <Unknown index="9" dependencies="1 3 4 19 20 21 22 23 24 25 26 27 28 29 30 31 35"/>
      <Unknown index="10" dependencies="19 20 21 22 23 24 25 26 27 28 29 30 31 35"/>
      <Unknown index="11" dependencies="1 3 19 20 21 22 23 24 25 26 27 28 29 30 31 35"/>
      <Unknown index="12" dependencies="1 3 19 20 21 22 23 24 25 26 27 28 29 30 31 35"/>
      <Unknown index="13" dependencies="1 3 19 20 21 22 23 24 25 26 27 28 29 30 31 35"/>
      <Unknown index="14" dependencies="19 20 21 22 23 24 25 26 27 28 29 30 31 35"/>
      <Unknown index="15" dependencies="19 20 21 22 23 24 25 26 27 28 29 30 31 35"/>
      <Unknown index="16" dependencies="19 20 21 22 23 24 25 26 27 28 29 30 31 35"/>
      <Unknown index="17" dependencies="19 20 21 22 23 24 25 26 27 28 29 30 31 35"/>
      <Unknown index="32" dependencies="1 19 20 21 22 23 24 25 26 27 28 29 30 31 35"/>
      <Unknown index="33" dependencies="19 20 21 22 23 24 25 26 27 28 29 30 31 35"/>
      <Unknown index="34" dependencies="19 20 21 22 23 24 25 26 27 28 29 30 31 35"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
