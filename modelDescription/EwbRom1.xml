<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="EwbRom1" guid="{f6f03c67-c39d-3889-0178-c802309c6704}" description="EWB reduced-order model, case 1 of Che Hasan et al. 2023 (order 4): neglects motor inductance (L_m)" version="0.2.0" generationTool="ewb 0.2.0" variableNamingConvention="flat" numberOfEventIndicators="1">
  <ModelExchange modelIdentifier="EwbRom1" needsExecutionTool="false" completedIntegratorStepNotNeeded="true" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="true"/>
  <CoSimulation modelIdentifier="EwbRom1" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="true" maxOutputDerivativeOrder="1" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="true"/>
  <UnitDefinitions>
    <Unit name="V">
      <BaseUnit kg="1" m="2" s="-3" A="-1"/>
    </Unit>
    <Unit name="N">
      <BaseUnit kg="1" m="1" s="-2"/>
      <DisplayUnit name="kN" factor="0.001"/>
    </Unit>
    <Unit name="N.m">
      <BaseUnit kg="1" m="2" s="-2"/>
    </Unit>
    <Unit name="m">
      <BaseUnit m="1"/>
      <DisplayUnit name="mm" factor="1000"/>
    </Unit>
    <Unit name="m/s">
      <BaseUnit m="1" s="-1"/>
      <DisplayUnit name="mm/s" factor="1000"/>
    </Unit>
    <Unit name="rad">
      <BaseUnit rad="1"/>
      <DisplayUnit name="deg" factor="57.29577951308232"/>
    </Unit>
    <Unit name="rad/s">
      <BaseUnit s="-1" rad="1"/>
      <DisplayUnit name="rpm" factor="9.549296585513721"/>
    </Unit>
    <Unit name="A">
      <BaseUnit A="1"/>
    </Unit>
    <Unit name="Ohm">
      <BaseUnit kg="1" m="2" s="-3" A="-2"/>
    </Unit>
    <Unit name="H">
      <BaseUnit kg="1" m="2" s="-2" A="-2"/>
      <DisplayUnit name="mH" factor="1000"/>
    </Unit>
    <Unit name="V.s/rad">
      <BaseUnit kg="1" m="2" s="-2" A="-1" rad="-1"/>
    </Unit>
    <Unit name="N.m/A">
      <BaseUnit kg="1" m="2" s="-2" A="-1"/>
    </Unit>
    <Unit name="kg.m2">
      <BaseUnit kg="1" m="2"/>
    </Unit>
    <Unit name="N.m.s/rad">
      <BaseUnit kg="1" m="2" s="-1" rad="-1"/>
    </Unit>
    <Unit name="N/m">
      <BaseUnit kg="1" s="-2"/>
    </Unit>
    <Unit name="N.s/m">
      <BaseUnit kg="1" s="-1"/>
    </Unit>
    <Unit name="kg">
      <BaseUnit kg="1"/>
    </Unit>
    <Unit name="1">
      <BaseUnit/>
    </Unit>
    <Unit name="m/s2">
      <BaseUnit m="1" s="-2"/>
    </Unit>
    <Unit name="rad/s2">
      <BaseUnit s="-2" rad="1"/>
    </Unit>
    <Unit name="A/s">
      <BaseUnit s="-1" A="1"/>
    </Unit>
    <Unit name="s">
      <BaseUnit s="1"/>
      <DisplayUnit name="ms" factor="1000"/>
    </Unit>
    <Unit name="V/N">
      <BaseUnit m="1" s="-1" A="-1"/>
    </Unit>
    <Unit name="V/(N.s)">
      <BaseUnit m="1" s="-2" A="-1"/>
    </Unit>
    <Unit name="V/rad">
      <BaseUnit kg="1" m="2" s="-3" A="-1" rad="-1"/>
    </Unit>
  </UnitDefinitions>
  <TypeDefinitions>
    <SimpleType name="Actuation">
      <Enumeration>
        <Item name="tangential" value="1" description="beta = 0: the screw acts parallel to the disc"/>
        <Item name="optimised" value="2" description="beta = alpha: the screw acts along the wedge"/>
      </Enumeration>
    </SimpleType>
    <SimpleType name="Contact">
      <Enumeration>
        <Item name="linear" value="1" description="the paper's equations for every X_w: the brake can pull (F_c &lt; 0)"/>
        <Item name="unilateral" value="2" description="no force while the pads are lifted off the disc (X_w &lt; 0)"/>
      </Enumeration>
    </SimpleType>
    <SimpleType name="Control">
      <Enumeration>
        <Item name="voltage" value="1" description="the input V_m drives the motor (clamped to the supply limit)"/>
        <Item name="force" value="2" description="the brake ECU's sampled controller drives the motor to track the input F_req"/>
      </Enumeration>
    </SimpleType>
  </TypeDefinitions>
  <LogCategories>
    <Category name="logStatusWarning" description="Warnings: the call succeeded, but the user should know why"/>
    <Category name="logStatusDiscard" description="Discards: the call could not answer, the instance is unchanged"/>
    <Category name="logStatusError" description="Errors: the call failed; the message says why"/>
    <Category name="logStatusFatal" description="Fatal errors: the instance cannot be used any more"/>
    <Category name="logAll" description="Every call and what it changed"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="2" stepSize="0.001"/>
  <ModelVariables>
    <ScalarVariable name="V_m" valueReference="0" description="Motor voltage, held over each communication step" causality="input" variability="continuous">
      <Real unit="V" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="F_c" valueReference="1" description="Clamping force, eq. (7)" causality="output" variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="T_b" valueReference="2" description="Brake torque n_faces * mu * r_eff * F_c" causality="output" variability="continuous">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="X_w" valueReference="3" description="Wedge displacement (a state of this model)" causality="output" variability="continuous" initial="exact">
      <Real unit="m" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="V_w" valueReference="4" description="Wedge speed (a state of this model)" causality="output" variability="continuous" initial="exact">
      <Real unit="m/s" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="theta_m" valueReference="5" description="Motor angle (a state of this model)" causality="output" variability="continuous" initial="exact">
      <Real unit="rad" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="omega_m" valueReference="6" description="Motor speed (a state of this model)" causality="output" variability="continuous" initial="exact">
      <Real unit="rad/s" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="I_m" valueReference="7" description="Motor current (computed from this model's states by the relations its reduction used)" causality="output" variability="continuous">
      <Real unit="A"/>
    </ScalarVariable>
    <ScalarVariable name="V_drive" valueReference="8" description="The voltage applied to the motor: V_m clamped to [-V_max, V_max], or the ECU's held voltage (control = force)" causality="output" variability="continuous">
      <Real unit="V"/>
    </ScalarVariable>
    <ScalarVariable name="R_m" valueReference="9" description="Motor resistance" causality="parameter" variability="fixed" initial="exact">
      <Real unit="Ohm" min="0" start="0.4781"/>
    </ScalarVariable>
    <ScalarVariable name="L_m" valueReference="10" description="Motor inductance (ignored by this model, which neglects the motor inductance)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="H" min="0" start="0.023"/>
    </ScalarVariable>
    <ScalarVariable name="K_e" valueReference="11" description="Motor back-EMF constant" causality="parameter" variability="fixed" initial="exact">
      <Real unit="V.s/rad" min="0" start="0.0158"/>
    </ScalarVariable>
    <ScalarVariable name="K_t" valueReference="12" description="Motor torque constant" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m/A" min="0" start="0.0156"/>
    </ScalarVariable>
    <ScalarVariable name="J_m" valueReference="13" description="Motor (and reflected) inertia" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg.m2" min="0" start="0.007094"/>
    </ScalarVariable>
    <ScalarVariable name="D_m" valueReference="14" description="Motor viscous friction" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m.s/rad" min="0" start="0.000019175"/>
    </ScalarVariable>
    <ScalarVariable name="N_a" valueReference="15" description="Reduction gear ratio" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" min="0" start="0.041666666666666664"/>
    </ScalarVariable>
    <ScalarVariable name="K_a" valueReference="16" description="Lead-screw axial stiffness" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N/m" min="0" start="750000000"/>
    </ScalarVariable>
    <ScalarVariable name="D_a" valueReference="17" description="Lead-screw axial damping" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.s/m" min="0" start="0.000093279"/>
    </ScalarVariable>
    <ScalarVariable name="L_a" valueReference="18" description="Lead-screw lead (per revolution)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="0" start="0.003"/>
    </ScalarVariable>
    <ScalarVariable name="eta" valueReference="19" description="Lead-screw efficiency" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" min="0" max="1" start="0.63"/>
    </ScalarVariable>
    <ScalarVariable name="M_w" valueReference="20" description="Wedge mass" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg" min="0" start="0.3"/>
    </ScalarVariable>
    <ScalarVariable name="alpha" valueReference="21" description="Wedge angle" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" displayUnit="deg" min="0" max="1.5707963267948966" start="0.4276056667386107"/>
    </ScalarVariable>
    <ScalarVariable name="K_cal" valueReference="22" description="Caliper stiffness" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N/m" min="0" start="44838500"/>
    </ScalarVariable>
    <ScalarVariable name="mu" valueReference="23" description="Pad friction coefficient" causality="parameter" variability="tunable" initial="exact">
      <Real unit="1" min="0" max="2" start="0.35"/>
    </ScalarVariable>
    <ScalarVariable name="r_eff" valueReference="24" description="Effective friction radius of the disc, for T_b. The paper gives none: the default 0.12 m assumes a typical passenger-car disc of 300 mm diameter" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="0.001" max="2" start="0.12"/>
    </ScalarVariable>
    <ScalarVariable name="n_faces" valueReference="25" description="Number of friction faces (pads) acting on the disc, for T_b" causality="parameter" variability="fixed" initial="exact">
      <Integer min="1" max="16" start="2"/>
    </ScalarVariable>
    <ScalarVariable name="actuation" valueReference="26" description="Actuation angle beta: tangential (beta = 0) or optimised (beta = alpha)" causality="parameter" variability="fixed" initial="exact">
      <Enumeration declaredType="Actuation" start="2"/>
    </ScalarVariable>
    <ScalarVariable name="contact" valueReference="27" description="How the pads meet the disc: linear (the paper's equations for every X_w) or unilateral (no force while lifted, X_w &lt; 0)" causality="parameter" variability="fixed" initial="exact">
      <Enumeration declaredType="Contact" start="2"/>
    </ScalarVariable>
    <ScalarVariable name="x_gap" valueReference="28" description="Clearance: at rest the pads stand x_gap off the disc (the start state is then X_w = -x_gap, theta_m = -x_gap/(a_3 a_4); unilateral contact)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="0" max="0.01" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="V_max" valueReference="29" description="Supply limit: the motor sees V_m clamped to [-V_max, V_max] (the driver saturates; default 12 V)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="V" min="0.001" max="1000" start="12"/>
    </ScalarVariable>
    <ScalarVariable name="F_req" valueReference="30" description="Requested clamping force (control = force): sampled by the ECU at its instants; &lt;= 0 releases the brake" causality="input" variability="continuous">
      <Real unit="N" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="control" valueReference="31" description="How the motor is commanded: voltage (the input V_m) or force (the brake ECU's sampled controller tracks the input F_req)" causality="parameter" variability="fixed" initial="exact">
      <Enumeration declaredType="Control" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="force_control" valueReference="32" description="true selects force-request mode, as control = force does: for importers that cannot set Enumerations (libcosim ignores them)" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="false"/>
    </ScalarVariable>
    <ScalarVariable name="Kp" valueReference="33" description="Force-request mode: proportional gain on the force error" causality="parameter" variability="fixed" initial="exact">
      <Real unit="V/N" min="0" start="0.02"/>
    </ScalarVariable>
    <ScalarVariable name="Ki" valueReference="34" description="Force-request mode: integral gain on the force error (with anti-windup)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="V/(N.s)" min="0" start="0.002"/>
    </ScalarVariable>
    <ScalarVariable name="Kw" valueReference="35" description="Force-request mode: motor-speed damping" causality="parameter" variability="fixed" initial="exact">
      <Real unit="V.s/rad" min="0" start="2"/>
    </ScalarVariable>
    <ScalarVariable name="K_theta" valueReference="36" description="Force-request mode: gain holding the motor at its rest angle on release (F_req &lt;= 0)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="V/rad" min="0" start="7"/>
    </ScalarVariable>
    <ScalarVariable name="T_ctrl" valueReference="37" description="Force-request mode: the controller's sample period" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0.000001" start="0.001"/>
    </ScalarVariable>
    <ScalarVariable name="prepared_step_size" valueReference="38" description="Prepares this communication step size: an importer that declares the step size it will use here has it prepared at the exit of Initialization Mode, so that even the first step at it makes no heap call; 0 (the default) prepares none, and the first step prepares its own. Any other size is stepped exactly too" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="der(X_w)" valueReference="39" description="Time derivative of X_w (Model Exchange)" causality="local" variability="continuous">
      <Real unit="m/s" derivative="4"/>
    </ScalarVariable>
    <ScalarVariable name="der(V_w)" valueReference="40" description="Time derivative of V_w (Model Exchange)" causality="local" variability="continuous">
      <Real unit="m/s2" derivative="5"/>
    </ScalarVariable>
    <ScalarVariable name="der(theta_m)" valueReference="41" description="Time derivative of theta_m (Model Exchange)" causality="local" variability="continuous">
      <Real unit="rad/s" derivative="6"/>
    </ScalarVariable>
    <ScalarVariable name="der(omega_m)" valueReference="42" description="Time derivative of omega_m (Model Exchange)" causality="local" variability="continuous">
      <Real unit="rad/s2" derivative="7"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="2" dependencies="4"/>
      <Unknown index="3" dependencies="4"/>
      <Unknown index="4" dependencies="4"/>
      <Unknown index="5" dependencies="5"/>
      <Unknown index="6" dependencies="6"/>
      <Unknown index="7" dependencies="7"/>
      <Unknown index="8" dependencies="1 7"/>
      <Unknown index="9" dependencies="1"/>
    </Outputs>
    <Derivatives>
      <Unknown index="40" dependencies="5"/>
      <Unknown index="41" dependencies="4 5 6 7"/>
      <Unknown index="42" dependencies="7"/>
      <Unknown index="43" dependencies="1 4 5 6 7"/>
    </Derivatives>
    <InitialUnknowns>
      <Unknown index="2" dependencies="4 22 23 28 29"/>
      <Unknown index="3" dependencies="4 22 23 24 25 26 28 29"/>
      <Unknown index="8" dependencies="1 4 6 7 10 12 16 19 22 23 27 28 29 30 31 32 33 34 35 36 37 38"/>
      <Unknown index="9" dependencies="1 4 6 7 16 19 22 23 27 28 29 30 31 32 33 34 35 36 37 38"/>
      <Unknown index="40" dependencies="5 28 29"/>
      <Unknown index="41" dependencies="4 5 6 7 16 17 18 19 21 22 23 24 27 28 29"/>
      <Unknown index="42" dependencies="7 28 29"/>
      <Unknown index="43" dependencies="1 4 5 6 7 10 12 13 14 15 16 17 18 19 20 22 23 27 28 29 30 31 32 33 34 35 36 37 38"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
