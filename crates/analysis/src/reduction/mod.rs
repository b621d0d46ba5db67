//! Model reduction beyond neglect: balanced truncation (BT) and balanced residualisation
//! (SPA) of the benchmark, beside the paper's physical ROMs, with the a-priori bound that
//! the Hankel singular values (HSVs) give before a reduced model is built:
//! ||G - G_r||_inf <= 2 (sigma_{r+1} + ... + sigma_n) for both methods.
//!
//! For F_c/V_m alone, and for F_c, X_w, theta_m and I_m together (each scaled by its peak in
//! the step, so that the HSVs weigh them alike), orders 1 to 4: each model's bound, its
//! H-infinity error against the benchmark (found by [`peak_search`]), its step's F_c RMSE on
//! the comparison's grid, its least F_c and X_w over the step (a negative force is a
//! lift-off a contact law would read), its feed-through and its fastest eigenvalue.
//!
//! The bound certifies a time-domain figure too: for any input, the L2 norm of the output
//! error over [0, T] is at most ||G - G_r||_inf times the input's L2 norm over [0, T] (the
//! error system is causal and starts at rest), so the RMSE of F_c under a step of V volts is
//! at most bound * V. [`Reduction::least_order`] is the least order whose bound * V stays
//! within the comparison's tolerance of the benchmark's peak.
//!
//! Everything runs on the benchmark with the pads on the disc (the paper's linear model),
//! under a step of the experiment's voltage on its grid, whatever its input kind.

pub mod balanced;
mod dd_matrix;
mod peak_search;
mod report;
mod response;
mod step_response;

use crate::comparison::Experiment;
use balanced::{Balanced, DdModel, Method};
use ewb_models::ModelId;
use ewb_models::brake::{F_C, THETA_M};
use ewb_models::design::Design;
use ewb_models::numerics::double_double::DdComplex;
use ewb_models::numerics::frequency::logspace;
use nalgebra::{Complex, DMatrix};
use response::{Small, response};
use twofloat::TwoFloat;

/// The orders reduced to (the benchmark has five states).
pub const ORDERS: std::ops::RangeInclusive<usize> = 1..=4;
/// The log grid of the H-infinity search: this many frequencies from 1e-2 to 1e6 rad/s.
const GRID: usize = 200;
/// X_w's and I_m's rows in the models' outputs.
const X_W: usize = 1;
const I_M: usize = 5;

/// Which outputs a reduction keeps.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Outputs {
    /// F_c/V_m alone.
    ClampingForce,
    /// F_c, X_w, theta_m and I_m, each scaled by its peak in the step.
    Four,
}

impl Outputs {
    pub fn rows(self) -> &'static [usize] {
        match self {
            Outputs::ClampingForce => &[F_C],
            Outputs::Four => &[F_C, X_W, THETA_M, I_M],
        }
    }

    pub fn names(self) -> &'static [&'static str] {
        match self {
            Outputs::ClampingForce => &["F_c"],
            Outputs::Four => &["F_c", "X_w", "theta_m", "I_m"],
        }
    }
}

/// One reduced model's figures.
#[derive(Clone, Debug, PartialEq)]
pub struct ReducedModel {
    pub method: Method,
    pub order: usize,
    pub outputs: Outputs,
    /// 2 * the sum of the discarded HSVs [N/V; for Four, of the scaled outputs, 1/V].
    pub bound: f64,
    /// max over w of |G - G_r| (the 2-norm over the outputs), in the bound's unit.
    pub hinf_error: f64,
    /// F_c's RMSE against the benchmark over the step [N].
    pub rmse: f64,
    /// The least F_c over the step [N].
    pub min_f_c: f64,
    /// The least X_w over the step [m] (Four only: X_w is not an output of an F_c model).
    pub min_x_w: Option<f64>,
    /// F_c's direct feed-through D [N/V] (0 for BT; SPA's keeps the DC gain with it).
    pub feedthrough: f64,
    /// The largest |eigenvalue| of A_r [rad/s]: how stiff it is to simulate.
    pub max_abs_eigenvalue: f64,
}

