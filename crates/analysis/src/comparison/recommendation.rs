//! The recommendation: the simplest model accurate enough, and why, in words.

use super::*;

/// The lowest-order ROM whose RMSE and Bode deviation are within the limits (ties: the
/// smaller RMSE), or the benchmark; and why, in compare_roms.py's words.
pub(super) fn recommend(rows: &[ModelFigures], e: &Experiment) -> (ModelId, String) {
    let tol = python_repr(e.tolerance_pct);
    let band = g(e.bandwidth, 6);
    let roms = &rows[1..];
    let ok = roms
        .iter()
        .filter(|r| r.rmse_pct <= e.tolerance_pct && r.bode_max_dev_db <= 1.0);
    let Some(best) = ok.min_by(|a, b| {
        (a.id.order(), a.rmse_pct)
            .partial_cmp(&(b.id.order(), b.rmse_pct))
            .unwrap_or(std::cmp::Ordering::Equal)
    }) else {
        let worst: Vec<String> = roms
            .iter()
            .map(|r| {
                format!(
                    "{} ({} %, {} dB)",
                    r.id,
                    g(r.rmse_pct, 3),
                    g(r.bode_max_dev_db, 3)
                )
            })
            .collect();
        return (
            ModelId::Benchmark,
            format!(
                "no ROM keeps its F_c RMSE within {tol} % and its Bode magnitude within 1 dB \
                 up to {band} rad/s: {}",
                worst.join(", ")
            ),
        );
    };
    let mut simpler: Vec<&ModelFigures> = roms
        .iter()
        .filter(|r| r.id.order() < best.id.order())
        .collect();
    simpler.sort_by_key(|r| r.id.order());
    let why_not: Vec<String> = simpler
        .iter()
        .map(|r| {
            let mut fails = Vec::new();
            if r.rmse_pct > e.tolerance_pct {
                fails.push(format!("RMSE {} % > {tol} %", g(r.rmse_pct, 3)));
            }
            if r.bode_max_dev_db > 1.0 {
                fails.push(format!(
                    "Bode deviation {} dB > 1 dB",
                    g(r.bode_max_dev_db, 3)
                ));
            }
            format!(
                "{} (order {}) fails: {}",
                r.id,
                r.id.order(),
                fails.join(", ")
            )
        })
        .collect();
    let neglects: Vec<&str> = best.id.neglects().iter().map(|n| n.parameter()).collect();
    let mut reason = format!(
        "{} is the lowest-order model (order {}, neglecting {}) whose F_c RMSE ({} % of the \
         benchmark's peak) is within {tol} % and whose Bode magnitude stays within {} dB \
         (<= 1 dB) of the benchmark's up to {band} rad/s",
        best.id,
        best.id.order(),
        neglects.join(" and "),
        g(best.rmse_pct, 3),
        g(best.bode_max_dev_db, 2),
    );
    if !why_not.is_empty() {
        reason += &format!(". Simpler: {}", why_not.join("; "));
    }
    (best.id, reason)
}
