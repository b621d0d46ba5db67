//! The electronic wedge brake (EWB) of Che Hasan et al., "Simplifying the electronic wedge
//! brake system model through model order reduction techniques", Bulletin of Electrical
//! Engineering and Informatics 12(6), 2023: its 5th-order benchmark model and six
//! reduced-order models, stepped exactly. What the FMUs run, and nothing else: the analysis
//! (ROM comparison, sweeps, the `ewb` command line) is the `ewb-analysis` crate.
//!
//! - [`brake`]: the paper's parameters ([`brake::parameters`]) and the seven models'
//!   continuous matrices, derived from the paper's equations;
//! - [`numerics`]: double-double arithmetic, balancing, the exact step matrices, stepping
//!   with cached discretisations, the modal form that bounds where a switch may lie, and
//!   frequency responses accurate where double precision cancels;
//! - [`hybrid`]: the pads lifting off and touching the disc, and the supply limit, stepped
//!   exactly across every switch;
//! - [`ecu`]: the brake ECU's sampled force controller (force-request mode), around the
//!   hybrid plant;
//! - [`design`]: the whole brake by its FMU parameters: the paper's, the installation's
//!   (contact law, clearance, supply limit) and the command's (the ECU's gains);
//! - [`vehicle`]: the quarter vehicle the brake is tried in (QuarterVehicle FMU);
//! - [`settings`]: a setting declared once (name, unit, meaning, range), for every table.
#![forbid(unsafe_code)]

pub mod brake;
pub mod design;
pub mod ecu;
pub mod hybrid;
pub mod numerics;
pub mod settings;
pub mod shared;
pub mod vehicle;

pub use brake::parameters::{Actuation, Pads, Parameters};
pub use brake::{Model, ModelId, OUTPUTS, Realization, StateSpace};
pub use hybrid::{ContactLaw, HybridStepper};
pub use numerics::discretize::{Discretization, DiscretizeError, discretize};
pub use numerics::stepper::Stepper;