/// The reduction of one design.
#[derive(Clone, Debug, PartialEq)]
pub struct Reduction {
    /// The HSVs of F_c/V_m [N/V], descending.
    pub hankel_singular_values: Vec<f64>,
    /// The HSVs of the four scaled outputs [1/V], descending.
    pub hankel_singular_values_four: Vec<f64>,
    /// The peaks of F_c, X_w, theta_m and I_m in the step (their scales).
    pub peaks: [f64; 4],
    pub voltage: f64,
    pub models: Vec<ReducedModel>,
    /// The least order of an F_c model whose bound certifies the tolerance (None: none of
    /// orders 1 to 4 does).
    pub least_order: Option<usize>,
    /// Each compared physical ROM's H-infinity error of F_c/V_m against the benchmark [N/V];
    /// None where it is unbounded (a pole on the imaginary axis).
    pub rom_hinf_errors: Vec<(ModelId, Option<f64>)>,
}

/// The reduction of `design`'s benchmark under `experiment`; `grid` is the comparison's
/// frequencies and each compared model's F_c/V_m at them (the benchmark first).
pub fn reduce(
    design: &Design,
    experiment: &Experiment,
    grid: (&[f64], &[Vec<Complex<f64>>]),
) -> Result<Reduction, String> {
    let rows = Outputs::Four.rows();
    let (a, b, c, d) = diagonally_balanced(ModelId::Benchmark, design, rows);
    let n = a.nrows();
    let lengths: Vec<f64> = experiment.schedule().iter().map(|s| s.length).collect();
    let u = experiment.voltage;
    let full = DdModel::from_f64(&a, &b, &c, &d);
    let reference = step_response::step_response(&full, &lengths, u, rows.len());
    let mut peaks = [0.0; 4];
    for (p, row) in peaks.iter_mut().zip(&reference) {
        *p = row.iter().fold(0.0_f64, |m, y| m.max(y.hi().abs()));
    }
    if peaks[0] == 0.0 {
        return Err("F_c stays 0 under the step: there is nothing to reduce".into());
    }
    let poles = eigenvalues(&a)?;
    let mut models = Vec::new();
    let mut hsv = Vec::new();
    for outputs in [Outputs::ClampingForce, Outputs::Four] {
        // Rows scaled by their peaks (Four), or F_c in newtons alone.
        let kept = outputs.rows().len();
        let weights: Vec<f64> = match outputs {
            Outputs::ClampingForce => vec![1.0],
            Outputs::Four => peaks
                .iter()
                .map(|p| if *p > 0.0 { 1.0 / p } else { 1.0 })
                .collect(),
        };
        let weigh =
            |m: &DMatrix<f64>| DMatrix::from_fn(kept, m.ncols(), |i, j| m[(i, j)] * weights[i]);
        let model = DdModel::from_f64(&a, &b, &weigh(&c), &weigh(&d));
        let balanced = balanced::balance(&model)?;
        hsv.push(
            balanced
                .hsv
                .iter()
                .map(|s| f64::from(*s))
                .collect::<Vec<f64>>(),
        );
        let w = peak_search::frequencies(&logspace(-2.0, 6.0, GRID), &poles);
        // The balanced benchmark's response in double precision too: balanced, its entries
        // are of like size (it is the SI realisation whose high frequencies cancel in double
        // precision, as the comparison's Bode curves do), and an error peak is resolved to
        // about 1e-8 of itself at the resonance, where the solve's condition is 3e8.
        let full_small = Small::new(&balanced.model);
        let g: Vec<Vec<Complex<f64>>> = w.iter().map(|&x| full_small.response(x)).collect();
        for order in ORDERS.filter(|&r| r < n) {
            for method in [Method::Truncation, Method::Residualisation] {
                let against = Against {
                    balanced: &balanced,
                    full: &full_small,
                    outputs,
                    w: &w,
                    g: &g,
                    weights: &weights,
                    step: &reference,
                    lengths: &lengths,
                    u,
                };
                if let Some(m) = figures(&against, order, method)? {
                    models.push(m);
                }
            }
        }
    }
    let tolerance = experiment.tolerance_pct / 100.0 * peaks[0];
    let least_order = models
        .iter()
        .filter(|m| m.outputs == Outputs::ClampingForce && m.bound * u.abs() <= tolerance)
        .map(|m| m.order)
        .min();
    let rom_hinf_errors = rom_errors(design, experiment, grid, &poles)?;
    let four = hsv.pop().unwrap_or_default();
    Ok(Reduction {
        hankel_singular_values: hsv.pop().unwrap_or_default(),
        hankel_singular_values_four: four,
        peaks,
        voltage: u,
        models,
        least_order,
        rom_hinf_errors,
    })
}

