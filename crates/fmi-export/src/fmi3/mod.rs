//! The FMI 3.0 front end: its state machine and function names ([`state_machine`]), its
//! modelDescription.xml and terminalsAndIcons.xml ([`description`]), its C functions
//! ([`export`]) and [`export_fmi3!`](crate::export_fmi3), which defines the symbols from one
//! list (`stubs.rs`). The instance, the values, the model contract and the FMU states are the
//! core's, shared with FMI 2.0.

pub mod description;
pub mod export;
pub mod state_machine;
mod stubs;

pub use state_machine::FMI3;
