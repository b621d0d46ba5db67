//! The benchmark model of the EWB and its six reduced-order models (ROMs).
//!
//! Every model is a linear time-invariant system with the single input V_m (motor voltage)
//! and the common output vector [`OUTPUTS`]: what a ROM eliminated from its state is computed
//! from the relations its reduction used, so that every model can stand in for any other.
//! The matrices are derived from the paper's equations (1)-(12); the printed matrices of
//! eqs. (15), (18), (21), (23), (27), (29) contain typos and are not used.

pub mod parameters;

mod benchmark;
mod rom1;
mod rom2;
mod rom3;
mod rom4;
mod rom5;
mod rom6;

pub use benchmark::Benchmark;
pub use rom1::Rom1;
pub use rom2::Rom2;
pub use rom3::Rom3;
pub use rom4::Rom4;
pub use rom5::Rom5;
pub use rom6::Rom6;

use crate::brake::parameters::{Pads, ParameterError, Parameters, Warning};
use nalgebra::{DMatrix, DVector};
use std::fmt;

/// Names of the common outputs, in the order of the rows of every model's C and D.
pub const OUTPUTS: [&str; 6] = ["F_c", "X_w", "V_w", "theta_m", "omega_m", "I_m"];
/// Units of [`OUTPUTS`].
pub const OUTPUT_UNITS: [&str; 6] = ["N", "m", "m/s", "rad", "rad/s", "A"];
/// Index of the clamping force in [`OUTPUTS`].
pub const F_C: usize = 0;
/// Index of the motor angle in [`OUTPUTS`].
pub const THETA_M: usize = 3;
/// Index of the motor speed in [`OUTPUTS`].
pub const OMEGA_M: usize = 4;
/// The largest state dimension of the seven models (the benchmark's).
pub const MAX_ORDER: usize = 5;

/// The name of the single input.
pub const INPUT: &str = "V_m";

/// A continuous-time model dx/dt = A x + B V_m, y = C x + D V_m.
#[derive(Clone, Debug, PartialEq)]
pub struct StateSpace {
    pub a: DMatrix<f64>,
    pub b: DVector<f64>,
    pub c: DMatrix<f64>,
    pub d: DVector<f64>,
}

impl StateSpace {
    pub fn order(&self) -> usize {
        self.a.nrows()
    }

    /// The steady-state output per volt, -C A^-1 B + D (None if A is singular).
    pub fn dc_gain(&self) -> Option<DVector<f64>> {
        let x = self.a.clone().lu().solve(&self.b)?;
        Some(&self.d - &self.c * x)
    }
}

/// The coordinates z in which a model is stepped, with x = P z its own state.
///
/// Usually z = x. A model whose outputs would lose digits to cancellation in its own
/// coordinates (ROM 3's V_w) is stepped in coordinates where every output is a sum of terms
/// of like size.
#[derive(Clone, Debug, PartialEq)]
pub struct Realization {
    /// The model in the stepping coordinates: dz/dt = A z + B u, y = C z + D u.
    pub ss: StateSpace,
    /// P in x = P z; `None` when z = x.
    pub to_state: Option<DMatrix<f64>>,
}

/// What a reduced-order model neglects (the paper's three assumptions, section 2.2).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Neglected {
    /// L_m = 0: eq. (8), the current follows the voltage at once.
    MotorInductance,
    /// D_a = 0: eqs. (10), (11).
    AxialDamping,
    /// M_w = 0: eq. (12), the wedge is in quasi-static equilibrium.
    WedgeMass,
}

impl Neglected {
    /// The parameter that the assumption removes from the model.
    pub fn parameter(self) -> &'static str {
        match self {
            Neglected::MotorInductance => "L_m",
            Neglected::AxialDamping => "D_a",
            Neglected::WedgeMass => "M_w",
        }
    }

    pub fn describe(self) -> &'static str {
        match self {
            Neglected::MotorInductance => "motor inductance",
            Neglected::AxialDamping => "lead-screw axial damping",
            Neglected::WedgeMass => "wedge mass",
        }
    }

    /// Why the paper may neglect it: the dynamics it removes, and when that is safe.
    pub fn why(self) -> &'static str {
        match self {
            Neglected::MotorInductance => {
                "the current then follows the voltage at once (eq. 8): safe when the \
                 electrical time constant L_m/R_m is short beside the mechanical response"
            }
            Neglected::AxialDamping => {
                "the screw then transmits force by its stiffness alone (eqs. 10, 11): safe when \
                 D_a is small beside the damping of the motor reflected through the screw"
            }
            Neglected::WedgeMass => {
                "the wedge then follows the screw quasi-statically (eq. 12), removing the fast \
                 wedge/screw mode: safe when that mode lies far above the bandwidth of interest"
            }
        }
    }
}

