//! The reduction as `ewb compare` prints it and as its JSON holds it.

use super::balanced::Method;
use super::{Outputs, Reduction};
use ewb_models::ModelId;
use serde_json::{Value, json};

impl Reduction {
    /// The reduction as `ewb compare` prints it below the comparison: the HSVs, a row per
    /// F_c model, the physical ROMs' errors, and what the least certified order would cost.
    pub fn table(&self, tolerance_pct: f64, peak: f64, recommended: ModelId) -> String {
        use crate::comparison::g;
        use std::fmt::Write as _;
        let mut out = String::new();
        let hsv: Vec<String> = self
            .hankel_singular_values
            .iter()
            .map(|s| g(*s, 4))
            .collect();
        let _ = writeln!(
            out,
            "balanced reduction of F_c/V_m: Hankel singular values {} N/V",
            hsv.join(", ")
        );
        let _ = writeln!(
            out,
            "{:6} {:>5} {:>11} {:>11} {:>10} {:>11} {:>9} {:>13}",
            "method",
            "order",
            "bound [N/V]",
            "Hinf [N/V]",
            "RMSE [N]",
            "min F_c [N]",
            "D [N/V]",
            "max |eig| [1/s]"
        );
        for m in self
            .models
            .iter()
            .filter(|m| m.outputs == Outputs::ClampingForce)
        {
            let _ = writeln!(
                out,
                "{:6} {:>5} {:>11} {:>11} {:>10} {:>11} {:>9} {:>13}",
                m.method.name(),
                m.order,
                g(m.bound, 4),
                g(m.hinf_error, 4),
                g(m.rmse, 4),
                g(m.min_f_c, 4),
                g(m.feedthrough, 3),
                g(m.max_abs_eigenvalue, 3)
            );
        }
        let roms: Vec<String> = self
            .rom_hinf_errors
            .iter()
            .map(|(id, e)| {
                format!(
                    "{} {}",
                    id.name(),
                    e.map_or("unbounded (a pole on the imaginary axis)".into(), |e| g(
                        e, 4
                    ))
                )
            })
            .collect();
        let _ = writeln!(
            out,
            "the physical ROMs' Hinf error [N/V]: {}",
            roms.join(", ")
        );
        let budget = tolerance_pct / 100.0 * peak;
        let _ = match self.least_order {
            Some(r) => {
                let bound = self
                    .models
                    .iter()
                    .find(|m| m.order == r)
                    .map_or(f64::NAN, |m| m.bound);
                let bt = self
                    .models
                    .iter()
                    .find(|m| m.order == r && m.method == Method::Truncation);
                let spa = self
                    .models
                    .iter()
                    .find(|m| m.order == r && m.method == Method::Residualisation);
                write!(
                    out,
                    "least certified order: {r} (bound {} N/V x {} V = {} N <= {} % of the peak, {} N): a balanced model of order {r} would meet the threshold, at a cost the FMUs do not have: BT's {}, SPA feeds {} N/V through, and neither has physical states; the recommendation stays {}",
                    g(bound, 4),
                    g(self.voltage, 4),
                    g(bound * self.voltage.abs(), 4),
                    g(tolerance_pct, 3),
                    g(budget, 4),
                    bt.map_or("?".into(), |m| if m.min_f_c < 0.0 {
                        format!(
                            "F_c dips to {} N (a contact law would read lift-off)",
                            g(m.min_f_c, 3)
                        )
                    } else {
                        "F_c stays >= 0".into()
                    }),
                    spa.map_or("?".into(), |m| g(m.feedthrough, 3)),
                    recommended.name()
                )
            }
            None => write!(
                out,
                "no balanced model of order 1 to 4 is certified within {} % ({} N)",
                g(tolerance_pct, 3),
                g(budget, 4)
            ),
        };
        out
    }

    /// The `"reduction"` object of `ewb compare`'s JSON.
    pub fn to_json(&self) -> Value {
        let models: Vec<Value> = self
            .models
            .iter()
            .map(|m| {
                let mut v = json!({
                    "method": m.method.name(),
                    "order": m.order,
                    "outputs": m.outputs.names(),
                    "bound": m.bound,
                    "hinf_error": m.hinf_error,
                    "rmse_N": m.rmse,
                    "min_F_c_N": m.min_f_c,
                    "feedthrough_N_per_V": m.feedthrough,
                    "max_abs_eigenvalue": m.max_abs_eigenvalue,
                });
                if let Some(x) = m.min_x_w {
                    v["min_X_w_m"] = json!(x);
                }
                v
            })
            .collect();
        let roms: serde_json::Map<String, Value> = self
            .rom_hinf_errors
            .iter()
            .map(|(id, e)| (id.name().to_string(), json!(e)))
            .collect();
        json!({
            "hankel_singular_values": self.hankel_singular_values,
            "hankel_singular_values_four_outputs": self.hankel_singular_values_four,
            "output_scales": {"F_c": self.peaks[0], "X_w": self.peaks[1], "theta_m": self.peaks[2], "I_m": self.peaks[3]},
            "step_voltage_V": self.voltage,
            "least_order": self.least_order,
            "rom_hinf_errors": roms,
            "models": models,
        })
    }
}
