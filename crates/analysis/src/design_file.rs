//! Design files and command-line settings: a [`Design`] read from TOML (`--design
//! FILE.toml`), set by name from `--set NAME=VALUE`, and written back as the FMUs' start
//! values (the `design` of a report). The FMUs never read a file, so this lives here, not in
//! ewb-models.

use ewb_models::brake::parameters::Parameters;
use ewb_models::design::{ACTUATIONS, CONTACTS, CONTROLS, Control, Design, Items, item_value};
use serde_json::{Value, json};

/// The item of a design file's value: its name or its item value.
fn parse_item<T: Copy>(name: &str, items: &Items<T>, value: &Value) -> Result<T, String> {
    let found = match value {
        Value::String(s) => items.iter().find(|item| item.name == s),
        Value::Number(n) => n
            .as_i64()
            .and_then(|k| items.iter().find(|item| i64::from(item.code) == k)),
        _ => None,
    };
    found.map(|item| item.value).ok_or_else(|| {
        let allowed: Vec<String> = items
            .iter()
            .map(|item| format!("{} ({})", item.name, item.code))
            .collect();
        format!(
            "{name} = {value} is not allowed: it must be {}",
            allowed.join(" or ")
        )
    })
}

/// A design read and written as a design file.
pub trait DesignFile: Sized {
    /// Sets one setting from a value of a design file (a number, a string or a boolean).
    fn set(&mut self, name: &str, value: &Value) -> Result<(), String>;
    /// Sets one setting from command-line text (`--set NAME=VALUE`): a number, an item name
    /// or `true`/`false`.
    fn set_text(&mut self, name: &str, text: &str) -> Result<(), String>;
    /// Reads a design file (TOML): any of the settings by name; the others keep the
    /// defaults.
    fn from_toml(text: &str) -> Result<Self, String>;
    /// Every setting as the FMUs' start values would give it (enumerations as item values),
    /// in their order: the `design` of a report.
    fn entries(&self) -> serde_json::Map<String, Value>;
}

impl DesignFile for Design {
    fn set(&mut self, name: &str, value: &Value) -> Result<(), String> {
        if self.real(name).is_some() {
            let x = value
                .as_f64()
                .ok_or_else(|| format!("{name} = {value} is not a number"))?;
            self.set_real(name, x);
            return Ok(());
        }
        match name {
            "n_faces" => {
                self.n_faces = value
                    .as_i64()
                    .and_then(|n| i32::try_from(n).ok())
                    .ok_or_else(|| format!("{name} = {value} is not an integer"))?;
            }
            "actuation" => self.parameters.actuation = parse_item(name, &ACTUATIONS, value)?,
            "contact" => self.contact = parse_item(name, &CONTACTS, value)?,
            "control" => self.control = parse_item(name, &CONTROLS, value)?,
            "force_control" => match value {
                Value::Bool(true) => self.control = Control::Force,
                Value::Bool(false) => {}
                _ => {
                    return Err(format!(
                        "{name} = {value} is not allowed: it must be true or false"
                    ));
                }
            },
            _ => {
                return Err(format!(
                    "unknown parameter {name:?}: the parameters are {}",
                    Design::names().join(", ")
                ));
            }
        }
        Ok(())
    }

    fn set_text(&mut self, name: &str, text: &str) -> Result<(), String> {
        let text = text.trim();
        let value = match text {
            "true" => Value::Bool(true),
            "false" => Value::Bool(false),
            _ => match text.parse::<i64>() {
                Ok(n) => json!(n),
                Err(_) => match text.parse::<f64>() {
                    Ok(x) if x.is_finite() => json!(x),
                    // JSON has no NaN or infinity: they are refused by validation as numbers.
                    Ok(_) => return set_non_finite(self, name, text),
                    Err(_) => Value::String(text.into()),
                },
            },
        };
        self.set(name, &value)
    }

    fn from_toml(text: &str) -> Result<Design, String> {
        let table: toml::Table = toml::from_str(text).map_err(|e| e.to_string())?;
        let mut design = Design::default();
        for (name, value) in &table {
            let value = match value {
                toml::Value::Float(x) if !x.is_finite() => {
                    set_non_finite(&mut design, name, &x.to_string())?;
                    continue;
                }
                toml::Value::Float(x) => json!(x),
                toml::Value::Integer(n) => json!(n),
                toml::Value::Boolean(b) => json!(b),
                toml::Value::String(s) => json!(s),
                other => {
                    return Err(format!(
                        "{name} = {other} is not allowed: a setting is a number, a name or a \
                         boolean"
                    ));
                }
            };
            design.set(name, &value)?;
        }
        Ok(design)
    }

