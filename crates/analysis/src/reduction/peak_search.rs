//! The H-infinity norm of an error system, max over w of |E(jw)| (the 2-norm over the
//! outputs), found by sampling and refining: a log grid, fine windows around the lightly
//! damped poles (whose peaks are as narrow as their damping, 3e-4 rad/s at 5e4 rad/s for the
//! wedge's resonance: no grid finds them), then a golden-section search around the best
//! samples.

/// Golden-section steps per refined peak (each shrinks the bracket by 0.618).
const GOLDEN_STEPS: usize = 22;
/// How many of the best samples are refined.
const REFINED: usize = 2;
/// Samples across a pole's window, which spans this many dampings each side.
const WINDOW_SAMPLES: usize = 41;
const WINDOW_DAMPINGS: f64 = 40.0;

/// A pole pair is lightly damped, its peak narrower than a grid's spacing, below this
/// |re| / im (a 200-point grid over 8 decades is spaced 9.7 %).
const LIGHTLY_DAMPED: f64 = 1e-3;

/// The frequencies [rad/s] to sample: `grid`, and a window around each lightly damped pole
/// (re, im), im > 0, of WINDOW_DAMPINGS times its damping |re| (at least 1e-12 im) each side.
pub fn frequencies(grid: &[f64], poles: &[(f64, f64)]) -> Vec<f64> {
    let mut w: Vec<f64> = grid.to_vec();
    for &(re, im) in poles
        .iter()
        .filter(|(re, im)| *im > 0.0 && re.abs() < LIGHTLY_DAMPED * im)
    {
        let width = re.abs().max(1e-12 * im) * WINDOW_DAMPINGS;
        for k in 0..WINDOW_SAMPLES {
            let x = -1.0 + 2.0 * k as f64 / (WINDOW_SAMPLES - 1) as f64;
            let omega = im + x * width;
            if omega > 0.0 {
                w.push(omega);
            }
        }
    }
    w.push(0.0);
    w.sort_by(f64::total_cmp);
    w.dedup();
    w
}

/// max |E(jw)| from the samples `values` at `w` (sorted), refined by golden-section search
/// around the REFINED best local maxima with `error` evaluated anywhere.
pub fn peak(w: &[f64], values: &[f64], error: &mut dyn FnMut(f64) -> f64) -> f64 {
    let mut best: Vec<usize> = (0..w.len())
        .filter(|&k| {
            (k == 0 || values[k] >= values[k - 1])
                && (k + 1 == w.len() || values[k] >= values[k + 1])
        })
        .collect();
    best.sort_by(|&i, &j| values[j].total_cmp(&values[i]));
    let mut top = values.iter().copied().fold(0.0, f64::max);
    for &k in best.iter().take(REFINED) {
        let (mut lo, mut hi) = (w[k.saturating_sub(1)], w[(k + 1).min(w.len() - 1)]);
        let g = 0.5 * (5f64.sqrt() - 1.0);
        let (mut x1, mut x2) = (hi - g * (hi - lo), lo + g * (hi - lo));
        let (mut f1, mut f2) = (error(x1), error(x2));
        for _ in 0..GOLDEN_STEPS {
            if f1 > f2 {
                hi = x2;
                (x2, f2) = (x1, f1);
                x1 = hi - g * (hi - lo);
                f1 = error(x1);
            } else {
                lo = x1;
                (x1, f1) = (x2, f2);
                x2 = lo + g * (hi - lo);
                f2 = error(x2);
            }
        }
        top = top.max(f1).max(f2);
    }
    top
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A resonance of damping 1e-4 at 5e4 rad/s, |1 / (w0^2 - w^2 + 2j zeta w0 w)| scaled to
    /// peak 1, is found to 1e-9 although no grid point lies within its width.
    #[test]
    fn a_narrow_resonance_is_found() {
        let (w0, re) = (5e4, -1e-4);
        let mut e = |w: f64| {
            let (x, y) = (re * re + w0 * w0 - w * w, 2.0 * -re * w);
            (2.0 * -re * w0) / (x * x + y * y).sqrt()
        };
        let grid: Vec<f64> = (0..200)
            .map(|k: i32| 10f64.powf(-2.0 + 8.0 * f64::from(k) / 199.0))
            .collect();
        let w = frequencies(&grid, &[(re, w0)]);
        let values: Vec<f64> = w.iter().map(|&x| e(x)).collect();
        let found = peak(&w, &values, &mut e);
        assert!((found - 1.0).abs() < 1e-9, "{found}");
        let grid_only: f64 = grid.iter().map(|&x| e(x)).fold(0.0, f64::max);
        assert!(grid_only < 1e-3, "{grid_only}");
    }
}
