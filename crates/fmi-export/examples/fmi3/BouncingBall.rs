//! The BouncingBall FMU's shared library, FMI 3.0 (Co-Simulation and Model Exchange).
#![allow(non_snake_case)]
fmi_export::export_fmi3!(fmi_export::examples::BouncingBall);