/// The coefficients that the models' equations share (eqs. 4-7 of the paper), in the
/// notation of [`Model::EQUATIONS`].
pub const COEFFICIENTS: &[&str] = &[
    "a_1 = K_cal tan(alpha) (tan(alpha) - mu)",
    "a_2 = M_w (tan^2(alpha) + 1)",
    "a_3 = L_a N_a/(2 pi)",
    "a_4 = cos(beta)",
    "T_b = n_faces mu r_eff F_c",
];

/// One of the seven EWB models.
pub trait Model: 'static {
    /// The FMI modelIdentifier and command-line ID.
    const ID: ModelId;
    /// Names of the state variables, in the order of A's rows.
    const STATES: &'static [&'static str];
    /// What the model neglects (empty for the benchmark).
    const NEGLECTS: &'static [Neglected];
    /// The model's equations in its own (the paper's) state, for people: `der(x)` is dx/dt,
    /// `a_3^2` is a_3 squared, juxtaposition multiplies; Greek letters by name.
    const EQUATIONS: &'static [&'static str];

    /// Continuous-time matrices for a design, with the pads in contact or lifted (the same
    /// model with a_1 = 0 and F_c = 0, see [`Parameters::coefficients_in`]). The design
    /// must have passed [`Model::validate`]; otherwise entries may be infinite or NaN.
    fn state_space_in(p: &Parameters, pads: Pads) -> StateSpace;

    /// The paper's model: the pads in contact.
    fn state_space(p: &Parameters) -> StateSpace {
        Self::state_space_in(p, Pads::Contact)
    }

    /// The coordinates to step the model in; by default its own state.
    fn realization_in(p: &Parameters, pads: Pads) -> Realization {
        Realization {
            ss: Self::state_space_in(p, pads),
            to_state: None,
        }
    }

    /// The stepping coordinates of the paper's model (the pads in contact).
    fn realization(p: &Parameters) -> Realization {
        Self::realization_in(p, Pads::Contact)
    }

    /// Checks the design for this model (the general rules plus this model's own).
    fn validate(p: &Parameters) -> Result<Vec<Warning>, ParameterError> {
        let warnings = p.validate()?;
        finite_matrices(&Self::realization_in(p, Pads::Contact), p)?;
        finite_matrices(&Self::realization_in(p, Pads::Lifted), p)?;
        Ok(warnings)
    }
}

/// Refuses a design whose parameters, each within its range, combine into matrices that
/// overflow (e.g. N_a = 1e300 squares to infinity in K_a a_3^2). The parameter named is the
/// one farthest from 1 in magnitude, the likeliest culprit.
pub(crate) fn finite_matrices(r: &Realization, p: &Parameters) -> Result<(), ParameterError> {
    let ss = &r.ss;
    let finite =
        ss.a.iter()
            .chain(&ss.b)
            .chain(ss.c.iter())
            .chain(&ss.d)
            .all(|v| v.is_finite());
    if finite {
        return Ok(());
    }
    let culprit = crate::brake::parameters::REAL_PARAMETERS
        .iter()
        .map(|rp| (rp.name, (rp.get)(p)))
        .filter(|(_, v)| *v != 0.0)
        .max_by(|a, b| {
            libm::log10(a.1.abs())
                .abs()
                .total_cmp(&libm::log10(b.1.abs()).abs())
        })
        .expect("the design has non-zero parameters");
    Err(ParameterError {
        name: culprit.0,
        value: culprit.1,
        allowed: "of a size with which the model's matrices stay finite (with this design \
                  they overflow)"
            .into(),
    })
}

/// The seven models, listed once: each one's `ModelId` variant, type and modelIdentifier.
/// `ModelId`, `ModelId::ALL`, `ModelId::name` and `ModelId::visit` (the one match from a
/// run-time model to its type) are made from this list.
macro_rules! models {
    ($($id:ident: $ty:ident, $name:literal;)*) => {
        /// Identifies a model at run time (command line, FMU export).
        #[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
        pub enum ModelId {
            $($id,)*
        }

        impl ModelId {
            /// Every model, the benchmark first.
            pub const ALL: [ModelId; [$($name),*].len()] = [$(ModelId::$id),*];

            /// The modelIdentifier: EwbBenchmark, EwbRom1 ... EwbRom6.
            pub fn name(self) -> &'static str {
                match self {
                    $(ModelId::$id => $name,)*
                }
            }

            /// What `visitor` does with this model's type.
            pub fn visit<V: ModelVisitor>(self, visitor: V) -> V::Output {
                match self {
                    $(ModelId::$id => visitor.visit::<$ty>(),)*
                }
            }
        }
    };
}

