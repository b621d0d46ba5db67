//! Which ROM is accurate enough for a design: the comparison of scripts/compare_roms.py
//! (the paper's Figs. 2-5 and Table 2), computed from the models themselves.
//!
//! compare_roms.py steps the seven FMUs with fmpy; this module steps the same models the
//! same way (the exact stepping the FMUs use, [`HybridStepper`] with the design's contact law
//! and supply limit) under the same input at the same communication points as fmpy's
//! `simulate_fmu` makes them, so the two give the same numbers (to 1e-9 relative, tested in
//! tests/python/test_compare.py). Its frequency responses are the double-double solves of
//! [`frequency`](ewb_models::numerics::frequency), which agree with the report's 30-digit mpmath solves.

use crate::design_file::DesignFile;
use ewb_models::brake::design::{Control, Design};
use ewb_models::brake::parameters::Warning;
use ewb_models::brake::{F_C, ModelId};
use ewb_models::hybrid::HybridStepper;
use ewb_models::numerics::frequency::{frequency_response, logspace};
use nalgebra::Complex;
use serde_json::{Value, json};

/// The FMUs' F_c is exact to within 5e-15 of its peak; the difference of two models is
/// resolved to twice that. A smaller RMSE cannot be told from 0 (as in compare_roms.py).
pub const RESOLUTION: f64 = 1e-14;

/// The report's frequency grid: `FREQUENCIES` points from 1e-2 to 1e6 rad/s.
pub const FREQUENCIES: usize = 641;

/// The frequency grid's ends [rad/s] (log-spaced between them).
pub const FREQUENCY_RANGE: (f64, f64) = (1e-2, 1e6);

/// The most frequencies: 1e5 take about 2 s per design on this machine (641: 13 ms).
pub const MAX_FREQUENCIES: usize = 100_000;

/// The largest number of communication steps of one run.
pub const MAX_STEPS: f64 = 1e7;

/// The input the models are driven with.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum InputKind {
    /// V from t = 0.
    Step,
    /// V sin(2 pi (f0 t + (f1 - f0) t^2 / (2 T))), 0.1 to 20 Hz, sampled at the steps.
    Chirp,
    /// Levels uniform in [-V, V] held 0.1 s each, from SplitMix64 seeded with `seed`.
    Random { seed: u64 },
}

impl InputKind {
    pub fn name(self) -> &'static str {
        match self {
            InputKind::Step => "step",
            InputKind::Chirp => "chirp",
            InputKind::Random { .. } => "random",
        }
    }
}

/// What the comparison runs and how it judges: compare_roms.py's options.
#[derive(Clone, Debug, PartialEq)]
pub struct Experiment {
    pub input: InputKind,
    /// Input amplitude [V].
    pub voltage: f64,
    /// Simulated time [s].
    pub duration: f64,
    /// Communication step [s].
    pub step: f64,
    /// Largest acceptable RMSE of F_c, in % of the benchmark's peak.
    pub tolerance_pct: f64,
    /// Frequency [rad/s] up to which the Bode magnitude must stay within 1 dB.
    pub bandwidth: f64,
    /// The models compared, the benchmark first.
    pub models: Vec<ModelId>,
    /// How many frequencies, log-spaced from 1e-2 to 1e6 rad/s.
    pub frequencies: usize,
    /// Whether the comparison keeps the frequency responses for its report (`--responses`).
    pub keep_responses: bool,
}

impl Default for Experiment {
    fn default() -> Self {
        Experiment {
            input: InputKind::Step,
            voltage: 12.0,
            duration: 2.0,
            step: 1e-3,
            tolerance_pct: 1.0,
            bandwidth: 1e3,
            models: ModelId::ALL.to_vec(),
            frequencies: FREQUENCIES,
            keep_responses: false,
        }
    }
}

