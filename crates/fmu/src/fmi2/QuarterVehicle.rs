//! The shared library of the QuarterVehicle FMU (built by build_fmu.sh).
#![allow(non_snake_case)]
ewb::export_fmi2!(ewb::vehicle_fmu::VehicleFmu);
