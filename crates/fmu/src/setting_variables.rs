//! The settings ewb-models declares (name, unit, range, meaning), as the FMU parameters that
//! carry them: one way for the brakes' table and the vehicle's.

use ewb_models::settings::Setting;
use fmi_export::variables::{Kind, Value, Variable};

/// A Real of `unit`, within the bounds given.
pub(crate) fn real(unit: &'static str, min: Option<f64>, max: Option<f64>) -> Kind {
    Kind::Real {
        unit,
        display_unit: None,
        min,
        max,
    }
}

/// The Real kind of a setting: its unit and its range's bounds.
pub(crate) fn setting_kind<T>(s: &Setting<T>) -> Kind {
    let (min, max) = s.range.bounds();
    real(s.unit, Some(min), max)
}

/// A setting as a fixed parameter, its start value and description `record`'s.
pub(crate) fn parameter<T>(s: &Setting<T>, record: &T) -> Variable {
    let default = (s.get)(record);
    Variable::parameter(s.name, setting_kind(s), Value::Real(default))
        .described(s.describe(default))
}
