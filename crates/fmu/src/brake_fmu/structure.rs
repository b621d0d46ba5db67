//! ModelStructure: what each output and state derivative depends on, read off the model's
//! matrices in both contact modes (a structural zero stays zero for every design).
//!
//! - At communication points and in Continuous-Time Mode (Outputs, Derivatives) the knowns
//!   are the inputs and the continuous states: a row of C (A) names its states, and V_m
//!   feeds through where D (B) does not vanish; V_drive is V_m clamped. F_req feeds nothing
//!   through: the ECU samples it at its instants, which are events.
//! - In Initialization Mode (InitialUnknowns) the knowns are the inputs and the variables
//!   with initial = "exact" (parameters and the states' start values). A row depends on the
//!   parameters that change its coefficients, on x_gap and contact where it has states
//!   (the clearance sets the start state and the lifted mode), and where the drive enters it
//!   (V_drive, D or B != 0) on all that instant 0 of the ECU reads at
//!   fmi2ExitInitializationMode: both inputs, the supply limit, the control mode and gains,
//!   and what F_c, theta_m and omega_m depend on.

use super::table;
use ewb_models::brake::parameters::{Actuation, Pads, Parameters, REAL_PARAMETERS};
use ewb_models::brake::{F_C, ModelId, OMEGA_M, StateSpace, THETA_M};
use ewb_models::design::rest_state;
use ewb_models::ecu::GAINS;
use fmi_export::variables::{Causality, FmuInfo, Initial, ValueReference};

/// For each of some variables, the variables it depends on.
pub type Dependencies = Vec<(ValueReference, Vec<ValueReference>)>;

/// A row of the model: the coefficients of the states and of the drive.
type Row = (Vec<f64>, f64);

/// Which model row a table variable is: an output row of C and D or a derivative row of A
/// and B.
#[derive(Clone, Copy)]
enum Of {
    Output(usize),
    Derivative(usize),
}

fn row(ss: &StateSpace, of: Of) -> Row {
    match of {
        Of::Output(r) => (ss.c.row(r).iter().copied().collect(), ss.d[r]),
        Of::Derivative(k) => (ss.a.row(k).iter().copied().collect(), ss.b[k]),
    }
}

/// A design's model in both contact modes, and its rest state 0.1 mm off the disc.
struct Variant {
    modes: [StateSpace; 2],
    rest: Vec<f64>,
}

impl Variant {
    fn of(id: ModelId, p: &Parameters) -> Variant {
        Variant {
            modes: [Pads::Contact, Pads::Lifted].map(|pads| id.state_space_in(p, pads)),
            rest: rest_state(p, 1e-4, id.states()),
        }
    }

    fn rows(&self, of: Of) -> [Row; 2] {
        [row(&self.modes[0], of), row(&self.modes[1], of)]
    }
}

