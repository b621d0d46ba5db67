<?xml version="1.0" encoding="UTF-8"?>
<!-- A braking manoeuvre for libcosim: any of the seven EWB brake FMUs in force-request mode,
     commanded by the QuarterVehicle's driver request, braking its wheel. Swap the brake by
     changing one attribute: source="EwbBenchmark.fmu" to EwbRom1.fmu ... EwbRom6.fmu (all
     eight FMUs lie beside this file in target/systems/osp/).
     libcosim ignores Enumeration variables, so the brake is put in force-request mode by the
     Boolean force_control, not by the Enumeration control; no Enumeration is set here, and
     only parameters all seven brakes share (no state start values) are set. The road is dry
     asphalt (the vehicle's defaults); for wet set c1 = 0.857, c2 = 33.822, c3 = 0.347. -->
<OspSystemStructure xmlns="http://opensimulationplatform.com/MSMI/OSPSystemStructure" version="0.1">
  <StartTime>0.0</StartTime>
  <BaseStepSize>0.001</BaseStepSize>
  <Algorithm>fixedStep</Algorithm>
  <Simulators>
    <Simulator name="brake" source="EwbBenchmark.fmu">
      <InitialValues>
        <InitialValue variable="force_control">
          <Boolean value="true"/>
        </InitialValue>
      </InitialValues>
    </Simulator>
    <Simulator name="vehicle" source="QuarterVehicle.fmu"/>
  </Simulators>
  <Connections>
    <VariableConnection>
      <Variable simulator="vehicle" name="F_req"/>
      <Variable simulator="brake" name="F_req"/>
    </VariableConnection>
    <VariableConnection>
      <Variable simulator="brake" name="T_b"/>
      <Variable simulator="vehicle" name="T_b"/>
    </VariableConnection>
  </Connections>
</OspSystemStructure>