impl Experiment {
    /// Checks the options; an error names the offending value (compare_roms.py's messages).
    pub fn check(&self) -> Result<(), String> {
        for (name, v, positive) in [
            ("voltage", self.voltage, false),
            ("duration", self.duration, true),
            ("step", self.step, true),
            ("tolerance-pct", self.tolerance_pct, true),
        ] {
            if !v.is_finite() || (positive && v <= 0.0) {
                return Err(format!(
                    "--{name} = {v:?} is not allowed: it must be a finite number{}",
                    if positive { " > 0" } else { "" }
                ));
            }
        }
        if self.step > self.duration {
            return Err(format!(
                "--step = {:?} s is longer than --duration = {:?} s",
                self.step, self.duration
            ));
        }
        if self.duration / self.step > MAX_STEPS {
            return Err(format!(
                "--duration / --step = {:.3e} steps: at most 1e7",
                self.duration / self.step
            ));
        }
        if !(2..=MAX_FREQUENCIES).contains(&self.frequencies) {
            return Err(format!(
                "--frequencies = {} is not allowed: it must be an integer from 2 to \
                 {MAX_FREQUENCIES}",
                self.frequencies
            ));
        }
        // The deviation is checked on the grid: a bandwidth beyond it would be reported as
        // met without a frequency checked there.
        let (lowest, highest) = FREQUENCY_RANGE;
        if !(self.bandwidth.is_finite() && (lowest..=highest).contains(&self.bandwidth)) {
            return Err(format!(
                "--bandwidth = {:?} rad/s is not allowed: it must lie within the frequency \
                 grid, {lowest:e} to {highest:e} rad/s",
                self.bandwidth
            ));
        }
        if self.models.len() < 2 {
            return Err(
                "--models names no model to compare with the benchmark: give one \
                        or more of EwbRom1 ... EwbRom6 (or leave --models out for all)"
                    .into(),
            );
        }
        if self.models.first() != Some(&ModelId::Benchmark) {
            return Err("the benchmark must be the first model compared".into());
        }
        Ok(())
    }

    /// The input as a table of (time, value) with repeated times at jumps, as compare_roms.py
    /// gives it to fmpy.
    fn table(&self) -> Vec<(f64, f64)> {
        let (t_end, v) = (self.duration, self.voltage);
        match self.input {
            InputKind::Step => vec![(0.0, v), (t_end, v)],
            InputKind::Chirp => {
                let n = (t_end / self.step).round() as usize;
                let (f0, f1) = (0.1, 20.0);
                (0..=n)
                    .map(|k| {
                        let t = k as f64 * self.step;
                        let phase = f0 * t + (f1 - f0) * t * t / (2.0 * t_end);
                        (t, v * libm::sin(2.0 * std::f64::consts::PI * phase))
                    })
                    .collect()
            }
            InputKind::Random { seed } => {
                // numpy's arange(0, t_end, 0.1): ceil(t_end / 0.1) edges k 0.1.
                let edges = (t_end / 0.1).ceil() as usize;
                let mut rng = SplitMix64(seed);
                let a = v.abs();
                let levels: Vec<f64> = (0..edges).map(|_| -a + 2.0 * a * rng.unit()).collect();
                let mut table = Vec::with_capacity(2 * edges + 1);
                for (k, &level) in levels.iter().enumerate() {
                    let t = k as f64 * 0.1;
                    if k > 0 {
                        table.push((t, levels[k - 1]));
                    }
                    table.push((t, level));
                }
                table.push((t_end, levels.last().copied().unwrap_or(0.0)));
                table
            }
        }
    }

    /// The communication steps (start, length, input value held) as fmpy's `simulate_fmu`
    /// makes them for an FMU that handles variable steps: the regular points k h, cut at
    /// the input's jumps and at the stop time, with the value its `Input.interpolate` gives
    /// after an event.
    pub fn schedule(&self) -> Vec<(f64, f64, f64)> {
        let table = self.table();
        let times: Vec<f64> = table.iter().map(|&(t, _)| t).collect();
        let events: Vec<f64> = times
            .windows(2)
            .filter(|p| p[0] == p[1])
            .map(|p| p[0])
            .collect();
        let (t_end, h) = (self.duration, self.step);
        let mut steps = Vec::with_capacity((t_end / h).ceil() as usize + events.len() + 1);
        let (mut time, mut n_steps, mut upcoming) = (0.0_f64, 0_u64, 0_usize);
        while !(time > t_end || isclose(time, t_end)) && (steps.len() as f64) <= 2.0 * MAX_STEPS {
            let next_regular = (n_steps + 1) as f64 * h;
            let mut next = next_regular;
            // fmpy's Input.nextEvent: the first event after `time` (time only grows).
            while upcoming < events.len()
                && (events[upcoming] <= time || isclose(events[upcoming], time))
            {
                upcoming += 1;
            }
            let event = events.get(upcoming).copied().unwrap_or(f64::INFINITY);
            if next > event && !isclose(next, event) {
                next = event;
            }
            if next > t_end && !isclose(next, t_end) {
                next = t_end;
            }
            steps.push((time, next - time, interpolate(&table, time)));
            time = next;
            if isclose(time, next_regular) {
                n_steps += 1;
            }
        }
        steps
    }
}

