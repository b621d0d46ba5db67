//! The comparison over a grid of designs (`ewb sweep`): one or two settings varied on top of
//! a base design, every grid point compared on all cores. A design the models cannot use is
//! kept in the table, marked invalid with the reason; a self-locking one is compared and
//! marked.

use crate::comparison::{CompareError, Comparison, Experiment, compare};
use crate::design_file::DesignFile;
use ewb_models::brake::ModelId;
use ewb_models::brake::parameters::Warning;
use ewb_models::design::Design;
use serde_json::{Value, json};
use std::sync::Mutex;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::Instant;

/// At most this many points along one axis, and in a whole grid.
pub const MAX_POINTS: usize = 100_000;

/// How the points of an axis are spaced.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Scale {
    Lin,
    Log,
}

/// One varied setting: `NAME=LO:HI:log|lin:N`.
#[derive(Clone, Debug, PartialEq)]
pub struct Axis {
    pub name: String,
    pub lo: f64,
    pub hi: f64,
    pub scale: Scale,
    pub points: usize,
}

impl Axis {
    /// Parses `NAME=LO:HI:log|lin:N`; the name must be a real or integer setting of a design.
    pub fn parse(text: &str) -> Result<Axis, String> {
        let form = "NAME=LO:HI:log|lin:N, e.g. L_m=1e-4:5e-2:log:50";
        let (name, range) = text
            .split_once('=')
            .ok_or_else(|| format!("--vary takes {form}, got {text:?}"))?;
        let name = name.trim();
        if !Design::is_numeric(name) {
            let names: Vec<&str> = Design::names()
                .into_iter()
                .filter(|n| Design::is_numeric(n))
                .collect();
            return Err(format!(
                "--vary {name:?}: it is not a numeric parameter; those are {}",
                names.join(", ")
            ));
        }
        let parts: Vec<&str> = range.split(':').map(str::trim).collect();
        let [lo, hi, scale, points] = parts[..] else {
            return Err(format!("--vary takes {form}, got {text:?}"));
        };
        let number = |s: &str, what: &str| -> Result<f64, String> {
            s.parse::<f64>()
                .ok()
                .filter(|x| x.is_finite())
                .ok_or_else(|| format!("--vary {name}: {what} = {s:?} is not a finite number"))
        };
        let (lo, hi) = (number(lo, "LO")?, number(hi, "HI")?);
        let scale = match scale {
            "lin" => Scale::Lin,
            "log" => Scale::Log,
            other => {
                return Err(format!(
                    "--vary {name}: the scale {other:?} is not allowed: it must be lin or log"
                ));
            }
        };
        if scale == Scale::Log && (lo <= 0.0 || hi <= 0.0) {
            return Err(format!(
                "--vary {name}: a log scale needs LO > 0 and HI > 0, got {lo:?} and {hi:?}"
            ));
        }
        let points = points
            .parse::<usize>()
            .ok()
            .filter(|n| (1..=MAX_POINTS).contains(n))
            .ok_or_else(|| {
                format!("--vary {name}: N = {points:?} is not allowed: it must be an integer from 1 to {MAX_POINTS}")
            })?;
        if lo > hi {
            return Err(format!(
                "--vary {name}: LO = {lo:?} is above HI = {hi:?}: give the range from low to \
                 high"
            ));
        }
        let axis = Axis {
            name: name.to_string(),
            lo,
            hi,
            scale,
            points,
        };
        // n_faces is a count: every point must be one (the FMUs refuse others).
        if name == "n_faces"
            && let Some(k) = (0..points).find(|&k| axis.value(k).fract() != 0.0)
        {
            return Err(format!(
                "--vary n_faces: point {k} is {:?}, and n_faces takes whole numbers: use lin \
                 with whole LO and HI and (HI - LO) a multiple of N - 1",
                axis.value(k)
            ));
        }
        Ok(axis)
    }

