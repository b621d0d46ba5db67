//! The EWB models as FMI slaves: the one table of variables that all seven FMUs share, and
//! the glue between it and a model. The FMI layer (crate `fmi-export`) knows nothing of
//! brakes; the models (crate `ewb-models`) know nothing of FMI; this module is where they meet.

use ewb_models::models::{Model, ModelId, OUTPUT_UNITS, OUTPUTS, StateSpace};
use ewb_models::parameters::{Actuation, Parameters, REAL_PARAMETERS};
use ewb_models::stepper::Stepper;
use fmi_export::instance::Slave;
use fmi_export::variables::{
    Capabilities, Causality, EnumerationType, FmuInfo, Kind, Unit, Variability, Variable,
    stable_guid,
};
use std::marker::PhantomData;

/// Value reference of the input V_m.
pub const VR_V_M: usize = 0;
/// Value reference of F_c; T_b follows, then the model outputs X_w ... I_m.
pub const VR_F_C: usize = 1;
pub const VR_T_B: usize = 2;
/// Value reference of the first physical parameter (R_m); the 15 follow in paper order.
pub const VR_PARAMETERS: usize = 8;
pub const VR_R_EFF: usize = VR_PARAMETERS + REAL_PARAMETERS.len();
pub const VR_N_FACES: usize = VR_R_EFF + 1;
pub const VR_ACTUATION: usize = VR_N_FACES + 1;

/// Value references of a model's states (outputs), in the model's order.
fn state_vrs<M: Model>() -> Vec<usize> {
    M::STATES
        .iter()
        .map(|s| {
            output_vr(
                OUTPUTS
                    .iter()
                    .position(|o| o == s)
                    .expect("states are outputs"),
            )
        })
        .collect()
}

/// The default effective friction radius of the disc [m]. The paper stops at the clamping
/// force and its design gives no disc; 0.12 m is an assumption: a typical passenger-car front
/// disc of about 300 mm diameter with the pads' centre of pressure at 0.8 of its radius.
pub const DEFAULT_R_EFF: f64 = 0.12;

/// The model outputs' value references in the order of `OUTPUTS` (F_c, X_w, ... I_m); the
/// inverse of the mapping in `BrakeSlave::output`.
fn output_vr(i: usize) -> usize {
    if i == 0 { VR_F_C } else { VR_T_B + i }
}

/// The design from the values of the parameter variables.
pub fn parameters_from(values: &[f64]) -> Parameters {
    let mut p = Parameters::default();
    for (k, rp) in REAL_PARAMETERS.iter().enumerate() {
        (rp.set)(&mut p, values[VR_PARAMETERS + k]);
    }
    p.actuation = if values[VR_ACTUATION] == 1.0 {
        Actuation::Tangential
    } else {
        Actuation::Optimised
    };
    p
}

fn units() -> Vec<Unit> {
    // Exponents of kg, m, s, A, K, mol, cd, rad.
    let u = |name, base, display: Vec<(&'static str, f64)>| Unit {
        name,
        base,
        display,
    };
    vec![
        u("V", [1, 2, -3, -1, 0, 0, 0, 0], vec![]),
        u("N", [1, 1, -2, 0, 0, 0, 0, 0], vec![("kN", 1e-3)]),
        u("N.m", [1, 2, -2, 0, 0, 0, 0, 0], vec![]),
        u("m", [0, 1, 0, 0, 0, 0, 0, 0], vec![("mm", 1e3)]),
        u("m/s", [0, 1, -1, 0, 0, 0, 0, 0], vec![("mm/s", 1e3)]),
        u(
            "rad",
            [0, 0, 0, 0, 0, 0, 0, 1],
            vec![("deg", 180.0 / std::f64::consts::PI)],
        ),
        u(
            "rad/s",
            [0, 0, -1, 0, 0, 0, 0, 1],
            vec![("rpm", 30.0 / std::f64::consts::PI)],
        ),
        u("A", [0, 0, 0, 1, 0, 0, 0, 0], vec![]),
        u("Ohm", [1, 2, -3, -2, 0, 0, 0, 0], vec![]),
        u("H", [1, 2, -2, -2, 0, 0, 0, 0], vec![("mH", 1e3)]),
        u("V.s/rad", [1, 2, -2, -1, 0, 0, 0, -1], vec![]),
        u("N.m/A", [1, 2, -2, -1, 0, 0, 0, 0], vec![]),
        u("kg.m2", [1, 2, 0, 0, 0, 0, 0, 0], vec![]),
        u("N.m.s/rad", [1, 2, -1, 0, 0, 0, 0, -1], vec![]),
        u("N/m", [1, 0, -2, 0, 0, 0, 0, 0], vec![]),
        u("N.s/m", [1, 0, -1, 0, 0, 0, 0, 0], vec![]),
        u("kg", [1, 0, 0, 0, 0, 0, 0, 0], vec![]),
        u("1", [0, 0, 0, 0, 0, 0, 0, 0], vec![]),
        u("m/s2", [0, 1, -2, 0, 0, 0, 0, 0], vec![]),
        u("rad/s2", [0, 0, -2, 0, 0, 0, 0, 1], vec![]),
        u("A/s", [0, 0, -1, 1, 0, 0, 0, 0], vec![]),
    ]
}