/// Python's math.isclose with its defaults (relative tolerance 1e-9), which fmpy uses.
fn isclose(a: f64, b: f64) -> bool {
    a == b || (a - b).abs() <= 1e-9 * a.abs().max(b.abs())
}

/// The value fmpy's `Input.interpolate` gives at `time` (continuous, after an event).
fn interpolate(table: &[(f64, f64)], time: f64) -> f64 {
    let n = table.len();
    // numpy's searchsorted (left): the first index with t >= time.
    let mut i0 = table.partition_point(|&(t, _)| t < time);
    if i0 == 0 {
        return table[0].1;
    }
    if i0 == n {
        return table[n - 1].1;
    }
    if isclose(time, table[i0].0) && i0 < n - 1 && isclose(table[i0].0, table[i0 + 1].0) {
        while i0 < n - 1 && isclose(table[i0].0, table[i0 + 1].0) {
            i0 += 1;
        }
        return table[i0].1;
    }
    let ((t0, v0), (t1, v1)) = (table[i0 - 1], table[i0]);
    let w0 = (t1 - time) / (t1 - t0);
    let w1 = 1.0 - w0;
    w0 * v0 + w1 * v1
}

/// SplitMix64 (Steele, Lea and Flood 2014): the random input's generator, small enough to be
/// the same in Rust and Python (compare_roms.py).
struct SplitMix64(u64);

impl SplitMix64 {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in [0, 1): the top 53 bits.
    fn unit(&mut self) -> f64 {
        (self.next() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }
}

/// One model's figures against the benchmark.
#[derive(Clone, Debug, PartialEq)]
pub struct ModelFigures {
    pub id: ModelId,
    pub rmse: f64,
    pub rmse_pct: f64,
    pub rmse_resolved: bool,
    pub max_abs_err: f64,
    pub bode_max_dev_db: f64,
    pub bode_max_phase_dev_deg: f64,
    pub bode_departs_1db: Option<f64>,
    pub dc_gain: f64,
}

/// The comparison of one design.
#[derive(Clone, Debug, PartialEq)]
pub struct Comparison {
    pub design: Design,
    pub experiment: Experiment,
    pub samples: usize,
    pub peak: f64,
    pub models: Vec<ModelFigures>,
    pub recommended: ModelId,
    pub reason: String,
    /// The design's warnings (a self-locking wedge), once each.
    pub warnings: Vec<Warning>,
    /// The frequencies [rad/s] and each model's F_c/V_m at them, if the experiment keeps
    /// them.
    pub frequency_response: Option<Responses>,
}

/// Why a design was not compared.
#[derive(Clone, Debug, PartialEq)]
pub enum CompareError {
    /// The options, or the design for one of the models, are not allowed: why.
    Invalid(String),
    /// The design is valid but its comparison failed (force-request mode, pads that never
    /// touch, a step that fails): why.
    Failed(String),
}

impl std::fmt::Display for CompareError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            CompareError::Invalid(why) | CompareError::Failed(why) => f.write_str(why),
        }
    }
}

impl std::error::Error for CompareError {}