    /// The value of point `k`: LO + k (HI - LO)/(N - 1), or the same in log10; the ends exact.
    pub fn value(&self, k: usize) -> f64 {
        if self.points == 1 || k == 0 {
            return self.lo;
        }
        if k + 1 == self.points {
            return self.hi;
        }
        let f = k as f64 / (self.points - 1) as f64;
        match self.scale {
            Scale::Lin => self.lo + f * (self.hi - self.lo),
            Scale::Log => libm::pow(
                10.0,
                libm::log10(self.lo) + f * (libm::log10(self.hi) - libm::log10(self.lo)),
            ),
        }
    }

    fn to_json(&self) -> Value {
        json!({
            "name": self.name,
            "lo": self.lo,
            "hi": self.hi,
            "scale": if self.scale == Scale::Log { "log" } else { "lin" },
            "points": self.points,
            "values": (0..self.points).map(|k| self.value(k)).collect::<Vec<_>>(),
        })
    }
}

/// What became of one grid point.
#[derive(Clone, Debug, PartialEq)]
pub enum Outcome {
    /// Compared; `self_locking` marks a wedge with mu >= tan(alpha).
    Compared {
        comparison: Box<Comparison>,
        self_locking: bool,
    },
    /// The models cannot use the design: why.
    Invalid(String),
    /// The design is valid but its comparison failed (e.g. the pads chatter): why.
    Failed(String),
}

/// One grid point: its index (row-major, the first axis slowest), values and outcome.
#[derive(Clone, Debug, PartialEq)]
pub struct Point {
    pub index: usize,
    pub values: Vec<f64>,
    pub outcome: Outcome,
}

/// A grid over one or two axes.
#[derive(Clone, Debug, PartialEq)]
pub struct Sweep {
    pub base: Design,
    pub axes: Vec<Axis>,
    pub experiment: Experiment,
}

impl Sweep {
    pub fn new(base: Design, axes: Vec<Axis>, experiment: Experiment) -> Result<Sweep, String> {
        if axes.is_empty() || axes.len() > 2 {
            return Err(format!(
                "a sweep varies one or two parameters (--vary), not {}",
                axes.len()
            ));
        }
        if axes.len() == 2 && axes[0].name == axes[1].name {
            return Err(format!("--vary {} is given twice", axes[0].name));
        }
        let size = axes.iter().map(|a| a.points).product::<usize>();
        if size > MAX_POINTS {
            return Err(format!("the grid has {size} points: at most {MAX_POINTS}"));
        }
        experiment.check()?;
        Ok(Sweep {
            base,
            axes,
            experiment,
        })
    }

    /// The number of grid points.
    pub fn size(&self) -> usize {
        self.axes.iter().map(|a| a.points).product()
    }

    /// The values of grid point `index`.
    pub fn values(&self, index: usize) -> Vec<f64> {
        let mut rest = index;
        let mut values = vec![0.0; self.axes.len()];
        for (k, axis) in self.axes.iter().enumerate().rev() {
            values[k] = axis.value(rest % axis.points);
            rest /= axis.points;
        }
        values
    }

    /// Compares grid point `index`.
    pub fn point(&self, index: usize) -> Point {
        let values = self.values(index);
        let mut design = self.base;
        let set = self.axes.iter().zip(&values).try_for_each(|(axis, &v)| {
            let value = if axis.name == "n_faces" {
                json!(v.round() as i64)
            } else {
                json!(v)
            };
            design.set(&axis.name, &value)
        });
        let outcome = match set
            .map_err(CompareError::Invalid)
            .and_then(|()| compare(&design, &self.experiment))
        {
            Ok(c) => Outcome::Compared {
                self_locking: c
                    .warnings
                    .iter()
                    .any(|w| matches!(w, Warning::SelfLocking { .. })),
                comparison: Box::new(c),
            },
            Err(CompareError::Invalid(why)) => Outcome::Invalid(why),
            Err(CompareError::Failed(why)) => Outcome::Failed(why),
        };
        Point {
            index,
            values,
            outcome,
        }
    }

