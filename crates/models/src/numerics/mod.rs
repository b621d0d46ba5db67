//! The exact numerics the models are stepped with, one algorithm a file.
//!
//! - [`double_double`]: double-double (about 32 digits) arithmetic: twofloat's, with the
//!   accurate division it lacks, and its complex numbers;
//! - [`balance`]: the bounded diagonal balancing every algorithm here starts from;
//! - [`discretize`]: the exact step matrices, accurate to double precision even for ROM 3's
//!   14 decades of eigenvalues;
//! - [`stepper`]: a model's state stepped with cached discretisations;
//! - [`modal`]: the modal form that bounds where within a step a switch may lie;
//! - [`frequency`]: frequency responses accurate where double precision cancels.

pub mod balance;
pub mod discretize;
pub mod double_double;
pub mod frequency;
pub mod modal;
pub mod stepper;
