//! Where a ramped input meets the supply limit: a step cut into the pieces over which the
//! clamped input is one line (part of `hybrid`: an `impl HybridStepper` block).

use super::{HybridStepper, drive};

/// At most three pieces: the clamped ramp meets each of the two limits at most once.
pub(super) type Pieces = ([(f64, f64, f64); 3], usize);

impl HybridStepper {
    /// The pieces of a step over which the clamped input is one line: (length, start
    /// value, rate), cut where V_m + dv_m t meets +-v_max.
    pub(super) fn pieces(&self, v_m: f64, dv_m: f64, h: f64) -> Pieces {
        let (mut cuts, mut n) = ([0.0; 4], 1);
        if dv_m != 0.0 {
            for limit in [-self.v_max, self.v_max] {
                let t = (limit - v_m) / dv_m;
                if t > 0.0 && t < h {
                    cuts[n] = t;
                    n += 1;
                }
            }
        }
        cuts[..n].sort_by(f64::total_cmp);
        cuts[n] = h;
        let mut pieces = ([(0.0, 0.0, 0.0); 3], 0);
        for w in cuts[..=n].windows(2).filter(|w| w[1] > w[0]) {
            let mid = v_m + dv_m * 0.5 * (w[0] + w[1]);
            let start = v_m + dv_m * w[0];
            pieces.0[pieces.1] = if mid.abs() >= self.v_max {
                (w[1] - w[0], drive(mid, self.v_max), 0.0)
            } else {
                (w[1] - w[0], start, dv_m)
            };
            pieces.1 += 1;
        }
        pieces
    }
}
