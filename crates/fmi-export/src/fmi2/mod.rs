//! The FMI 2.0 front end: its state machine and function names ([`state_machine`]), its
//! modelDescription.xml ([`description`]), its C functions ([`export`], with the crate's only
//! `unsafe` code) and [`export_fmi2!`](crate::export_fmi2), which defines the unprefixed
//! symbols from one list (`stubs.rs`). Everything else is the version-neutral core.

pub mod description;
pub mod export;
pub mod state_machine;
mod stubs;

pub use state_machine::FMI2;