    /// Compares the grid points `rows` on `threads` threads, reporting progress (done,
    /// total, seconds elapsed) now and then.
    pub fn run(
        &self,
        rows: std::ops::Range<usize>,
        threads: usize,
        progress: &(dyn Fn(usize, usize, f64) + Sync),
    ) -> Vec<Point> {
        let rows = rows.start.min(self.size())..rows.end.min(self.size());
        let total = rows.len();
        let next = AtomicUsize::new(rows.start);
        let done = AtomicUsize::new(0);
        let points = Mutex::new(Vec::with_capacity(total));
        let start = Instant::now();
        // Report at every 1/20 of the grid.
        let every = total.div_ceil(20).max(1);
        std::thread::scope(|s| {
            for _ in 0..threads.clamp(1, total.max(1)) {
                s.spawn(|| {
                    let mut mine = Vec::new();
                    loop {
                        let index = next.fetch_add(1, Ordering::Relaxed);
                        if index >= rows.end {
                            break;
                        }
                        mine.push(self.point(index));
                        let n = done.fetch_add(1, Ordering::Relaxed) + 1;
                        if n.is_multiple_of(every) || n == total {
                            progress(n, total, start.elapsed().as_secs_f64());
                        }
                    }
                    points
                        .lock()
                        .unwrap_or_else(std::sync::PoisonError::into_inner)
                        .extend(mine);
                });
            }
        });
        let mut points = points
            .into_inner()
            .unwrap_or_else(std::sync::PoisonError::into_inner);
        points.sort_by_key(|p| p.index);
        points
    }

    /// The table as JSON: the axes, the base design, the experiment and one row per point.
    pub fn to_json(&self, points: &[Point]) -> Value {
        let e = &self.experiment;
        let rows: Vec<Value> = points.iter().map(|p| self.row_json(p)).collect();
        json!({
            "axes": self.axes.iter().map(Axis::to_json).collect::<Vec<_>>(),
            "size": self.size(),
            "base_design": self.base.entries(),
            "experiment": {
                "input": e.input.name(),
                "voltage_V": e.voltage,
                "duration_s": e.duration,
                "step_s": e.step,
                "tolerance_pct": e.tolerance_pct,
                "bandwidth_rad_s": e.bandwidth,
                "frequencies": e.frequencies,
            },
            "models": e.models.iter().map(|m| m.name()).collect::<Vec<_>>(),
            "rows": rows,
        })
    }

    fn row_json(&self, p: &Point) -> Value {
        let mut row = json!({ "index": p.index });
        for (axis, v) in self.axes.iter().zip(&p.values) {
            row[axis.name.as_str()] = json!(v);
        }
        let (status, message) = match &p.outcome {
            Outcome::Compared { self_locking, .. } => {
                (if *self_locking { "self-locking" } else { "ok" }, "")
            }
            Outcome::Invalid(why) => ("invalid", why.as_str()),
            Outcome::Failed(why) => ("failed", why.as_str()),
        };
        row["status"] = json!(status);
        row["message"] = json!(message);
        let Outcome::Compared { comparison: c, .. } = &p.outcome else {
            row["recommended"] = Value::Null;
            return row;
        };
        row["recommended"] = json!(c.recommended.name());
        // The least order of a balanced model of F_c whose bound certifies the tolerance.
        row["least_balanced_order"] = c
            .reduction
            .as_ref()
            .ok()
            .and_then(|r| r.least_order)
            .map_or(Value::Null, |n| json!(n));
        row["benchmark_peak_F_c_N"] = json!(c.peak);
        let by_model = |f: &dyn Fn(&crate::comparison::ModelFigures) -> Value| -> Value {
            c.models
                .iter()
                .map(|m| (m.id.name().to_string(), f(m)))
                .collect::<serde_json::Map<_, _>>()
                .into()
        };
        row["rmse_pct"] = by_model(&|m| json!(m.rmse_pct));
        row["bode_max_dev_dB"] = by_model(&|m| json!(m.bode_max_dev_db));
        row
    }

