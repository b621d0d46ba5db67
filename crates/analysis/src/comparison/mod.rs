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
use ewb_models::brake::parameters::Warning;
use ewb_models::brake::{F_C, ModelId};
use ewb_models::design::{Control, Design};
use ewb_models::hybrid::HybridStepper;
use ewb_models::numerics::frequency::{frequency_response, logspace};
use nalgebra::Complex;
use serde_json::{Value, json};

mod experiment;
mod python_format;
mod recommendation;
mod table;

use crate::reduction::Reduction;
pub use experiment::{CommunicationStep, Experiment, InputKind};
pub use python_format::{g, python_repr};
use recommendation::recommend;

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
    /// Balanced truncation and residualisation of the benchmark, or why it could not be
    /// balanced (crate::reduction).
    pub reduction: Result<Reduction, String>,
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
        bench.push(f);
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
    let reduction = crate::reduction::reduce(design, experiment, (&w, &responses));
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
        reduction,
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
    schedule: &[CommunicationStep],
    mut sample: impl FnMut(usize, f64),
) -> Result<(), String> {
    let fail = |e: String| format!("{id}: {e}");
    let mut stepper = HybridStepper::new(id, &design.parameters, design.contact, design.v_max)
        .map_err(|e| fail(e.to_string()))?;
    if design.x_gap > 0.0 {
        stepper.set_state(&design.rest_state(id));
    }
    let first = schedule.first().map_or(0.0, |s| s.input);
    sample(0, stepper.output(F_C, first));
    for (k, step) in schedule.iter().enumerate() {
        let (t, h, v) = (step.start, step.length, step.input);
        stepper
            .step(v, 0.0, h)
            .map_err(|e| fail(format!("the step at t = {t} s: {e}")))?;
        // fmpy reads the output after the step, before it sets the next step's input.
        sample(k + 1, stepper.output(F_C, v));
    }
    Ok(())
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
            "reduction": match &self.reduction {
                Ok(r) => r.to_json(),
                Err(why) => json!({ "error": why }),
            },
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
    use super::experiment::SplitMix64;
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
        let ends: Vec<f64> = s.iter().map(|c| c.start + c.length).collect();
        for jump in [0.1, 0.2, 0.3, 0.35] {
            assert!(
                ends.iter().any(|&t| (t - jump).abs() < 1e-12),
                "{jump}: {ends:?}"
            );
        }
        // The value after a jump is the new level.
        let levels: Vec<f64> = s.iter().map(|c| c.input).collect();
        let at = |t: f64| s.iter().position(|c| (c.start - t).abs() < 1e-12).unwrap();
        assert_ne!(levels[at(0.1) - 1], levels[at(0.1)]);
        assert!(levels.iter().all(|v| v.abs() <= 12.0));
    }
}
