//! The EWB models as FMI slaves: the one table of variables that all seven FMUs share
//! (`table`), and the glue between it and a model. The FMI layer (crate `fmi-export`) knows
//! nothing of brakes; the models (crate `ewb-models`) know nothing of FMI; this module is
//! where they meet. Variables are found in the table by name, once, when a model is built.

mod table;

pub use table::{ACTUATIONS, DEFAULT_R_EFF};

use ewb_models::models::{Model, ModelId, StateSpace};
use ewb_models::parameters::{Parameters, REAL_PARAMETERS};
use ewb_models::stepper::Stepper;
use fmi_export::slave::Slave;
use fmi_export::values::{InputRates, IntegerVariable, RealVariable, Values};
use fmi_export::variables::{Capabilities, Causality, FmuInfo, ValueReference, stable_guid};
use std::marker::PhantomData;
use std::sync::Arc;

/// What a variable of the table is to the model.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Role {
    /// Row `row` of the model's output (in `OUTPUTS`), times n_faces mu r_eff for T_b.
    Output { row: usize, torque: bool },
    /// The time derivative of the model's state `k`.
    Derivative(usize),
    /// A parameter or the input: a value, not a model quantity.
    Value,
}

/// The variables the glue uses, found by name in the table.
#[derive(Clone, Debug)]
struct Layout {
    v_m: RealVariable,
    parameters: Vec<RealVariable>,
    r_eff: RealVariable,
    n_faces: IntegerVariable,
    actuation: IntegerVariable,
    /// The model's states, in its order.
    states: Vec<RealVariable>,
    /// The role of each variable, by value reference.
    roles: Vec<Role>,
}

impl Layout {
    fn of<M: Model>(info: &FmuInfo) -> Result<Layout, String> {
        let states = M::STATES
            .iter()
            .map(|s| info.real(s))
            .collect::<Result<Vec<_>, _>>()?;
        let roles = info
            .variables
            .iter()
            .map(|v| match (v.causality, v.derivative) {
                (Causality::Output, _) => Role::Output {
                    row: table::output_index(v.name),
                    torque: v.name == "T_b",
                },
                (Causality::Local, Some(of)) => states
                    .iter()
                    .position(|s| s.vr() == of)
                    .map_or(Role::Value, Role::Derivative),
                _ => Role::Value,
            })
            .collect();
        Ok(Layout {
            v_m: info.real("V_m")?,
            parameters: REAL_PARAMETERS
                .iter()
                .map(|rp| info.real(rp.name))
                .collect::<Result<_, _>>()?,
            r_eff: info.real("r_eff")?,
            n_faces: info.integer("n_faces")?,
            actuation: info.integer("actuation")?,
            states,
            roles,
        })
    }

    /// The design from the values of the parameter variables.
    fn parameters(&self, values: &Values) -> Parameters {
        let mut p = Parameters::default();
        for (rp, &v) in REAL_PARAMETERS.iter().zip(&self.parameters) {
            (rp.set)(&mut p, values.real(v));
        }
        p.actuation = table::actuation_of(values.integer(self.actuation));
        p
    }

    /// n_faces * mu * r_eff [m]: T_b per unit F_c.
    fn torque_per_force(&self, values: &Values, p: &Parameters) -> f64 {
        f64::from(values.integer(self.n_faces)) * p.mu * values.real(self.r_eff)
    }
}

/// An EWB model served as an FMI 2.0 slave (Co-Simulation and Model Exchange).
pub struct BrakeSlave<M: Model> {
    stepper: Stepper,
    /// The model in its own coordinates, for Model Exchange.
    paper: StateSpace,
    layout: Arc<Layout>,
    /// n_faces * mu * r_eff [m]
    torque_per_force: f64,
    model: PhantomData<M>,
}

