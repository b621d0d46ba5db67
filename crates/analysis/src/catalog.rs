//! The models' metadata as data, for tools and documentation (`ewb models --json`): what each
//! model keeps and neglects, its equations, and facts of the paper design that decide how to
//! simulate it (eigenvalues, stiffness, the response to a 12 V step). Scripts read this rather
//! than keep copies of it.

use ewb_models::brake::parameters::Parameters;
use ewb_models::brake::{COEFFICIENTS, F_C, ModelId};
use ewb_models::numerics::stepper::Stepper;
use serde::Serialize;

/// One model's entry.
#[derive(Serialize)]
pub struct Entry {
    pub model: &'static str,
    pub order: usize,
    pub description: String,
    pub states: &'static [&'static str],
    pub neglects: Vec<Neglect>,
    pub equations: &'static [&'static str],
    pub coefficients: &'static [&'static str],
    /// Facts of the design the catalog was made for.
    pub design: DesignFacts,
}

#[derive(Serialize)]
pub struct Neglect {
    pub parameter: &'static str,
    pub what: &'static str,
    pub why: &'static str,
}

#[derive(Serialize)]
pub struct DesignFacts {
    /// The eigenvalues of A [rad/s] as (re, im), slowest first.
    pub eigenvalues: Vec<(f64, f64)>,
    /// The largest |eigenvalue| over the smallest: how stiff the model is.
    pub stiffness_ratio: f64,
    /// The longest step with which explicit Euler is stable, min over the eigenvalues of
    /// -2 Re(lambda)/|lambda|^2 [s]; `None` for an unstable design.
    pub explicit_euler_max_step: Option<f64>,
    /// F_c of a 12 V step from rest, exact, at the times `step_times` [N].
    pub step_times: Vec<f64>,
    pub step_f_c: Vec<f64>,
    /// The steady-state F_c per volt [N/V]; `None` if A is singular.
    pub dc_gain_f_c: Option<f64>,
}

/// The catalog of the seven models for design `p`; an error names a model the design is not
/// valid for.
pub fn catalog(p: &Parameters) -> Result<Vec<Entry>, String> {
    ModelId::ALL
        .into_iter()
        .map(|id| {
            id.validate(p).map_err(|e| format!("{id}: {e}"))?;
            Ok(Entry {
                model: id.name(),
                order: id.order(),
                description: id.description(),
                states: id.states(),
                neglects: id
                    .neglects()
                    .iter()
                    .map(|n| Neglect {
                        parameter: n.parameter(),
                        what: n.describe(),
                        why: n.why(),
                    })
                    .collect(),
                equations: id.equations(),
                coefficients: COEFFICIENTS,
                design: design_facts(id, p).map_err(|e| format!("{id}: {e}"))?,
            })
        })
        .collect()
}

fn design_facts(id: ModelId, p: &Parameters) -> Result<DesignFacts, String> {
    let ss = id.state_space(p);
    // Balanced first (an exact similarity): the entries span 20 decades in SI units. Both
    // the balancing and the QR iteration are bounded (nalgebra's own loop until they
    // converge).
    let mut a = ss.a.clone();
    ewb_models::numerics::balance::balance(&mut a);
    let mut eigenvalues = crate::reduction::eigenvalues(&a)?;
    let magnitude = |l: &(f64, f64)| libm::hypot(l.0, l.1);
    eigenvalues.sort_by(|x, y| magnitude(x).total_cmp(&magnitude(y)));
    let stiffness_ratio =
        eigenvalues.last().map_or(1.0, magnitude) / eigenvalues.first().map_or(1.0, magnitude);
    let explicit_euler_max_step = eigenvalues
        .iter()
        .map(|l| (l.0 < 0.0).then(|| -2.0 * l.0 / (l.0 * l.0 + l.1 * l.1)))
        .try_fold(f64::INFINITY, |m, h| h.map(|h| m.min(h)));
    let (h, volts) = (1e-3, 12.0);
    let step_times = vec![0.5, 1.0, 2.0];
    let mut stepper = Stepper::new(id.realization(p));
    let mut step_f_c = Vec::new();
    for k in 1..=2000 {
        stepper.step(volts, 0.0, h).map_err(|e| e.to_string())?;
        if step_times.iter().any(|&t| (t / h).round() as usize == k) {
            step_f_c.push(stepper.output(F_C, volts));
        }
    }
    Ok(DesignFacts {
        eigenvalues,
        stiffness_ratio,
        explicit_euler_max_step,
        step_times,
        step_f_c,
        dc_gain_f_c: ss.dc_gain().map(|g| g[F_C]),
    })
}
