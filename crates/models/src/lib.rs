//! The electronic wedge brake (EWB) of Che Hasan et al., "Simplifying the electronic wedge
//! brake system model through model order reduction techniques", Bulletin of Electrical
//! Engineering and Informatics 12(6), 2023: its 5th-order benchmark model and six
//! reduced-order models, stepped exactly.
//!
//! - [`parameters`]: the design, its validation and design files;
//! - [`models`]: the seven models' continuous matrices, derived from the paper's equations;
//! - [`discretize`]: the exact step matrices, accurate to double precision even for ROM 3's
//!   14 decades of eigenvalues;
//! - [`stepper`]: a model's state stepped with cached discretisations;
//! - [`hybrid`]: the pads lifting off and touching the disc, and the supply limit, stepped
//!   exactly across every switch; [`modal`]: where within a step a switch may lie;
//! - [`ecu`]: the brake ECU's sampled force controller (force-request mode);
//! - [`vehicle`]: the quarter vehicle the brake is tried in (QuarterVehicle FMU);
//! - [`design`]: the whole brake by its FMU parameters (installation and control too);
//! - [`frequency`]: frequency responses accurate where double precision cancels;
//! - [`comparison`]: which ROM is accurate enough for a design (`ewb compare`, `ewb sweep`);
//! - [`sweep`]: the comparison over a grid of designs, on all cores;
//! - [`catalog`]: the models' metadata and design facts as data, for tools and documentation.

pub mod catalog;
pub mod comparison;
pub mod design;
pub mod discretize;
pub mod ecu;
pub mod frequency;
pub mod hybrid;
pub mod modal;
pub mod models;
pub mod parameters;
pub mod stepper;
pub mod sweep;
pub mod vehicle;

pub use discretize::{Discretization, DiscretizeError, discretize};
pub use hybrid::{ContactLaw, HybridStepper};
pub use models::{Model, ModelId, OUTPUTS, Realization, StateSpace};
pub use parameters::{Actuation, Pads, Parameters};
pub use stepper::Stepper;
