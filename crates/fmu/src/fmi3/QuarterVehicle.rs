//! The shared library of the QuarterVehicle FMI 3.0 FMU (built by build_fmu.sh).
#![allow(non_snake_case)]
ewb::export_fmi3!(ewb::vehicle_fmu::VehicleFmu);
