//! The shared library of the EwbBenchmark FMI 3.0 FMU (built by build_fmu.sh).
#![allow(non_snake_case)]
ewb::export_fmi3!(ewb::brake_fmu::BrakeFmu<ewb::brake::Benchmark>);