/// Compares the ROMs of `experiment.models` with the benchmark for `design`.
pub fn compare(design: &Design, experiment: &Experiment) -> Result<Comparison, CompareError> {
    experiment.check().map_err(CompareError::Invalid)?;
    let mut warnings = Vec::new();
    for &id in &experiment.models {
        let found = design
            .validate(id)
            .map_err(|e| CompareError::Invalid(format!("{id}: {e}")))?;
        for w in found {
            if !warnings.contains(&w) {
                warnings.push(w);
            }
        }
    }
    compare_valid(design, experiment, warnings).map_err(CompareError::Failed)
}

/// The comparison of a design valid for every model compared, with its warnings.
fn compare_valid(
    design: &Design,
    experiment: &Experiment,
    warnings: Vec<Warning>,
) -> Result<Comparison, String> {
    if design.control == Control::Force {
        return Err(
            "control = force is not allowed here: the comparison drives the motor \
                    voltage V_m (control = voltage)"
                .into(),
        );
    }
    let schedule = experiment.schedule();
    // The benchmark's F_c is kept; each ROM's error is summed as it is stepped.
    let mut bench = Vec::with_capacity(schedule.len() + 1);
    run(experiment.models[0], design, &schedule, |_, f| {
        bench.push(f)
    })?;
    let errors = experiment
        .models
        .iter()
        .map(|&id| {
            let (mut sum, mut max_abs) = (0.0, 0.0_f64);
            if id == experiment.models[0] {
                // The reference against itself.
                return Ok((sum, max_abs));
            }
            run(id, design, &schedule, |k, f| {
                let e = f - bench[k];
                sum += e * e;
                max_abs = max_abs.max(e.abs());
            })?;
            Ok(((sum / bench.len() as f64).sqrt(), max_abs))
        })
        .collect::<Result<Vec<_>, String>>()?;
    let peak = bench.iter().fold(0.0_f64, |m, f| m.max(f.abs()));
    if peak == 0.0 {
        return Err(format!(
            "the benchmark's F_c stays 0 under this input (the pads never touch the disc): \
             there is nothing to compare; touch the disc (a smaller x_gap = {:?} m, a longer \
             --duration, a larger --voltage)",
            design.x_gap
        ));
    }
    let (w, responses) = responses(design, experiment);
    let models = experiment
        .models
        .iter()
        .zip(&errors)
        .zip(&responses)
        .map(|((&id, &(rmse, max_abs)), response)| {
            let (mut dev, mut phase, mut departs) = (0.0_f64, 0.0_f64, None);
            for ((h, hb), &omega) in response.iter().zip(&responses[0]).zip(&w) {
                let ratio = h / hb;
                let db = 20.0 * libm::log10(libm::hypot(ratio.re, ratio.im));
                if omega <= experiment.bandwidth {
                    dev = dev.max(db.abs());
                    phase = phase.max(ratio.arg().to_degrees().abs());
                }
                if departs.is_none() && db.abs() > 1.0 {
                    departs = Some(omega);
                }
            }
            ModelFigures {
                id,
                rmse,
                rmse_pct: 100.0 * rmse / peak,
                rmse_resolved: rmse > 10.0 * RESOLUTION * peak,
                max_abs_err: max_abs,
                bode_max_dev_db: dev,
                bode_max_phase_dev_deg: phase,
                bode_departs_1db: departs,
                dc_gain: response[0].norm(),
            }
        })
        .collect::<Vec<_>>();
    let (recommended, reason) = recommend(&models, experiment);
    Ok(Comparison {
        design: *design,
        experiment: experiment.clone(),
        samples: schedule.len() + 1,
        peak,
        models,
        recommended,
        reason,
        warnings,
        frequency_response: experiment.keep_responses.then_some((w, responses)),
    })
}

/// Frequencies [rad/s] and each compared model's F_c/V_m at them.
pub type Responses = (Vec<f64>, Vec<Vec<Complex<f64>>>);

/// The report's frequencies [rad/s] and each compared model's F_c/V_m at them (with the pads
/// on the disc: the paper's linear model).
pub fn responses(design: &Design, experiment: &Experiment) -> Responses {
    let w = logspace(-2.0, 6.0, experiment.frequencies);
    let responses = experiment
        .models
        .iter()
        .map(|id| frequency_response(&id.state_space(&design.parameters), F_C, &w))
        .collect();
    (w, responses)
}

