//! The seven EWB models as FMI 2.0 and FMI 3.0 FMUs (Co-Simulation and Model Exchange), and
//! the QuarterVehicle FMU (Co-Simulation) to brake with them ([`vehicle_fmu`]).
//!
//! The models (crate `ewb-models`, re-exported here whole) know nothing of FMI; the FMI layer
//! (crate `fmi-export`, re-exported as [`fmi`]) knows nothing of brakes; [`brake_fmu`] is
//! where they meet: the one table of variables all seven share, and the glue that serves a
//! model as an FMI model. Each FMU's shared library is one line: `src/fmi2/<ID>.rs` (FMI 2.0), `src/fmi3/<ID>.rs`
//! (FMI 3.0).

pub mod brake_fmu;
pub mod fmu_files;
mod setting_variables;
pub mod vehicle_fmu;

pub use ewb_models::*;
pub use fmi_export as fmi;
pub use fmi_export::{export_fmi2, export_fmi3};
