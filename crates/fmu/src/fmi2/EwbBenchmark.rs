//! The shared library of the EwbBenchmark FMU (built by build_fmu.sh).
#![allow(non_snake_case)]
ewb::export_fmi2!(ewb::brake_fmu::BrakeFmu<ewb::brake::Benchmark>);