    fn entries(&self) -> serde_json::Map<String, Value> {
        Design::names()
            .into_iter()
            .map(|name| {
                let value = match name {
                    "actuation" => json!(item_value(&ACTUATIONS, self.parameters.actuation)),
                    "contact" => json!(item_value(&CONTACTS, self.contact)),
                    "control" => json!(item_value(&CONTROLS, self.control)),
                    "force_control" => json!(false),
                    "n_faces" => json!(self.n_faces),
                    _ => json!(self.real(name).unwrap_or(f64::NAN)),
                };
                (name.to_string(), value)
            })
            .collect()
    }
}

/// A non-finite number for a real setting (which validation then refuses by name); the
/// JSON values `set` takes cannot hold one.
fn set_non_finite(design: &mut Design, name: &str, text: &str) -> Result<(), String> {
    if design.set_real(name, text.parse().unwrap_or(f64::NAN)) {
        Ok(())
    } else {
        design.set(name, &Value::String(text.into()))
    }
}

/// Reads the paper's parameters from TOML text: any subset, by name; the others keep the
/// paper design's values. Unknown names are an error.
pub fn parameters_from_toml(text: &str) -> Result<Parameters, String> {
    toml::from_str(text).map_err(|e| e.to_string())
}

#[cfg(test)]
mod tests {
    use super::*;
    use ewb_models::ModelId;
    use ewb_models::brake::parameters::Actuation;
    use ewb_models::hybrid::ContactLaw;

    #[test]
    fn names_values_and_messages() {
        let mut d = Design::from_toml(
            "L_m = 2e-4\nactuation = \"tangential\"\ncontact = 1\nr_eff = 0.15\nKw = 0.5\n",
        )
        .unwrap();
        assert_eq!(d.parameters.l_m, 2e-4);
        assert_eq!(d.parameters.actuation, Actuation::Tangential);
        assert_eq!(d.contact, ContactLaw::Linear);
        assert_eq!((d.r_eff, d.gains.kw), (0.15, 0.5));
        d.set_text("x_gap", "1e-4").unwrap();
        assert!(
            d.validate(ModelId::Benchmark)
                .unwrap_err()
                .contains("contact = linear")
        );
        d.set_text("contact", "unilateral").unwrap();
        assert_eq!(d.validate(ModelId::Benchmark), Ok(vec![]));
        d.set_text("force_control", "true").unwrap();
        assert_eq!(d.control, Control::Force);
        let entries = d.entries();
        assert_eq!(entries.len(), Design::names().len());
        assert_eq!(entries["actuation"], json!(1));
        assert_eq!(entries["contact"], json!(2));
        assert_eq!(entries["control"], json!(2));
        for (text, message) in [
            ("Q=1", "unknown parameter \"Q\""),
            (
                "contact=sticky",
                "contact = \"sticky\" is not allowed: it must be linear (1) or unilateral (2)",
            ),
            ("control=3", "control = 3 is not allowed"),
            ("n_faces=1.5", "n_faces = 1.5 is not an integer"),
            (
                "force_control=1",
                "force_control = 1 is not allowed: it must be true or false",
            ),
            ("mu=abc", "mu = \"abc\" is not a number"),
        ] {
            let (k, v) = text.split_once('=').unwrap();
            let err = Design::default().set_text(k, v).unwrap_err();
            assert!(err.contains(message), "{err}");
        }
        for (k, v, message) in [
            ("V_max", "0", "V_max = 0.0 is not allowed"),
            ("r_eff", "inf", "r_eff = inf is not allowed"),
            ("n_faces", "17", "n_faces = 17 is not allowed"),
            ("T_ctrl", "0", "T_ctrl = 0.0 is not allowed"),
            ("K_a", "nan", "K_a = NaN is not allowed"),
        ] {
            let mut d = Design::default();
            d.set_text(k, v).unwrap();
            let err = d.validate(ModelId::Rom5).unwrap_err();
            assert!(err.contains(message), "{err}");
        }
    }

    #[test]
    fn parameter_files() {
        let p = parameters_from_toml("K_a = 5e8\nactuation = \"tangential\"\n").unwrap();
        assert_eq!(p.k_a, 5e8);
        assert_eq!(p.actuation, Actuation::Tangential);
        assert_eq!(p.r_m, Parameters::default().r_m);
        let e = parameters_from_toml("K_b = 1\n").unwrap_err();
        assert!(e.contains("K_b"), "{e}");
        let e = parameters_from_toml("actuation = \"diagonal\"\n").unwrap_err();
        assert!(e.contains("diagonal"), "{e}");
    }
}