// Not derived: that would ask M (a marker type) to be Clone.
impl<M: Model> Clone for BrakeSlave<M> {
    fn clone(&self) -> Self {
        BrakeSlave {
            stepper: self.stepper.clone(),
            paper: self.paper.clone(),
            layout: self.layout.clone(),
            torque_per_force: self.torque_per_force,
            model: PhantomData,
        }
    }
}

impl<M: Model> BrakeSlave<M> {
    /// The model output row of an output variable, and the factor that turns it into the
    /// variable (T_b is n_faces mu r_eff F_c).
    fn output_row(&self, vr: ValueReference) -> (usize, f64) {
        match self.layout.roles.get(vr.index()) {
            Some(&Role::Output { row, torque }) => {
                (row, if torque { self.torque_per_force } else { 1.0 })
            }
            // Not an output: the layer asks only for outputs, so this is never reached.
            _ => (0, f64::NAN),
        }
    }

    /// A row of the model's matrices times the continuous states in `values`.
    fn times_states(&self, row: impl Iterator<Item = f64>, values: &Values) -> f64 {
        row.zip(&self.layout.states)
            .map(|(a, &s)| a * values.real(s))
            .sum()
    }
}

/// For each of some variables, the variables it depends on.
type Dependencies = Vec<(ValueReference, Vec<ValueReference>)>;

/// The table's dependencies: each output on the states in its row of C and, where the model
/// feeds it through (D != 0), on V_m; each derivative on the states in its row of A and,
/// where B != 0, on V_m.
fn dependencies(
    info: &FmuInfo,
    ss: &StateSpace,
    states: &[ValueReference],
) -> (Dependencies, Dependencies) {
    let v_m = info.value_reference("V_m");
    let depends = |row: Vec<f64>, direct: f64| -> Vec<ValueReference> {
        let mut deps: Vec<ValueReference> = row
            .iter()
            .zip(states)
            .filter(|(c, _)| **c != 0.0)
            .map(|(_, s)| *s)
            .collect();
        deps.extend(v_m.filter(|_| direct != 0.0));
        deps.sort();
        deps
    };
    let outputs = info
        .with_causality(Causality::Output)
        .into_iter()
        .map(|vr| {
            let row = table::output_index(info.variables[vr.index()].name);
            (
                vr,
                depends(ss.c.row(row).iter().copied().collect(), ss.d[row]),
            )
        })
        .collect();
    let derivatives = info
        .derivatives()
        .into_iter()
        .enumerate()
        .map(|(k, vr)| (vr, depends(ss.a.row(k).iter().copied().collect(), ss.b[k])))
        .collect();
    (outputs, derivatives)
}

impl<M: Model> Slave for BrakeSlave<M> {
    fn info() -> FmuInfo {
        let id = M::ID;
        let version = env!("CARGO_PKG_VERSION");
        let variables = table::variables::<M>();
        let mut info = FmuInfo {
            model_identifier: id.name(),
            model_name: id.name().to_string(),
            description: id.description(),
            version,
            guid: stable_guid(&format!("ewb:{}:{version}", id.name())),
            capabilities: Capabilities {
                can_get_and_set_fmu_state: true,
                can_serialize_fmu_state: true,
                provides_directional_derivative: true,
                can_interpolate_inputs: true,
                max_output_derivative_order: 1,
                can_handle_variable_communication_step_size: true,
            },
            generation_tool: format!("ewb {version}"),
            state_magic: *b"EWBFMUS\0",
            variables,
            units: table::units(),
            enumerations: vec![table::actuation_type()],
            log_categories: fmi_export::instance::LOG_CATEGORIES.to_vec(),
            default_experiment: (0.0, 2.0, 1e-3),
            output_dependencies: vec![],
            initial_dependencies: vec![],
            states: vec![],
            derivative_dependencies: vec![],
        };
        info.states = M::STATES
            .iter()
            .filter_map(|s| info.value_reference(s))
            .collect();
        let (outputs, derivatives) =
            dependencies(&info, &M::state_space(&Parameters::default()), &info.states);
        // Initial values depend on all knowns (the states' start values): the computed
        // outputs and the derivatives are initial unknowns.
        let mut initial: Vec<(ValueReference, Option<Vec<ValueReference>>)> = outputs
            .iter()
            .filter(|(vr, _)| info.variables[vr.index()].start.is_none())
            .map(|(vr, _)| (*vr, None))
            .collect();
        initial.extend(derivatives.iter().map(|(vr, _)| (*vr, None)));
        info.output_dependencies = outputs;
        info.derivative_dependencies = derivatives;
        info.initial_dependencies = initial;
        info
    }