/// The table of variables, identical in all seven FMUs except for the descriptions of the
/// parameters a model neglects.
fn variables<M: Model>() -> Vec<Variable> {
    let p = Parameters::default();
    let real = |unit, display_unit, min, max| Kind::Real {
        unit,
        display_unit,
        min,
        max,
    };
    let mut v = vec![Variable {
        name: "V_m",
        description: "Motor voltage, held over each communication step".into(),
        causality: Causality::Input,
        variability: Variability::Continuous,
        kind: real("V", None, None, None),
        start: Some(0.0),
        derivative: None,
    }];
    let output = |name, unit, description: &str| Variable {
        name,
        description: description.to_string(),
        causality: Causality::Output,
        variability: Variability::Continuous,
        kind: real(unit, None, None, None),
        // A state starts from its start value (0: the brake released and at rest).
        start: M::STATES.contains(&name).then_some(0.0),
        derivative: None,
    };
    v.push(output("F_c", "N", "Clamping force, eq. (7)"));
    v.push(output(
        "T_b",
        "N.m",
        "Brake torque n_faces * mu * r_eff * F_c",
    ));
    let meaning = [
        "",
        "Wedge displacement",
        "Wedge speed",
        "Motor angle",
        "Motor speed",
        "Motor current",
    ];
    for i in 1..OUTPUTS.len() {
        let how = if M::STATES.contains(&OUTPUTS[i]) {
            "a state of this model"
        } else {
            "computed from this model's states by the relations its reduction used"
        };
        v.push(output(
            OUTPUTS[i],
            OUTPUT_UNITS[i],
            &format!("{} ({how})", meaning[i]),
        ));
    }
    for rp in &REAL_PARAMETERS {
        let neglected = M::NEGLECTS.iter().find(|n| n.parameter() == rp.name);
        let description = match neglected {
            Some(n) => format!(
                "{} (ignored by this model, which neglects the {})",
                rp.description,
                n.describe()
            ),
            None => rp.description.to_string(),
        };
        let (min, max) = rp.range.bounds();
        let display = (rp.name == "alpha").then_some("deg");
        // Pad friction changes during a braking manoeuvre: mu may change between steps.
        let variability = if rp.name == "mu" {
            Variability::Tunable
        } else {
            Variability::Fixed
        };
        v.push(Variable {
            name: rp.name,
            description,
            causality: Causality::Parameter,
            variability,
            kind: real(rp.unit, display, Some(min), max),
            start: Some((rp.get)(&p)),
            derivative: None,
        });
    }
    v.push(Variable {
        name: "r_eff",
        description: format!(
            "Effective friction radius of the disc, for T_b. The paper gives none: the default \
             {DEFAULT_R_EFF} m assumes a typical passenger-car disc of 300 mm diameter"
        ),
        causality: Causality::Parameter,
        variability: Variability::Fixed,
        kind: real("m", None, Some(0.0), None),
        start: Some(DEFAULT_R_EFF),
        derivative: None,
    });
    v.push(Variable {
        name: "n_faces",
        description: "Number of friction faces (pads) acting on the disc, for T_b".into(),
        causality: Causality::Parameter,
        variability: Variability::Fixed,
        kind: Kind::Integer {
            min: Some(1),
            max: Some(16),
        },
        start: Some(2.0),
        derivative: None,
    });
    v.push(Variable {
        name: "actuation",
        description: "Actuation angle beta: tangential (beta = 0) or optimised (beta = alpha)"
            .into(),
        causality: Causality::Parameter,
        variability: Variability::Fixed,
        kind: Kind::Enumeration {
            declared_type: "Actuation",
        },
        start: Some(2.0),
        derivative: None,
    });
    debug_assert_eq!(v.len(), VR_ACTUATION + 1);
    // Model Exchange: the derivative of each state of this model, after the common table.
    for state in M::STATES {
        let k = OUTPUTS
            .iter()
            .position(|o| o == state)
            .expect("states are outputs");
        v.push(Variable {
            name: DERIVATIVE_NAMES[k],
            description: format!("Time derivative of {state} (Model Exchange)"),
            causality: Causality::Local,
            variability: Variability::Continuous,
            kind: real(DERIVATIVE_UNITS[k], None, None, None),
            start: None,
            derivative: Some(output_vr(k)),
        });
    }
    v
}