/// What every reduced model of one output set is measured against: the balanced benchmark,
/// its response on the sample frequencies and its step.
struct Against<'a> {
    balanced: &'a Balanced,
    full: &'a Small,
    outputs: Outputs,
    w: &'a [f64],
    g: &'a [Vec<Complex<f64>>],
    weights: &'a [f64],
    step: &'a [Vec<TwoFloat>],
    lengths: &'a [f64],
    u: f64,
}

/// One reduced model's figures; None where SPA's A22 is singular.
fn figures(
    against: &Against,
    order: usize,
    method: Method,
) -> Result<Option<ReducedModel>, String> {
    let Against {
        balanced,
        full: full_small,
        outputs,
        w,
        g,
        weights,
        step: reference,
        lengths,
        u,
    } = *against;
    let Some(reduced) = balanced.reduce(order, method) else {
        return Ok(None);
    };
    let bound = 2.0
        * balanced.hsv[order..]
            .iter()
            .map(|s| f64::from(*s))
            .sum::<f64>();
    let poles = eigenvalues(&reduced.a.to_f64())?;
    let max_abs_eigenvalue = poles
        .iter()
        .fold(0.0_f64, |m, (re, im)| m.max(re.hypot(*im)));
    // The reduced model's response in double precision: balanced, its entries are of like
    // size and its solves lose nothing that matters beside the error they are compared with
    // (the benchmark's own response, where double precision cancels, is double-double).
    let small = Small::new(&reduced);
    let distance = |full: &[Complex<f64>], red: &[Complex<f64>]| -> f64 {
        full.iter()
            .zip(red)
            .map(|(x, y)| (x - y).norm_sqr())
            .sum::<f64>()
            .sqrt()
    };
    // The grid, and the windows of the reduced model's own lightly damped poles.
    let mut samples: Vec<(f64, f64)> = w
        .iter()
        .zip(g)
        .map(|(&x, gx)| (x, distance(gx, &small.response(x))))
        .collect();
    for x in peak_search::frequencies(&[], &poles) {
        samples.push((x, distance(&full_small.response(x), &small.response(x))));
    }
    samples.sort_by(|p, q| p.0.total_cmp(&q.0));
    let (ws, values): (Vec<f64>, Vec<f64>) = samples.into_iter().unzip();
    let mut error = |x: f64| distance(&full_small.response(x), &small.response(x));
    let hinf_error = peak_search::peak(&ws, &values, &mut error);
    let y = step_response::step_response(
        &reduced,
        lengths,
        u,
        if outputs == Outputs::Four { 2 } else { 1 },
    );
    let f_c: Vec<TwoFloat> = y[0].iter().map(|v| *v * (1.0 / weights[0])).collect();
    let sum: f64 = f_c
        .iter()
        .zip(&reference[0])
        .map(|(a, b)| f64::from(*a - *b).powi(2))
        .sum();
    let rmse = (sum / f_c.len() as f64).sqrt();
    let min_f_c = f_c.iter().fold(f64::INFINITY, |m, v| m.min(f64::from(*v)));
    let min_x_w = (outputs == Outputs::Four).then(|| {
        y[1].iter()
            .fold(f64::INFINITY, |m, v| m.min(f64::from(*v) / weights[1]))
    });
    Ok(Some(ReducedModel {
        method,
        order,
        outputs,
        bound,
        hinf_error,
        rmse,
        min_f_c,
        min_x_w,
        feedthrough: f64::from(reduced.d[(0, 0)]) / weights[0],
        max_abs_eigenvalue,
    }))
}

