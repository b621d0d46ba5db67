//! The shared library of the QuarterVehicle FMU (built by build_fmu.sh).
#![allow(non_snake_case)]
ewb::export_fmu!(ewb::vehicle_fmu::VehicleSlave);