/// Names and units of the derivatives of the outputs that can be states.
const DERIVATIVE_NAMES: [&str; 6] = [
    "",
    "der(X_w)",
    "der(V_w)",
    "der(theta_m)",
    "der(omega_m)",
    "der(I_m)",
];
const DERIVATIVE_UNITS: [&str; 6] = ["", "m/s", "m/s2", "rad/s", "rad/s2", "A/s"];

/// An EWB model served as an FMI 2.0 Co-Simulation slave.
pub struct BrakeSlave<M: Model> {
    stepper: Stepper,
    /// The model in its own coordinates, for Model Exchange.
    paper: StateSpace,
    /// Value references of the states (outputs), in the model's order.
    states: Vec<usize>,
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
            states: self.states.clone(),
            torque_per_force: self.torque_per_force,
            model: PhantomData,
        }
    }
}

impl<M: Model> BrakeSlave<M> {
    /// The model output index (in `OUTPUTS`) of an output's value reference, and the factor
    /// that turns it into the variable (T_b is n_faces mu r_eff F_c).
    fn output_index(&self, vr: usize) -> (usize, f64) {
        match vr {
            VR_T_B => (0, self.torque_per_force),
            VR_F_C => (0, 1.0),
            _ => (vr - VR_T_B, 1.0),
        }
    }
}

impl<M: Model> Slave for BrakeSlave<M> {
    fn info() -> FmuInfo {
        let id = M::ID;
        let ss = M::state_space(&Parameters::default());
        let version = env!("CARGO_PKG_VERSION");
        // Each output depends on the states in its row of C and, where the model feeds it
        // through (D != 0), on V_m; each derivative on the states in its row of A and, where
        // B != 0, on V_m. Initial values depend on all knowns (the states' start values).
        let variables = variables::<M>();
        let states = state_vrs::<M>();
        let depends = |row: &[f64], direct: f64| -> Vec<usize> {
            let mut deps: Vec<usize> = row
                .iter()
                .zip(&states)
                .filter(|(c, _)| **c != 0.0)
                .map(|(_, s)| *s)
                .collect();
            if direct != 0.0 {
                deps.push(VR_V_M);
            }
            deps.sort();
            deps
        };
        let mut outputs = Vec::new();
        for i in 0..OUTPUTS.len() {
            let row: Vec<f64> = ss.c.row(i).iter().copied().collect();
            outputs.push((output_vr(i), depends(&row, ss.d[i])));
            if i == 0 {
                outputs.push((VR_T_B, depends(&row, ss.d[0])));
            }
        }
        let derivative_vrs: Vec<usize> = (VR_ACTUATION + 1..variables.len()).collect();
        let derivatives = derivative_vrs
            .iter()
            .enumerate()
            .map(|(k, &vr)| {
                let row: Vec<f64> = ss.a.row(k).iter().copied().collect();
                (vr, depends(&row, ss.b[k]))
            })
            .collect();
        let mut initial: Vec<(usize, Option<Vec<usize>>)> = outputs
            .iter()
            .filter(|(vr, _)| variables[*vr].start.is_none())
            .map(|(vr, _)| (*vr, None))
            .collect();
        initial.extend(derivative_vrs.iter().map(|&vr| (vr, None)));
        FmuInfo {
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
            units: units(),
            enumerations: vec![EnumerationType {
                name: "Actuation",
                items: vec![
                    (
                        "tangential",
                        1,
                        "beta = 0: the screw acts parallel to the disc",
                    ),
                    (
                        "optimised",
                        2,
                        "beta = alpha: the screw acts along the wedge",
                    ),
                ],
            }],
            log_categories: fmi_export::instance::LOG_CATEGORIES.to_vec(),
            default_experiment: (0.0, 2.0, 1e-3),
            output_dependencies: outputs,
            initial_dependencies: initial,
            states,
            derivative_dependencies: derivatives,
        }
    }