/// Each compared ROM's H-infinity error of F_c/V_m against the benchmark: the comparison's
/// grid, the benchmark's resonance windows, refined (all in double-double solves).
fn rom_errors(
    design: &Design,
    experiment: &Experiment,
    (w, responses): (&[f64], &[Vec<Complex<f64>>]),
    poles: &[(f64, f64)],
) -> Result<Vec<(ModelId, Option<f64>)>, String> {
    let bench = f_c_model(ModelId::Benchmark, design).0;
    // The benchmark's resonance windows, solved once for every ROM.
    let window: Vec<(f64, DdComplex)> = peak_search::frequencies(&[], poles)
        .into_iter()
        .map(|x| (x, response(&bench, x)[0]))
        .collect();
    let mut errors = Vec::new();
    for (&id, h) in experiment.models.iter().zip(responses) {
        if id == ModelId::Benchmark {
            continue;
        }
        let (rom, a) = f_c_model(id, design);
        // A pole on the imaginary axis makes the error unbounded; a lightly damped one (ROM 2
        // and ROM 4 neglect the wedge's damping D_a: their resonance keeps only the motor's,
        // -3.6e-11 and -1.0e-9 rad/s for the paper design, checked in 50 digits) peaks
        // within its own, narrower window.
        let rom_poles = eigenvalues(&a)?;
        if rom_poles.iter().any(|(re, _)| *re == 0.0) {
            errors.push((id, None));
            continue;
        }
        let own = peak_search::frequencies(&[], &rom_poles);
        let mut error = |x: f64| {
            (response(&bench, x)[0] - response(&rom, x)[0])
                .to_f64()
                .norm()
        };
        let mut samples: Vec<(f64, f64)> = w
            .iter()
            .zip(h)
            .zip(&responses[0])
            .map(|((&x, r), b)| (x, (b - r).norm()))
            .collect();
        samples.extend(
            window
                .iter()
                .map(|&(x, b)| (x, (b - response(&rom, x)[0]).to_f64().norm())),
        );
        samples.extend(own.iter().map(|&x| (x, error(x))));
        samples.sort_by(|p, q| p.0.total_cmp(&q.0));
        let (ws, values): (Vec<f64>, Vec<f64>) = samples.into_iter().unzip();
        errors.push((id, Some(peak_search::peak(&ws, &values, &mut error))));
    }
    Ok(errors)
}

/// A model's F_c/V_m as a double-double model, diagonally balanced, and its balanced A.
fn f_c_model(id: ModelId, design: &Design) -> (DdModel, DMatrix<f64>) {
    let (a, b, c, d) = diagonally_balanced(id, design, &[F_C]);
    (DdModel::from_f64(&a, &b, &c, &d), a)
}

/// A model's (A, B, C, D) with the outputs `rows`, balanced by the exact power-of-two
/// similarity every algorithm here starts from (B scaled down, C up).
fn diagonally_balanced(
    id: ModelId,
    design: &Design,
    rows: &[usize],
) -> (DMatrix<f64>, DMatrix<f64>, DMatrix<f64>, DMatrix<f64>) {
    let ss = id.state_space(&design.parameters);
    let mut a = ss.a.clone();
    let scale = ewb_models::numerics::balance::balance(&mut a);
    let n = a.nrows();
    let b = DMatrix::from_fn(n, 1, |i, _| ss.b[i] / scale[i]);
    let c = DMatrix::from_fn(rows.len(), n, |i, j| ss.c[(rows[i], j)] * scale[j]);
    let d = DMatrix::from_fn(rows.len(), 1, |i, _| ss.d[rows[i]]);
    (a, b, c, d)
}

/// The eigenvalues (re, im) of a (balanced) A, by nalgebra's Schur form, bounded
/// (nalgebra's own iteration loops until it converges). The catalog's facts use it too.
pub(crate) fn eigenvalues(a: &DMatrix<f64>) -> Result<Vec<(f64, f64)>, String> {
    Ok(nalgebra::linalg::Schur::try_new(
        a.clone(),
        f64::EPSILON,
        ewb_models::numerics::modal::SCHUR_ITERATIONS,
    )
    .ok_or("the eigenvalues of A do not converge")?
    .complex_eigenvalues()
    .iter()
    .map(|l| (l.re, l.im))
    .collect())
}