/// Steps model `id` through `schedule`, handing `sample` the index and F_c of each sample
/// (t = 0 and after each step).
fn run(
    id: ModelId,
    design: &Design,
    schedule: &[(f64, f64, f64)],
    mut sample: impl FnMut(usize, f64),
) -> Result<(), String> {
    let fail = |e: String| format!("{id}: {e}");
    let mut stepper = HybridStepper::new(id, &design.parameters, design.contact, design.v_max)
        .map_err(|e| fail(e.to_string()))?;
    if design.x_gap > 0.0 {
        stepper.set_state(&design.rest_state(id));
    }
    let first = schedule.first().map_or(0.0, |s| s.2);
    sample(0, stepper.output(F_C, first));
    for (k, &(t, h, v)) in schedule.iter().enumerate() {
        stepper
            .step(v, 0.0, h)
            .map_err(|e| fail(format!("the step at t = {t} s: {e}")))?;
        // fmpy reads the output after the step, before it sets the next step's input.
        sample(k + 1, stepper.output(F_C, v));
    }
    Ok(())
}

/// The lowest-order ROM whose RMSE and Bode deviation are within the limits (ties: the
/// smaller RMSE), or the benchmark; and why, in compare_roms.py's words.
fn recommend(rows: &[ModelFigures], e: &Experiment) -> (ModelId, String) {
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

/// `x` as Python formats it with `{x:.{precision}g}`.
pub fn g(x: f64, precision: usize) -> String {
    if !x.is_finite() || x == 0.0 {
        return special(x, "");
    }
    let p = precision.max(1);
    let sci = format!("{:.*e}", p - 1, x);
    let (mantissa, exponent) = split_exponent(&sci);
    if exponent < -4 || exponent >= p as i32 {
        scientific(strip_zeros(mantissa), exponent)
    } else {
        let decimals = (p as i32 - 1 - exponent).max(0) as usize;
        strip_zeros(&format!("{x:.decimals$}")).to_string()
    }
}

/// `x` as Python prints a float (`{x}`, its repr): the shortest round-trip digits, in fixed
/// notation from 1e-4 to 1e16, scientific outside.
pub fn python_repr(x: f64) -> String {
    if !x.is_finite() || x == 0.0 {
        return special(x, ".0");
    }
    let sci = format!("{x:e}");
    let (mantissa, exponent) = split_exponent(&sci);
    if (-4..16).contains(&exponent) {
        let s = format!("{x}");
        if s.contains('.') { s } else { format!("{s}.0") }
    } else {
        scientific(mantissa, exponent)
    }
}

/// Python's text of nan, inf, -inf, and of a zero (with `zero_suffix`: "0" for `g`, "0.0"
/// for repr).
fn special(x: f64, zero_suffix: &str) -> String {
    if x.is_nan() {
        "nan".into()
    } else if x.is_infinite() {
        if x > 0.0 { "inf".into() } else { "-inf".into() }
    } else if x.is_sign_negative() {
        format!("-0{zero_suffix}")
    } else {
        format!("0{zero_suffix}")
    }
}

/// Rust's `1.5e3` as mantissa and exponent.
fn split_exponent(sci: &str) -> (&str, i32) {
    let (mantissa, exponent) = sci.split_once('e').unwrap_or((sci, "0"));
    (mantissa, exponent.parse().unwrap_or(0))
}

/// Python's scientific notation: `1.5e+03`, at least two exponent digits.
fn scientific(mantissa: &str, exponent: i32) -> String {
    let sign = if exponent < 0 { '-' } else { '+' };
    format!("{mantissa}e{sign}{:02}", exponent.abs())
}

fn strip_zeros(s: &str) -> &str {
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.')
    } else {
        s
    }
}

