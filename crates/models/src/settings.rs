//! A setting declared once: its name, unit, meaning, allowed range and place in its record.
//! The design, the ECU, the vehicle, the FMU tables, the command line and the documentation
//! all read the same declarations.

use std::f64::consts::FRAC_PI_2;
use std::fmt;

/// What values a real parameter may take.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Range {
    /// value > 0
    Positive,
    /// value >= 0
    NonNegative,
    /// 0 < value <= 1
    Fraction,
    /// 0 < value < pi/2
    AcuteAngle,
    /// min <= value <= max (a physical bound on both sides)
    Within(f64, f64),
    /// value >= min (a physical lower bound)
    AtLeast(f64),
}

impl Range {
    pub fn contains(self, v: f64) -> bool {
        v.is_finite()
            && match self {
                Range::Positive => v > 0.0,
                Range::NonNegative => v >= 0.0,
                Range::Fraction => v > 0.0 && v <= 1.0,
                Range::AcuteAngle => v > 0.0 && v < FRAC_PI_2,
                Range::Within(min, max) => v >= min && v <= max,
                Range::AtLeast(min) => v >= min,
            }
    }

    /// Bounds as (min, max) for tools that need them (e.g. a modelDescription); an open bound
    /// is given as its limit.
    pub fn bounds(self) -> (f64, Option<f64>) {
        match self {
            Range::Positive | Range::NonNegative => (0.0, None),
            Range::Fraction => (0.0, Some(1.0)),
            Range::AcuteAngle => (0.0, Some(FRAC_PI_2)),
            Range::Within(min, max) => (min, Some(max)),
            Range::AtLeast(min) => (min, None),
        }
    }
}

impl fmt::Display for Range {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Range::Positive => f.write_str("a finite number > 0"),
            Range::NonNegative => f.write_str("a finite number >= 0"),
            Range::Fraction => f.write_str("a number with 0 < value <= 1"),
            Range::AcuteAngle => f.write_str("an angle with 0 < value < pi/2 rad (90 deg)"),
            Range::Within(min, max) => write!(f, "a number with {min:?} <= value <= {max:?}"),
            Range::AtLeast(min) => write!(f, "a finite number >= {min:?}"),
        }
    }
}

/// One real setting of a record `T`: its name, unit, meaning, allowed range and place in `T`.
pub struct Setting<T> {
    pub name: &'static str,
    pub unit: &'static str,
    pub description: &'static str,
    pub range: Range,
    pub get: fn(&T) -> f64,
    pub set: fn(&mut T, f64),
}

impl<T> Setting<T> {
    /// The description, with `{default}` replaced by the default value given.
    pub fn describe(&self, default: f64) -> String {
        self.description.replace("{default}", &default.to_string())
    }

    /// Whether `value` lies in the setting's range; the refusal names the value, the rule
    /// and the unit.
    pub fn check(&self, value: f64) -> Result<(), String> {
        if self.range.contains(value) {
            Ok(())
        } else {
            Err(format!(
                "parameter {} = {value:?} is not allowed: it must be {} ({})",
                self.name, self.range, self.unit
            ))
        }
    }
}

/// An array of the settings of a record, one line each: `field.path: "name", "unit",
/// range, "description";` (the field path may reach into nested records).
macro_rules! settings {
    ($($($field:ident).+ : $name:literal, $unit:literal, $range:expr, $description:expr;)*) => {
        [$($crate::settings::Setting {
            name: $name,
            unit: $unit,
            description: $description,
            range: $range,
            get: |r| r.$($field).+,
            set: |r, v| r.$($field).+ = v,
        }),*]
    };
}
pub(crate) use settings;
