//! The comparison as a person reads it: the table scripts/compare_roms.py prints (Table 2 of
//! the paper with the frequency-domain columns), the resolution note and the recommendation
//! with its reason. `ewb compare` prints it unless asked for JSON.

use super::{Comparison, RESOLUTION, g};
use ewb_models::ModelId;
use std::fmt::Write as _;

impl Comparison {
    /// The table, line for line as compare_roms.py prints it.
    pub fn table(&self) -> String {
        let mut out = String::new();
        let _ = writeln!(
            out,
            "{:13} {:>5} {:12} {:>10} {:>10} {:>11} {:>13} {:>18}",
            "model",
            "order",
            "neglects",
            "RMSE [N]",
            "RMSE [%]",
            "max err [N]",
            "Bode dev [dB]",
            "departs at [rad/s]"
        );
        // An RMSE below ten times the resolution is rounding noise: shown as "< bound".
        let below = 10.0 * RESOLUTION * self.peak;
        let shown = |x: f64, resolved: bool| {
            if resolved {
                g(x, 4)
            } else {
                format!("< {}", g(x, 1))
            }
        };
        for m in &self.models {
            let resolved = m.rmse_resolved || m.id == ModelId::Benchmark;
            let neglects: Vec<&str> = m.id.neglects().iter().map(|n| n.parameter()).collect();
            let neglects = if neglects.is_empty() {
                "-".to_string()
            } else {
                neglects.join(",")
            };
            let (rmse, pct) = if resolved {
                (m.rmse, m.rmse_pct)
            } else {
                (below, 100.0 * below / self.peak)
            };
            let departs = m.bode_departs_1db.map_or("-".to_string(), |w| g(w, 3));
            let _ = writeln!(
                out,
                "{:13} {:5} {:12} {:>10} {:>10} {:>11} {:>13} {:>18}",
                m.id.name(),
                m.id.order(),
                neglects,
                shown(rmse, resolved),
                shown(pct, resolved),
                g(m.max_abs_err, 4),
                g(m.bode_max_dev_db, 3),
                departs
            );
        }
        let _ = writeln!(
            out,
            "\nbenchmark peak F_c {} N; RMSE below {} N is below double-precision resolution",
            g(self.peak, 6),
            g(below, 1)
        );
        let _ = write!(
            out,
            "recommended: {}\n  {}",
            self.recommended.name(),
            self.reason
        );
        match &self.reduction {
            Ok(r) => {
                let table = r.table(self.experiment.tolerance_pct, self.peak, self.recommended);
                let _ = write!(out, "\n\n{table}");
            }
            Err(why) => {
                let _ = write!(out, "\n\nbalanced reduction: not possible here: {why}");
            }
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use crate::comparison::{Experiment, compare};
    use ewb_models::design::Design;

    #[test]
    fn the_table_has_a_row_per_model_the_recommendation_and_the_reduction() {
        let c = compare(&Design::default(), &Experiment::default()).unwrap();
        let table = c.table();
        let lines: Vec<&str> = table.lines().collect();
        assert!(lines[0].starts_with("model") && lines[0].ends_with("departs at [rad/s]"));
        for (line, m) in lines[1..].iter().zip(&c.models) {
            assert!(line.starts_with(m.id.name()), "{line}");
            assert_eq!(line.len(), lines[0].len(), "{line}");
        }
        assert_eq!(lines[c.models.len() + 1], "");
        let at = lines
            .iter()
            .position(|l| l.starts_with("recommended: "))
            .unwrap();
        assert_eq!(lines[at], format!("recommended: {}", c.recommended.name()));
        assert_eq!(lines[at + 1], format!("  {}", c.reason));
        assert!(
            lines[at + 3].starts_with("balanced reduction of F_c/V_m"),
            "{table}"
        );
    }
}