impl Comparison {
    /// The report in report.json's schema (without plots: `ewb compare` draws none), with
    /// the frequency responses if the experiment kept them.
    pub fn to_json(&self) -> Value {
        let e = &self.experiment;
        let mut input = json!({
            "kind": e.input.name(),
            "voltage_V": e.voltage,
            "duration_s": e.duration,
            "step_s": e.step,
            "samples": self.samples,
        });
        if let InputKind::Random { seed } = e.input {
            input["seed"] = json!(seed);
        }
        let models: Vec<Value> = self
            .models
            .iter()
            .map(|m| {
                let neglects: Vec<&str> = m.id.neglects().iter().map(|n| n.parameter()).collect();
                json!({
                    "id": m.id.name(),
                    "order": m.id.order(),
                    "neglects": neglects,
                    "rmse_N": m.rmse,
                    "rmse_pct": m.rmse_pct,
                    "rmse_resolved": m.rmse_resolved,
                    "max_abs_err_N": m.max_abs_err,
                    "bode_max_dev_dB": m.bode_max_dev_db,
                    "bode_max_phase_dev_deg": m.bode_max_phase_dev_deg,
                    "bode_departs_1dB_rad_s": m.bode_departs_1db,
                    "dc_gain_N_per_V": m.dc_gain,
                })
            })
            .collect();
        let mut report = json!({
            "design": self.design.entries(),
            "contact_law": self.design.contact_name(),
            "input": input,
            "benchmark_peak_F_c_N": self.peak,
            "rmse_resolution_N": RESOLUTION * self.peak,
            "tolerance_pct": e.tolerance_pct,
            "bandwidth_rad_s": e.bandwidth,
            "models": models,
            "recommended": self.recommended.name(),
            "reason": self.reason,
            "plots": [],
        });
        if let Some((w, responses)) = &self.frequency_response {
            let mut curves = serde_json::Map::new();
            curves.insert("w_rad_s".into(), json!(w));
            for (m, h) in self.models.iter().zip(responses) {
                let (re, im): (Vec<f64>, Vec<f64>) = h.iter().map(|z| (z.re, z.im)).unzip();
                curves.insert(m.id.name().into(), json!({ "re": re, "im": im }));
            }
            report["frequency_response"] = curves.into();
        }
        report
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn python_formatting() {
        for (x, want) in [(1.0, "1.0"), (0.5, "0.5"), (1e16, "1e+16"), (0.0, "0.0")] {
            assert_eq!(python_repr(x), want, "{x}");
        }
        for (x, p, want) in [
            (1e3, 6, "1000"),
            (2.345e-5, 3, "2.35e-05"),
            (1.23456, 3, "1.23"),
            (1234.5, 3, "1.23e+03"),
            (0.0001234, 3, "0.000123"),
            (100.0, 3, "100"),
            (0.00999, 2, "0.01"),
            (0.0, 3, "0"),
        ] {
            assert_eq!(g(x, p), want, "{x} {p}");
        }
    }

    #[test]
    fn splitmix64_reference_values() {
        // The generator's published first outputs for seed 0 (Vigna's splitmix64.c).
        let mut r = SplitMix64(0);
        assert_eq!(r.next(), 0xE220_A839_7B1D_CDAF);
        assert_eq!(r.next(), 0x6E78_9E6A_A1B9_65F4);
    }

    #[test]
    fn schedule_cuts_steps_at_jumps_and_the_stop_time() {
        let e = Experiment {
            input: InputKind::Random { seed: 1 },
            duration: 0.35,
            step: 0.03,
            ..Experiment::default()
        };
        let s = e.schedule();
        // Regular points 0.03 k, cut at the jumps 0.1, 0.2, 0.3 and at 0.35.
        let ends: Vec<f64> = s.iter().map(|&(t, h, _)| t + h).collect();
        for jump in [0.1, 0.2, 0.3, 0.35] {
            assert!(
                ends.iter().any(|&t| (t - jump).abs() < 1e-12),
                "{jump}: {ends:?}"
            );
        }
        // The value after a jump is the new level.
        let levels: Vec<f64> = s.iter().map(|&(_, _, v)| v).collect();
        let at = |t: f64| {
            s.iter()
                .position(|&(t0, ..)| (t0 - t).abs() < 1e-12)
                .unwrap()
        };
        assert_ne!(levels[at(0.1) - 1], levels[at(0.1)]);
        assert!(levels.iter().all(|v| v.abs() <= 12.0));
    }
}
