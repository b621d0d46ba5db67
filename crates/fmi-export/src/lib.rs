//! An FMI export layer (Co-Simulation and Model Exchange) that knows FMI, not brakes: a
//! version-neutral core and, beside it, one front end per FMI version ([`fmi2`]). A model
//! implements [`model::Model`] and builds an [`variables::FmuInfo`]; the crate that builds an
//! FMU's shared library calls [`export_fmi2!`] once.
//!
//! The core:
//! - [`variables`]: the table of variables and the FMU's fixed facts, with their builders;
//! - [`values`]: an instance's values, typed, and the handles a model reads them through;
//! - [`model`]: what a model provides (the model contract) and its typed error;
//! - [`fault`]: the one error type of the calls, answered once at the C boundary;
//! - [`state`]: an instance's states and calls, named independently of a version, and what a
//!   front end tells an instance ([`state::Standard`]);
//! - [`instance`]: the values, state and log of one instance, in safe Rust (Model Exchange in
//!   its own file);
//! - [`snapshot`]: FMU states and their serialised form, with the checks a blob must pass;
//! - [`time`]: the instance's clock and stopTime.
//!
//! The front ends, [`fmi2`] and [`fmi3`]: each its state machine, description files, C
//! functions and stubs, over the shared C boundary [`ffi`].

#![warn(missing_docs)]

pub mod builder;
mod description_xml;
pub mod examples;
pub mod fault;
pub mod ffi;
pub mod fmi2;
pub mod fmi3;
pub mod instance;
pub mod model;
pub mod snapshot;
pub mod state;
pub mod time;
pub mod values;
pub mod variables;

/// The FMI 2.0 C types (from the standard's headers, by fmi-sys).
pub use fmi_sys::fmi2 as sys;
/// The FMI 3.0 C types (from the standard's headers, by fmi-sys).
pub use fmi_sys::fmi3 as sys3;
