//! The shared library of the EwbRom3 FMU (built by build_fmu.sh).
#![allow(non_snake_case)]
ewb::export_fmu!(ewb::brake_fmu::BrakeSlave<ewb::brake::Rom3>);
