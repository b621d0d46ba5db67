//! A generic FMI 2.0 export layer (Co-Simulation and Model Exchange): it knows FMI, not
//! brakes. A model implements [`slave::Slave`] and fills an [`variables::FmuInfo`]; the crate
//! that builds an FMU's shared library calls [`export_fmu!`] once.
//!
//! - [`variables`]: the table of variables and the FMU's fixed facts;
//! - [`values`]: an instance's values, typed, and the handles a model reads them through;
//! - [`slave`]: what a model provides;
//! - [`fault`]: the one error type of the calls, answered once at the C boundary;
//! - [`description`]: modelDescription.xml from that table;
//! - [`state`]: the FMI 2.0 state machines and which call is allowed where;
//! - [`instance`]: the values, state and log of one instance, in safe Rust (Model Exchange in
//!   its own file);
//! - [`snapshot`]: FMU states and their serialised form, with the checks a blob must pass;
//! - [`time`]: the instance's clock and stopTime;
//! - [`export`]: the C functions, the only `unsafe` code of the crate, and
//!   [`export_fmu!`], which defines the unprefixed symbols.

pub mod description;
pub mod export;
pub mod fault;
pub mod instance;
pub mod slave;
pub mod snapshot;
pub mod state;
mod stubs;
pub mod time;
pub mod values;
pub mod variables;

/// The FMI 2.0 C types (from the standard's headers, by fmi-sys).
pub use fmi_sys::fmi2 as sys;