    fn check(info: &FmuInfo, values: &Values) -> Result<Vec<String>, String> {
        let layout = Layout::of::<M>(info)?;
        let warnings = M::validate(&layout.parameters(values)).map_err(|e| e.to_string())?;
        // r_eff has passed its bounds check (finite, >= 0); zero makes no torque.
        let r_eff = values.real(layout.r_eff);
        if r_eff <= 0.0 {
            return Err(format!(
                "parameter r_eff = {r_eff:?} is not allowed: it must be a finite number > 0 (m)"
            ));
        }
        Ok(warnings.iter().map(|w| w.to_string()).collect())
    }

    fn new(info: &FmuInfo, values: &Values) -> Result<Self, String> {
        let layout = Layout::of::<M>(info)?;
        let p = layout.parameters(values);
        M::validate(&p).map_err(|e| e.to_string())?;
        let mut stepper = Stepper::new(M::realization(&p));
        // The states' start values (0 unless set before initialization).
        let x0: Vec<f64> = layout.states.iter().map(|&s| values.real(s)).collect();
        if x0.iter().any(|&x| x != 0.0) {
            stepper.set_state(&x0);
        }
        Ok(BrakeSlave {
            stepper,
            paper: M::state_space(&p),
            torque_per_force: layout.torque_per_force(values, &p),
            layout: Arc::new(layout),
            model: PhantomData,
        })
    }

    fn do_step(&mut self, values: &Values, rates: &InputRates, h: f64) -> Result<(), String> {
        let v_m = self.layout.v_m;
        self.stepper
            .step(values.real(v_m), rates.rate(v_m), h)
            .map_err(|e| e.to_string())
    }

    fn output(&self, vr: ValueReference, values: &Values) -> f64 {
        let (row, factor) = self.output_row(vr);
        factor * self.stepper.output(row, values.real(self.layout.v_m))
    }

    fn output_derivative(&self, vr: ValueReference, values: &Values, rates: &InputRates) -> f64 {
        let (row, factor) = self.output_row(vr);
        let v_m = self.layout.v_m;
        factor
            * self
                .stepper
                .output_derivative(row, values.real(v_m), rates.rate(v_m))
    }

    fn partial_derivative(&self, output: ValueReference, _: ValueReference, _: &Values) -> f64 {
        // V_m is the only input.
        let (row, factor) = self.output_row(output);
        factor * self.stepper.model().d[row]
    }

    fn retune(&mut self, info: &FmuInfo, values: &Values) -> Result<(), String> {
        let p = self.layout.parameters(values);
        M::validate(&p).map_err(|e| e.to_string())?;
        debug_assert_eq!(info.variables.len(), self.layout.roles.len());
        self.stepper.retarget(M::realization(&p));
        self.paper = M::state_space(&p);
        self.torque_per_force = self.layout.torque_per_force(values, &p);
        Ok(())
    }

    fn continuous(&self, vr: ValueReference, values: &Values) -> f64 {
        let u = values.real(self.layout.v_m);
        match self.layout.roles.get(vr.index()) {
            // der(state k) = A_k x + B_k u
            Some(&Role::Derivative(k)) => {
                self.times_states(self.paper.a.row(k).iter().copied(), values) + self.paper.b[k] * u
            }
            _ => {
                let (row, factor) = self.output_row(vr);
                let y = self.times_states(self.paper.c.row(row).iter().copied(), values);
                factor * (y + self.paper.d[row] * u)
            }
        }
    }