models! {
    Benchmark: Benchmark, "EwbBenchmark";
    Rom1: Rom1, "EwbRom1";
    Rom2: Rom2, "EwbRom2";
    Rom3: Rom3, "EwbRom3";
    Rom4: Rom4, "EwbRom4";
    Rom5: Rom5, "EwbRom5";
    Rom6: Rom6, "EwbRom6";
}

/// Something done with a model's type, chosen at run time by [`ModelId::visit`]: how code
/// generic over [`Model`] (an FMU's table, its info) is reached from a `ModelId`.
pub trait ModelVisitor {
    /// What the visit gives.
    type Output;
    /// Does it with model `M`.
    fn visit<M: Model>(self) -> Self::Output;
}

impl ModelId {
    pub fn from_name(name: &str) -> Option<ModelId> {
        ModelId::ALL.into_iter().find(|m| m.name() == name)
    }

    /// The model of a modelIdentifier, or an error that names the seven.
    pub fn parse(name: &str) -> Result<ModelId, String> {
        ModelId::from_name(name).ok_or_else(|| {
            let ids = ModelId::ALL.map(ModelId::name).join(", ");
            format!("unknown model {name:?}: the models are {ids}")
        })
    }

    pub fn states(self) -> &'static [&'static str] {
        self.dispatch().states
    }

    pub fn neglects(self) -> &'static [Neglected] {
        self.dispatch().neglects
    }

    pub fn equations(self) -> &'static [&'static str] {
        self.dispatch().equations
    }

    pub fn order(self) -> usize {
        self.states().len()
    }

    pub fn state_space(self, p: &Parameters) -> StateSpace {
        (self.dispatch().state_space)(p, Pads::Contact)
    }

    pub fn realization(self, p: &Parameters) -> Realization {
        (self.dispatch().realization)(p, Pads::Contact)
    }

    /// The model with the pads in contact or lifted.
    pub fn state_space_in(self, p: &Parameters, pads: Pads) -> StateSpace {
        (self.dispatch().state_space)(p, pads)
    }

    /// The stepping coordinates with the pads in contact or lifted.
    pub fn realization_in(self, p: &Parameters, pads: Pads) -> Realization {
        (self.dispatch().realization)(p, pads)
    }

    pub fn validate(self, p: &Parameters) -> Result<Vec<Warning>, ParameterError> {
        (self.dispatch().validate)(p)
    }

    /// A one-line description: order and what is neglected.
    pub fn description(self) -> String {
        let order = self.order();
        match self.neglects() {
            [] => format!(
                "EWB benchmark model (order {order}, eqs. 1-7 of Che Hasan et al. 2023): \
                 motor, lead screw and wedge dynamics, nothing neglected"
            ),
            n => {
                let what: Vec<_> = n
                    .iter()
                    .map(|n| format!("{} ({})", n.describe(), n.parameter()))
                    .collect();
                format!(
                    "EWB reduced-order model, case {} of Che Hasan et al. 2023 (order {order}): \
                     neglects {}",
                    &self.name()[6..],
                    what.join(" and ")
                )
            }
        }
    }

    fn dispatch(self) -> Dispatch {
        self.visit(DispatchOf)
    }
}

impl fmt::Display for ModelId {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// A model's items as values, so that `ModelId` can reach them.
struct Dispatch {
    states: &'static [&'static str],
    neglects: &'static [Neglected],
    equations: &'static [&'static str],
    state_space: fn(&Parameters, Pads) -> StateSpace,
    realization: fn(&Parameters, Pads) -> Realization,
    validate: fn(&Parameters) -> Result<Vec<Warning>, ParameterError>,
}

/// The visitor that collects a [`Dispatch`].
struct DispatchOf;

impl ModelVisitor for DispatchOf {
    type Output = Dispatch;
    fn visit<M: Model>(self) -> Dispatch {
        Dispatch::of::<M>()
    }
}

impl Dispatch {
    fn of<M: Model>() -> Dispatch {
        Dispatch {
            states: M::STATES,
            neglects: M::NEGLECTS,
            equations: M::EQUATIONS,
            state_space: M::state_space_in,
            realization: M::realization_in,
            validate: M::validate,
        }
    }
}

/// Builds the 6 x n output matrix from (output index, row) pairs; other rows are zero.
fn output_matrix(n: usize, rows: &[(usize, &[f64])]) -> DMatrix<f64> {
    let mut c = DMatrix::zeros(OUTPUTS.len(), n);
    for &(i, row) in rows {
        for (j, &v) in row.iter().enumerate() {
            c[(i, j)] = v;
        }
    }
    c
}

/// The output rows for a state that is itself an output: a unit row.
fn unit(n: usize, j: usize) -> Vec<f64> {
    let mut r = vec![0.0; n];
    r[j] = 1.0;
    r
}
