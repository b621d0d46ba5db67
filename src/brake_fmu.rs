//! The EWB models as FMI slaves: the one table of variables that all seven FMUs share, and
//! the glue between it and a model. The FMI layer (`crate::fmi`) knows nothing of brakes; the
//! models (`crate::models`) know nothing of FMI; this module is where they meet.

use crate::fmi::instance::Slave;
use crate::fmi::variables::{
    Causality, EnumerationType, FmuInfo, Kind, Unit, Variability, Variable, stable_guid,
};
use crate::models::{Model, ModelId, OUTPUT_UNITS, OUTPUTS};
use crate::parameters::{Actuation, Parameters, REAL_PARAMETERS};
use crate::stepper::Stepper;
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
    }];
    let output = |name, unit, description: &str| Variable {
        name,
        description: description.to_string(),
        causality: Causality::Output,
        variability: Variability::Continuous,
        kind: real(unit, None, None, None),
        start: None,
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
    });
    debug_assert_eq!(v.len(), VR_ACTUATION + 1);
    v
}

/// An EWB model served as an FMI 2.0 Co-Simulation slave.
pub struct BrakeSlave<M: Model> {
    stepper: Stepper,
    /// n_faces * mu * r_eff [m]
    torque_per_force: f64,
    model: PhantomData<M>,
}

// Not derived: that would ask M (a marker type) to be Clone.
impl<M: Model> Clone for BrakeSlave<M> {
    fn clone(&self) -> Self {
        BrakeSlave {
            stepper: self.stepper.clone(),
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
        // An output depends directly on V_m where the model feeds it through (D != 0), and
        // so, at initialization (x = 0), does its initial value, on V_m and R_m (D = 1/R_m).
        let feeds: Vec<usize> = (0..OUTPUTS.len()).filter(|&i| ss.d[i] != 0.0).collect();
        let mut outputs = Vec::new();
        let mut initial = Vec::new();
        for i in 0..OUTPUTS.len() {
            let vr = output_vr(i);
            let through = feeds.contains(&i);
            outputs.push((vr, if through { vec![VR_V_M] } else { vec![] }));
            initial.push((
                vr,
                if through {
                    vec![VR_V_M, VR_PARAMETERS]
                } else {
                    vec![]
                },
            ));
            if i == 0 {
                outputs.push((VR_T_B, vec![]));
                initial.push((VR_T_B, vec![]));
            }
        }
        FmuInfo {
            model_identifier: id.name(),
            model_name: id.name().to_string(),
            description: id.description(),
            version,
            guid: stable_guid(&format!("ewb:{}:{version}", id.name())),
            variables: variables::<M>(),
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
            log_categories: crate::fmi::instance::LOG_CATEGORIES.to_vec(),
            default_experiment: (0.0, 2.0, 1e-3),
            output_dependencies: outputs,
            initial_dependencies: initial,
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
        Ok(BrakeSlave {
            stepper: Stepper::new(M::realization(&p)),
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
        self.torque_per_force = values[VR_N_FACES] * p.mu * values[VR_R_EFF];
        Ok(())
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
    use crate::models::*;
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
    crate::fmi::description::model_description(&info(id))
}
