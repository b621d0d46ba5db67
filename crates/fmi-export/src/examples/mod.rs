//! Two models of the Modelica Reference-FMUs, exported by this crate alone, with their
//! variables (names, value references, causality, variability, start values):
//!
//! - [`Dahlquist`]: x' = -k x, stepped exactly;
//! - [`BouncingBall`]: a ball dropped from 1 m, each impact at its exact time.
//!
//! Each is a shared library in `examples/` (one line: `fmi_export::export_fmi2!(...)` or
//! `export_fmi3!`), packed by the workspace's packager as `target/examples/fmi2/<name>.fmu`
//! and `target/examples/fmi3/<name>.fmu`.

mod bouncing_ball;
mod dahlquist;

pub use bouncing_ball::BouncingBall;
pub use dahlquist::Dahlquist;

use crate::variables::Kind;

/// A Real of `unit`, with no declared range.
const fn real(unit: &'static str) -> Kind {
    Kind::Real {
        unit,
        display_unit: None,
        min: None,
        max: None,
    }
}

/// The log categories of both examples.
const LOG_CATEGORIES: [(&str, &str); 2] = [
    ("logEvents", "Log events"),
    ("logStatusError", "Log error messages"),
];

/// A saved state's number `k`, finite, or an error naming it.
fn saved_value(saved: &[f64], k: usize, name: &str) -> Result<f64, String> {
    match saved.get(k) {
        Some(v) if v.is_finite() => Ok(*v),
        Some(v) => Err(format!("the saved {name} = {v} is not finite")),
        None => Err(format!(
            "a saved state holds {} numbers, not {}: its {name} is missing",
            saved.len(),
            k + 1
        )),
    }
}