    fn continuous_partial(&self, unknown: ValueReference, known: ValueReference) -> f64 {
        let column = self.layout.states.iter().position(|s| s.vr() == known);
        match self.layout.roles.get(unknown.index()) {
            Some(&Role::Derivative(k)) => match column {
                Some(j) => self.paper.a[(k, j)],
                None => self.paper.b[k],
            },
            _ => {
                let (row, factor) = self.output_row(unknown);
                factor
                    * match column {
                        Some(j) => self.paper.c[(row, j)],
                        None => self.paper.d[row],
                    }
            }
        }
    }

    fn save(&self) -> Vec<f64> {
        self.stepper.save()
    }

    fn restore(info: &FmuInfo, values: &Values, saved: &[f64]) -> Result<Self, String> {
        let mut slave = Self::new(info, values)?;
        slave.stepper.restore(saved)?;
        Ok(slave)
    }
}

/// The FMU's info for a model chosen at run time.
pub fn info(id: ModelId) -> FmuInfo {
    use ewb_models::models::*;
    match id {
        ModelId::Benchmark => BrakeSlave::<Benchmark>::info(),
        ModelId::Rom1 => BrakeSlave::<Rom1>::info(),
        ModelId::Rom2 => BrakeSlave::<Rom2>::info(),
        ModelId::Rom3 => BrakeSlave::<Rom3>::info(),
        ModelId::Rom4 => BrakeSlave::<Rom4>::info(),
        ModelId::Rom5 => BrakeSlave::<Rom5>::info(),
        ModelId::Rom6 => BrakeSlave::<Rom6>::info(),
    }
}

/// The modelDescription.xml of a model's FMU.
pub fn model_description(id: ModelId) -> String {
    fmi_export::description::model_description(&info(id))
}

/// The number of variables all seven FMUs share (the state derivatives of Model Exchange
/// follow them, one per state of the model).
pub fn common_variables() -> usize {
    info(ModelId::Benchmark)
        .variables
        .iter()
        .filter(|v| v.causality != Causality::Local)
        .count()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every variable the glue needs is in every model's table, and every output and
    /// derivative has its role.
    #[test]
    fn every_model_finds_its_layout() {
        for id in ModelId::ALL {
            let info = info(id);
            let layout = match id {
                ModelId::Benchmark => Layout::of::<ewb_models::models::Benchmark>(&info),
                ModelId::Rom1 => Layout::of::<ewb_models::models::Rom1>(&info),
                ModelId::Rom2 => Layout::of::<ewb_models::models::Rom2>(&info),
                ModelId::Rom3 => Layout::of::<ewb_models::models::Rom3>(&info),
                ModelId::Rom4 => Layout::of::<ewb_models::models::Rom4>(&info),
                ModelId::Rom5 => Layout::of::<ewb_models::models::Rom5>(&info),
                ModelId::Rom6 => Layout::of::<ewb_models::models::Rom6>(&info),
            }
            .unwrap();
            assert_eq!(layout.states.len(), id.order(), "{id}");
            for (v, role) in info.variables.iter().zip(&layout.roles) {
                let expected = match (v.causality, *role) {
                    // T_b is F_c's row times the torque factor; the others their own row.
                    (Causality::Output, Role::Output { row, torque }) => {
                        ewb_models::models::OUTPUTS[row] == if torque { "F_c" } else { v.name }
                    }
                    (Causality::Local, Role::Derivative(k)) => {
                        v.name == format!("der({})", id.states()[k])
                    }
                    (Causality::Input | Causality::Parameter, Role::Value) => true,
                    _ => false,
                };
                assert!(expected, "{id} {}: {role:?}", v.name);
            }
        }
    }
}