    /// The table as CSV: the varied values, status, recommended model, each model's RMSE [%]
    /// and Bode deviation [dB], and the message of an invalid or failed point.
    pub fn to_csv(&self, points: &[Point]) -> String {
        let models: Vec<ModelId> = self.experiment.models.clone();
        let mut header: Vec<String> = self.axes.iter().map(|a| a.name.clone()).collect();
        header.extend([
            "status".into(),
            "recommended".into(),
            "least_balanced_order".into(),
        ]);
        header.extend(models.iter().map(|m| format!("{m}_rmse_pct")));
        header.extend(models.iter().map(|m| format!("{m}_bode_max_dev_dB")));
        header.push("message".into());
        let mut out = header.join(",") + "\n";
        for p in points {
            let row = self.row_json(p);
            let mut cells: Vec<String> = p.values.iter().map(|v| format!("{v:e}")).collect();
            cells.push(row["status"].as_str().unwrap_or("").into());
            cells.push(row["recommended"].as_str().unwrap_or("").into());
            cells.push(
                row["least_balanced_order"]
                    .as_u64()
                    .map_or(String::new(), |n| n.to_string()),
            );
            for key in ["rmse_pct", "bode_max_dev_dB"] {
                for m in &models {
                    cells.push(
                        row[key][m.name()]
                            .as_f64()
                            .map_or(String::new(), |v| format!("{v:e}")),
                    );
                }
            }
            // The message quoted, inner quotes doubled (RFC 4180).
            let message = row["message"].as_str().unwrap_or("");
            cells.push(if message.is_empty() {
                String::new()
            } else {
                format!("\"{}\"", message.replace('"', "\"\""))
            });
            out += &(cells.join(",") + "\n");
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn axes_parse_and_space() {
        let a = Axis::parse("L_m=1e-4:1e-2:log:3").unwrap();
        assert_eq!((a.value(0), a.value(2)), (1e-4, 1e-2));
        assert!((a.value(1) - 1e-3).abs() < 1e-18);
        let b = Axis::parse("mu=0.1:0.5:lin:5").unwrap();
        assert!((b.value(1) - 0.2).abs() < 1e-15);
        for (text, message) in [
            ("L_m", "--vary takes NAME=LO:HI:log|lin:N"),
            ("Q=1:2:lin:3", "\"Q\": it is not a numeric parameter"),
            (
                "contact=1:2:lin:2",
                "\"contact\": it is not a numeric parameter",
            ),
            ("L_m=0:1:log:3", "a log scale needs LO > 0"),
            ("L_m=1:2:cubic:3", "the scale \"cubic\" is not allowed"),
            ("L_m=1:x:lin:3", "HI = \"x\" is not a finite number"),
            ("L_m=1:2:lin:0", "N = \"0\" is not allowed"),
        ] {
            let err = Axis::parse(text).unwrap_err();
            assert!(err.contains(message), "{text}: {err}");
        }
    }

    #[test]
    fn grid_marks_invalid_and_self_locking_points() {
        // The wedge self-locks where mu >= tan(alpha); K_a = 0 is invalid.
        let experiment = Experiment {
            duration: 0.05,
            frequencies: 20,
            ..Experiment::default()
        };
        let tan_alpha = libm::tan(Design::default().parameters.alpha);
        let axes = vec![
            Axis::parse(&format!("mu=0.1:{}:lin:2", 1.2 * tan_alpha)).unwrap(),
            Axis::parse("K_a=0:1e8:lin:2").unwrap(),
        ];
        let sweep = Sweep::new(Design::default(), axes, experiment).unwrap();
        let points = sweep.run(0..sweep.size(), 2, &|_, _, _| {});
        assert_eq!(points.len(), 4);
        let status: Vec<&str> = points
            .iter()
            .map(|p| match &p.outcome {
                Outcome::Compared {
                    self_locking: false,
                    ..
                } => "ok",
                Outcome::Compared {
                    self_locking: true, ..
                } => "self-locking",
                Outcome::Invalid(why) => {
                    assert!(why.contains("K_a = 0.0"), "{why}");
                    "invalid"
                }
                Outcome::Failed(_) => "failed",
            })
            .collect();
        assert_eq!(status[0], "invalid");
        assert_eq!(status[1], "ok");
        assert_eq!(status[2], "invalid");
        assert!(matches!(status[3], "self-locking" | "failed"), "{status:?}");
        let csv = sweep.to_csv(&points);
        assert_eq!(csv.lines().count(), 5);
        assert!(csv.lines().nth(1).unwrap().contains(",invalid,,"));
    }
}