    fn check(values: &[f64]) -> Result<Vec<String>, String> {
        let p = parameters_from(values);
        let warnings = M::validate(&p).map_err(|e| e.to_string())?;
        // r_eff has passed its bounds check (finite, >= 0); zero makes no torque.
        if values[VR_R_EFF] <= 0.0 {
            return Err(format!(
                "parameter r_eff = {:?} is not allowed: it must be a finite number > 0 (m)",
                values[VR_R_EFF]
            ));
        }
        Ok(warnings.iter().map(|w| w.to_string()).collect())
    }

    fn new(values: &[f64]) -> Result<Self, String> {
        let p = parameters_from(values);
        M::validate(&p).map_err(|e| e.to_string())?;
        let states = state_vrs::<M>();
        let mut stepper = Stepper::new(M::realization(&p));
        // The states' start values (0 unless set before initialization).
        let x0: Vec<f64> = states.iter().map(|&vr| values[vr]).collect();
        if x0.iter().any(|&x| x != 0.0) {
            stepper.set_state(&x0);
        }
        Ok(BrakeSlave {
            stepper,
            paper: M::state_space(&p),
            states,
            torque_per_force: values[VR_N_FACES] * p.mu * values[VR_R_EFF],
            model: PhantomData,
        })
    }

    fn do_step(&mut self, values: &[f64], derivatives: &[f64], h: f64) -> Result<(), String> {
        self.stepper
            .step(values[VR_V_M], derivatives[VR_V_M], h)
            .map_err(|e| e.to_string())
    }

    fn output(&self, vr: usize, values: &[f64]) -> f64 {
        let (i, factor) = self.output_index(vr);
        factor * self.stepper.output(i, values[VR_V_M])
    }

    fn output_derivative(&self, vr: usize, values: &[f64], derivatives: &[f64]) -> f64 {
        let (i, factor) = self.output_index(vr);
        factor
            * self
                .stepper
                .output_derivative(i, values[VR_V_M], derivatives[VR_V_M])
    }

    fn partial_derivative(&self, output: usize, input: usize, _: &[f64]) -> f64 {
        debug_assert_eq!(input, VR_V_M, "V_m is the only input");
        let (i, factor) = self.output_index(output);
        factor * self.stepper.model().d[i]
    }

    fn retune(&mut self, values: &[f64]) -> Result<(), String> {
        let p = parameters_from(values);
        M::validate(&p).map_err(|e| e.to_string())?;
        self.stepper.retarget(M::realization(&p));
        self.paper = M::state_space(&p);
        self.torque_per_force = values[VR_N_FACES] * p.mu * values[VR_R_EFF];
        Ok(())
    }

    fn continuous(&self, vr: usize, values: &[f64]) -> f64 {
        let dot = |row: nalgebra::RowDVector<f64>| -> f64 {
            row.iter()
                .zip(&self.states)
                .map(|(a, &s)| a * values[s])
                .sum()
        };
        let u = values[VR_V_M];
        if vr > VR_ACTUATION {
            // der(state k) = A_k x + B_k u
            let k = vr - VR_ACTUATION - 1;
            dot(self.paper.a.row(k).into_owned()) + self.paper.b[k] * u
        } else {
            let (i, factor) = self.output_index(vr);
            factor * (dot(self.paper.c.row(i).into_owned()) + self.paper.d[i] * u)
        }
    }

    fn continuous_partial(&self, unknown: usize, known: usize) -> f64 {
        let column = self.states.iter().position(|&s| s == known);
        if unknown > VR_ACTUATION {
            let k = unknown - VR_ACTUATION - 1;
            match column {
                Some(j) => self.paper.a[(k, j)],
                None => self.paper.b[k],
            }
        } else {
            let (i, factor) = self.output_index(unknown);
            factor
                * match column {
                    Some(j) => self.paper.c[(i, j)],
                    None => self.paper.d[i],
                }
        }
    }

    fn save(&self) -> Vec<f64> {
        self.stepper.save()
    }

    fn restore(values: &[f64], saved: &[f64]) -> Result<Self, String> {
        let mut slave = Self::new(values)?;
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
