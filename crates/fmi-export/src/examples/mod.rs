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

use crate::builder::FmuInfoBuilder;
use crate::variables::{Capabilities, FmuInfo, Kind, Variable};

/// A Real of `unit`, with no declared range.
const fn real(unit: &'static str) -> Kind {
    Kind::Real {
        unit,
        display_unit: None,
        min: None,
        max: None,
    }
}

/// What both examples declare: FMU states (serialised too), any step size, first output
/// derivatives, the Reference-FMUs' log categories.
fn facts(identifier: &'static str, magic: [u8; 8], description: &str) -> FmuInfoBuilder {
    FmuInfo::builder(identifier, env!("CARGO_PKG_VERSION"), magic)
        .description(description)
        .capabilities(Capabilities {
            can_get_and_set_fmu_state: true,
            can_serialize_fmu_state: true,
            can_handle_variable_communication_step_size: true,
            max_output_derivative_order: 1,
            ..Capabilities::default()
        })
        .log_categories(&LOG_CATEGORIES)
}

/// The independent variable at value reference 0, in both versions (as the Reference-FMUs).
fn time() -> Variable {
    Variable {
        fmi3_only: false,
        ..Variable::time("s")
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
