#![doc = include_str!("../README.md")]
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
pub mod shared;
pub mod snapshot;
pub mod state;
pub mod time;
pub mod values;
pub mod variables;

#[cfg(test)]
mod test_model;

/// The FMI 2.0 C types (from the standard's headers, by fmi-sys).
pub use fmi_sys::fmi2 as sys;
/// The FMI 3.0 C types (from the standard's headers, by fmi-sys).
pub use fmi_sys::fmi3 as sys3;