/// The default design and, for each parameter (the 15 reals, 1 % larger, and the other
/// actuation), the design changed in it: built once per table, asked for every row.
pub struct Sensitivity {
    base: Variant,
    changed: Vec<(&'static str, Variant)>,
}

impl Sensitivity {
    pub fn of(id: ModelId) -> Sensitivity {
        let base = Parameters::default();
        let mut changed: Vec<(&'static str, Variant)> = REAL_PARAMETERS
            .iter()
            .map(|rp| {
                let mut p = base;
                (rp.set)(&mut p, (rp.get)(&base) * 1.01);
                (rp.name, Variant::of(id, &p))
            })
            .collect();
        let tangential = Parameters {
            actuation: Actuation::Tangential,
            ..base
        };
        changed.push(("actuation", Variant::of(id, &tangential)));
        Sensitivity {
            base: Variant::of(id, &base),
            changed,
        }
    }

    /// The states a row names in either mode, and whether the drive enters it.
    fn structure(&self, of: Of) -> (Vec<usize>, bool) {
        let both = self.base.rows(of);
        let n = both[0].0.len();
        let states = (0..n)
            .filter(|&j| both.iter().any(|(c, _)| c[j] != 0.0))
            .collect();
        (states, both.iter().any(|(_, d)| *d != 0.0))
    }

    /// The parameters whose change changes the row's coefficients (in either mode) or the
    /// rest state that x_gap sets for the row's states.
    fn parameters(&self, of: Of, states: &[usize]) -> Vec<&'static str> {
        let rest = |v: &Variant| states.iter().map(|&j| v.rest[j]).collect::<Vec<f64>>();
        let (rows, at_rest) = (self.base.rows(of), rest(&self.base));
        self.changed
            .iter()
            .filter(|(_, v)| v.rows(of) != rows || rest(v) != at_rest)
            .map(|(name, _)| *name)
            .collect()
    }
}

/// Sorted value references of the named variables (each in the table).
fn named(info: &FmuInfo, names: impl IntoIterator<Item = &'static str>) -> Vec<ValueReference> {
    names
        .into_iter()
        .filter_map(|n| info.value_reference(n))
        .collect()
}

fn sorted(mut v: Vec<ValueReference>) -> Vec<ValueReference> {
    v.sort();
    v.dedup();
    v
}

/// The model row of an output or derivative variable; V_drive has none (it is the drive).
fn of(info: &FmuInfo, vr: ValueReference, derivatives: &[ValueReference]) -> Option<Of> {
    let v = &info.variables[vr.index()];
    match v.causality {
        Causality::Output if v.name == "V_drive" => None,
        Causality::Output => Some(Of::Output(table::output_index(v.name))),
        _ => derivatives
            .iter()
            .position(|&d| d == vr)
            .map(Of::Derivative),
    }
}

/// The Outputs and Derivatives dependencies (communication points, Continuous-Time Mode).
pub fn continuous(info: &FmuInfo, sensitivity: &Sensitivity) -> (Dependencies, Dependencies) {
    let v_m = info.value_reference("V_m");
    let derivatives = info.derivatives();
    let depends = |vr: ValueReference| -> Vec<ValueReference> {
        match of(info, vr, &derivatives) {
            None => v_m.into_iter().collect(),
            Some(of) => {
                let (states, drive) = sensitivity.structure(of);
                let mut deps: Vec<ValueReference> =
                    states.iter().map(|&j| info.states[j]).collect();
                deps.extend(v_m.filter(|_| drive));
                sorted(deps)
            }
        }
    };
    let outputs = info
        .with_causality(Causality::Output)
        .into_iter()
        .map(|vr| (vr, depends(vr)))
        .collect();
    let derivative_deps = derivatives.iter().map(|&vr| (vr, depends(vr))).collect();
    (outputs, derivative_deps)
}

/// The InitialUnknowns: the outputs without a start value and the derivatives, each with
/// the knowns of Initialization Mode it depends on.
pub fn initial(info: &FmuInfo, sensitivity: &Sensitivity) -> Dependencies {
    let derivatives = info.derivatives();
    // What a row depends on at initialization, apart from the drive.
    let own = |of: Of| -> Vec<ValueReference> {
        let (states, _) = sensitivity.structure(of);
        let mut deps: Vec<ValueReference> = states.iter().map(|&j| info.states[j]).collect();
        deps.extend(named(info, sensitivity.parameters(of, &states)));
        if !states.is_empty() {
            deps.extend(named(info, ["x_gap", "contact"]));
        }
        deps
    };
    // The drive at instant 0: V_m clamped, or the ECU's voltage from its first reading.
    let mut drive: Vec<ValueReference> = named(
        info,
        ["V_m", "F_req", "V_max", "control", "force_control"]
            .into_iter()
            .chain(GAINS.iter().map(|g| g.name)),
    );
    for reading in [F_C, THETA_M, OMEGA_M] {
        drive.extend(own(Of::Output(reading)));
    }
    let depends = |vr: ValueReference| -> Vec<ValueReference> {
        let Some(of) = of(info, vr, &derivatives) else {
            return sorted(drive.clone());
        };
        let mut deps = own(of);
        if sensitivity.structure(of).1 {
            deps.extend(drive.iter().copied());
        }
        // T_b = n_faces mu r_eff F_c.
        if info.variables[vr.index()].name == "T_b" {
            deps.extend(named(info, ["mu", "r_eff", "n_faces"]));
        }
        sorted(deps)
    };
    info.with_causality(Causality::Output)
        .into_iter()
        .filter(|vr| info.variables[vr.index()].initial != Some(Initial::Exact))
        .chain(derivatives.iter().copied())
        .map(|vr| (vr, depends(vr)))
        .collect()
}
