//! The FMI 3.0 libraries through their C ABI, one file per subject: misuse answered with fmi3Error and a message,
//! the state machine against an independent table of the standard (random call sequences),
//! early return at the exact lift-off, serialised states continuing bit for bit, and one
//! trace of bits that every platform's library must give alike. The library is the one the
//! directory `EWB_FMU3_LIBRARIES` names (the shipped builds: target/binaries3/<platform>), else
//! the native build beside the test executable. scripts/test.sh runs this file natively, on
//! the aarch64 libraries under QEMU and on the Windows DLLs under Wine: those write their trace
//! to `EWB_TRACE3_WRITE`, and the native run compares its own with each file
//! `EWB_TRACE3_COMPARE` lists (separated by the platform's path separator).

// The helpers pass the instances the FMU made back to its functions.
#![allow(clippy::not_unsafe_ptr_arg_deref)]

mod derivatives;
mod early_return;
mod misuse;
mod state_machine;
mod trace;

/// Every Real output of the brake table, the states included, and FMI 3.0's two.
pub(crate) const OUTPUTS: [&str; 10] = [
    "F_c",
    "T_b",
    "X_w",
    "V_w",
    "theta_m",
    "omega_m",
    "I_m",
    "V_drive",
    "time",
    "contact_indicator",
];

pub(crate) fn bits(values: &[f64]) -> String {
    values
        .iter()
        .map(|x| format!("{:016x}", x.to_bits()))
        .collect::<Vec<_>>()
        .join(" ")
}

/// The voltage of the lift-off case: apply 12 V, retract from 0.1 s.
pub(crate) fn lift_off_voltage(t: f64) -> f64 {
    if t < 0.1 - 1e-12 { 12.0 } else { -12.0 }
}

/// A model's position among the seven, for instance keys.
pub(crate) trait Index {
    fn index(self) -> usize;
}

impl Index for ewb::ModelId {
    fn index(self) -> usize {
        ewb::ModelId::ALL.iter().position(|&m| m == self).unwrap()
    }
}
