//! The BouncingBall FMU's shared library, FMI 2.0 (Co-Simulation and Model Exchange).
#![allow(non_snake_case)]
fmi_export::export_fmi2!(fmi_export::examples::BouncingBall);
