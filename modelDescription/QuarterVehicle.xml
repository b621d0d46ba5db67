<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="QuarterVehicle" guid="{f50b0875-84d0-500f-efd4-ee0b22e27cbd}" description="A quarter vehicle braking on one wheel: Burckhardt tyre, wheel lock and standstill, and the driver's brake request" version="0.2.0" generationTool="ewb 0.2.0" variableNamingConvention="flat" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="QuarterVehicle" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
  <UnitDefinitions>
    <Unit name="N.m">
      <BaseUnit kg="1" m="2" s="-2"/>
    </Unit>
    <Unit name="N">
      <BaseUnit kg="1" m="1" s="-2"/>
    </Unit>
    <Unit name="m">
      <BaseUnit m="1"/>
    </Unit>
    <Unit name="m/s">
      <BaseUnit m="1" s="-1"/>
    </Unit>
    <Unit name="rad/s">
      <BaseUnit s="-1" rad="1"/>
    </Unit>
    <Unit name="s">
      <BaseUnit s="1"/>
    </Unit>
    <Unit name="kg">
      <BaseUnit kg="1"/>
    </Unit>
    <Unit name="kg.m2">
      <BaseUnit kg="1" m="2"/>
    </Unit>
    <Unit name="1">
      <BaseUnit/>
    </Unit>
  </UnitDefinitions>
  <LogCategories>
    <Category name="logStatusWarning" description="Warnings: the call succeeded, but the user should know why"/>
    <Category name="logStatusDiscard" description="Discards: the call could not answer, the instance is unchanged"/>
    <Category name="logStatusError" description="Errors: the call failed; the message says why"/>
    <Category name="logStatusFatal" description="Fatal errors: the instance cannot be used any more"/>
    <Category name="logAll" description="Every call and what it changed"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="10" stepSize="0.001"/>
  <ModelVariables>
    <ScalarVariable name="T_b" valueReference="0" description="Brake torque (a magnitude &gt;= 0, against the wheel's rotation)" causality="input" variability="continuous">
      <Real unit="N.m" min="0" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="v" valueReference="1" description="Vehicle speed" causality="output" variability="continuous">
      <Real unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="omega_wheel" valueReference="2" description="Wheel speed" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="slip" valueReference="3" description="Wheel slip (v - omega_wheel R_w)/v" causality="output" variability="continuous">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="distance" valueReference="4" description="Distance travelled since the start" causality="output" variability="continuous">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="F_x" valueReference="5" description="Longitudinal tyre force (decelerating)" causality="output" variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="F_req" valueReference="6" description="The driver's brake request: a ramp to F_peak from t_brake over t_rise" causality="output" variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="t_stop" valueReference="7" description="When the vehicle stopped (time since the start; 0 while it moves)" causality="output" variability="continuous">
      <Real unit="s"/>
    </ScalarVariable>
    <ScalarVariable name="stopped" valueReference="8" description="Whether the vehicle has come to a stop (v reached v_stop)" causality="output" variability="discrete">
      <Boolean/>
    </ScalarVariable>
    <ScalarVariable name="m" valueReference="9" description="Quarter-vehicle mass (the load on this wheel)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg" min="1" max="100000" start="400"/>
    </ScalarVariable>
    <ScalarVariable name="J_w" valueReference="10" description="Wheel inertia (with the brake disc)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg.m2" min="0.001" max="1000" start="1.17"/>
    </ScalarVariable>
    <ScalarVariable name="R_w" valueReference="11" description="Rolling radius of the wheel" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="0.05" max="2" start="0.3"/>
    </ScalarVariable>
    <ScalarVariable name="c1" valueReference="12" description="Burckhardt tyre curve mu(s) = c1 (1 - exp(-c2 s)) - c3 s: c1 (dry asphalt; wet 0.857)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" min="0.01" max="2" start="1.2801"/>
    </ScalarVariable>
    <ScalarVariable name="c2" valueReference="13" description="Burckhardt tyre curve: c2 (dry asphalt; wet 33.822)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" min="1" max="1000" start="23.99"/>
    </ScalarVariable>
    <ScalarVariable name="c3" valueReference="14" description="Burckhardt tyre curve: c3 (dry asphalt; wet 0.347)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" min="0" max="1" start="0.52"/>
    </ScalarVariable>
    <ScalarVariable name="v0" valueReference="15" description="Initial speed (the wheel rolls freely)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s" min="0" max="100" start="27.77777777777778"/>
    </ScalarVariable>
    <ScalarVariable name="v_stop" valueReference="16" description="Speed taken as standstill: the stop is located where v reaches it" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s" min="0.01" max="1" start="0.1"/>
    </ScalarVariable>
    <ScalarVariable name="dt_max" valueReference="17" description="Longest integration sub-step (RK4; shorter at low speed, where the slip is fast)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0.0000001" max="0.01" start="0.0001"/>
    </ScalarVariable>
    <ScalarVariable name="F_peak" valueReference="18" description="The driver's brake request after the ramp (output F_req)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N" min="0" max="1000000" start="8000"/>
    </ScalarVariable>
    <ScalarVariable name="t_brake" valueReference="19" description="When the driver starts braking" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0" max="1000000" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="t_rise" valueReference="20" description="Ramp time of the request (0: a step)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0" max="1000" start="0.3"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="2" dependencies=""/>
      <Unknown index="3" dependencies=""/>
      <Unknown index="4" dependencies=""/>
      <Unknown index="5" dependencies=""/>
      <Unknown index="6" dependencies=""/>
      <Unknown index="7" dependencies=""/>
      <Unknown index="8" dependencies=""/>
      <Unknown index="9" dependencies=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="2" dependencies="16 17"/>
      <Unknown index="3" dependencies="12 16 17"/>
      <Unknown index="4" dependencies="12 16 17"/>
      <Unknown index="5" dependencies=""/>
      <Unknown index="6" dependencies="10 12 13 14 15 16 17"/>
      <Unknown index="7" dependencies="19 20 21"/>
      <Unknown index="8" dependencies=""/>
      <Unknown index="9" dependencies="16 17"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
