//! The shared library of the EwbBenchmark FMU (built by build_fmu.sh).
#![allow(non_snake_case)]
ewb::export_fmu!(ewb::brake_fmu::BrakeSlave<ewb::brake::Benchmark>);
