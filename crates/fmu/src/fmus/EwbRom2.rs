//! The shared library of the EwbRom2 FMU (built by build_fmu.sh).
#![allow(non_snake_case)]
ewb::export_fmu!(ewb::brake_fmu::BrakeSlave<ewb::brake::Rom2>);
