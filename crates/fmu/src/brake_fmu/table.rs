//! The one table of variables all seven brake FMUs share, with its units and enumeration.

use ewb_models::brake::parameters::{Actuation, Parameters, REAL_PARAMETERS};
use ewb_models::brake::{Model, OUTPUT_UNITS, OUTPUTS};
use ewb_models::ecu::{GAINS, Gains};
use ewb_models::hybrid::ContactLaw;
use fmi_export::variables::{
    Causality, EnumerationType, Kind, Unit, Value, ValueReference, Variability, Variable,
};

pub use ewb_models::brake::design::{
    ACTUATIONS, CONTACTS, CONTROLS, Control, DEFAULT_N_FACES, DEFAULT_R_EFF, DEFAULT_V_MAX,
    MAX_N_FACES,
};
use ewb_models::brake::design::{Items, item_value, model_value};

/// An enumeration as the modelDescription declares it.
fn enumeration_type<T>(name: &'static str, items: &Items<T>) -> EnumerationType {
    EnumerationType {
        name,
        items: items
            .iter()
            .map(|&(_, value, item, meaning)| (item, value, meaning))
            .collect(),
    }
}

/// The declared type of the `actuation` parameter.
pub const ACTUATION_TYPE: &str = "Actuation";

/// The Actuation enumeration as the modelDescription declares it.
pub fn actuation_type() -> EnumerationType {
    enumeration_type(ACTUATION_TYPE, &ACTUATIONS)
}

/// The actuation of an Actuation enumeration value (the optimised one, the default, for a
/// value that is no item).
pub fn actuation_of(item: i32) -> Actuation {
    model_value(&ACTUATIONS, item, Actuation::Optimised)
}

/// The declared type of the `contact` parameter.
pub const CONTACT_TYPE: &str = "Contact";

/// The Contact enumeration as the modelDescription declares it.
pub fn contact_type() -> EnumerationType {
    enumeration_type(CONTACT_TYPE, &CONTACTS)
}

/// The contact law of a Contact enumeration value (unilateral, the default, for a value
/// that is no item).
pub fn contact_of(item: i32) -> ContactLaw {
    model_value(&CONTACTS, item, ContactLaw::Unilateral)
}

/// The declared type of the `control` parameter.
pub const CONTROL_TYPE: &str = "Control";

/// The Control enumeration as the modelDescription declares it.
pub fn control_type() -> EnumerationType {
    enumeration_type(CONTROL_TYPE, &CONTROLS)
}

/// The control mode of a Control enumeration value (voltage, the default, for a value that
/// is no item).
pub fn control_of(item: i32) -> Control {
    model_value(&CONTROLS, item, Control::Voltage)
}

/// Name, unit and meaning of the time derivative of each output that can be a state, in
/// the order of `OUTPUTS` (F_c is never a state).
const DERIVATIVES: [(&str, &str, &str); 6] = [
    ("", "", ""),
    ("der(X_w)", "m/s", "Wedge displacement"),
    ("der(V_w)", "m/s2", "Wedge speed"),
    ("der(theta_m)", "rad/s", "Motor angle"),
    ("der(omega_m)", "rad/s2", "Motor speed"),
    ("der(I_m)", "A/s", "Motor current"),
];

pub fn units() -> Vec<Unit> {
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
        u("s", [0, 0, 1, 0, 0, 0, 0, 0], vec![("ms", 1e3)]),
        u("V/N", [0, 1, -1, -1, 0, 0, 0, 0], vec![]),
        u("V/(N.s)", [0, 1, -2, -1, 0, 0, 0, 0], vec![]),
        u("V/rad", [1, 2, -3, -1, 0, 0, 0, -1], vec![]),
    ]
}

fn real(unit: &'static str, min: Option<f64>, max: Option<f64>) -> Kind {
    Kind::Real {
        unit,
        display_unit: None,
        min,
        max,
    }
}

/// The table of variables, identical in all seven FMUs except for the descriptions of the
/// parameters a model neglects, and the state derivatives (Model Exchange) after it.
pub fn variables<M: Model>() -> Vec<Variable> {
    let p = Parameters::default();
    let mut v = vec![Variable {
        name: "V_m",
        description: "Motor voltage, held over each communication step".into(),
        causality: Causality::Input,
        variability: Variability::Continuous,
        kind: real("V", None, None),
        start: Some(Value::Real(0.0)),
        derivative: None,
    }];
    let output = |name, unit, description: &str| Variable {
        name,
        description: description.to_string(),
        causality: Causality::Output,
        variability: Variability::Continuous,
        kind: real(unit, None, None),
        // A state starts from its start value (0: the brake released and at rest).
        start: M::STATES.contains(&name).then_some(Value::Real(0.0)),
        derivative: None,
    };
    v.push(output("F_c", "N", "Clamping force, eq. (7)"));
    v.push(output(
        "T_b",
        "N.m",
        "Brake torque n_faces * mu * r_eff * F_c",
    ));
    for (i, &name) in OUTPUTS.iter().enumerate().skip(1) {
        let how = if M::STATES.contains(&name) {
            "a state of this model"
        } else {
            "computed from this model's states by the relations its reduction used"
        };
        let meaning = DERIVATIVES[i].2;
        v.push(output(name, OUTPUT_UNITS[i], &format!("{meaning} ({how})")));
    }
    v.push(output(
        "V_drive",
        "V",
        "The voltage applied to the motor: V_m clamped to [-V_max, V_max], or the ECU's \
         held voltage (control = force)",
    ));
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
        // Pad friction changes during a braking manoeuvre: mu may change between steps.
        let variability = if rp.name == "mu" {
            Variability::Tunable
        } else {
            Variability::Fixed
        };
        let mut kind = real(rp.unit, Some(min), max);
        if let Kind::Real { display_unit, .. } = &mut kind {
            *display_unit = (rp.name == "alpha").then_some("deg");
        }
        v.push(Variable {
            name: rp.name,
            description,
            causality: Causality::Parameter,
            variability,
            kind,
            start: Some(Value::Real((rp.get)(&p))),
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
        kind: real("m", Some(0.0), None),
        start: Some(Value::Real(DEFAULT_R_EFF)),
        derivative: None,
    });
    v.push(Variable {
        name: "n_faces",
        description: "Number of friction faces (pads) acting on the disc, for T_b".into(),
        causality: Causality::Parameter,
        variability: Variability::Fixed,
        kind: Kind::Integer {
            min: Some(1),
            max: Some(MAX_N_FACES),
        },
        start: Some(Value::Integer(DEFAULT_N_FACES)),
        derivative: None,
    });
    v.push(Variable {
        name: "actuation",
        description: "Actuation angle beta: tangential (beta = 0) or optimised (beta = alpha)"
            .into(),
        causality: Causality::Parameter,
        variability: Variability::Fixed,
        kind: Kind::Enumeration {
            declared_type: ACTUATION_TYPE,
        },
        start: Some(Value::Integer(item_value(&ACTUATIONS, p.actuation))),
        derivative: None,
    });
    v.push(Variable {
        name: "contact",
        description: "How the pads meet the disc: linear (the paper's equations for every \
                      X_w) or unilateral (no force while lifted, X_w < 0)"
            .into(),
        causality: Causality::Parameter,
        variability: Variability::Fixed,
        kind: Kind::Enumeration {
            declared_type: CONTACT_TYPE,
        },
        start: Some(Value::Integer(item_value(
            &CONTACTS,
            ContactLaw::Unilateral,
        ))),
        derivative: None,
    });
    v.push(Variable {
        name: "x_gap",
        description: "Clearance: at rest the pads stand x_gap off the disc (the start state \
                      is then X_w = -x_gap, theta_m = -x_gap/(a_3 a_4); unilateral contact)"
            .into(),
        causality: Causality::Parameter,
        variability: Variability::Fixed,
        kind: real("m", Some(0.0), Some(ewb_models::brake::design::MAX_X_GAP)),
        start: Some(Value::Real(0.0)),
        derivative: None,
    });
    v.push(Variable {
        name: "V_max",
        description: format!(
            "Supply limit: the motor sees V_m clamped to [-V_max, V_max] (the driver \
             saturates; default {DEFAULT_V_MAX} V)"
        ),
        causality: Causality::Parameter,
        variability: Variability::Fixed,
        kind: real("V", Some(0.0), None),
        start: Some(Value::Real(DEFAULT_V_MAX)),
        derivative: None,
    });
    // Force-request mode, after the variables of earlier versions (whose value references
    // stay as they were).
    v.push(Variable {
        name: "F_req",
        description: "Requested clamping force (control = force): sampled by the ECU at its \
                      instants; <= 0 releases the brake"
            .into(),
        causality: Causality::Input,
        variability: Variability::Continuous,
        kind: real("N", None, None),
        start: Some(Value::Real(0.0)),
        derivative: None,
    });
    v.push(Variable {
        name: "control",
        description: "How the motor is commanded: voltage (the input V_m) or force (the \
                      brake ECU's sampled controller tracks the input F_req)"
            .into(),
        causality: Causality::Parameter,
        variability: Variability::Fixed,
        kind: Kind::Enumeration {
            declared_type: CONTROL_TYPE,
        },
        start: Some(Value::Integer(item_value(&CONTROLS, Control::Voltage))),
        derivative: None,
    });
    v.push(Variable {
        name: "force_control",
        description: "true selects force-request mode, as control = force does: for \
                      importers that cannot set Enumerations (libcosim ignores them)"
            .into(),
        causality: Causality::Parameter,
        variability: Variability::Fixed,
        kind: Kind::Boolean,
        start: Some(Value::Boolean(false)),
        derivative: None,
    });
    let gains = Gains::default();
    for gain in &GAINS {
        let (min, max) = gain.range.bounds();
        v.push(Variable {
            name: gain.name,
            description: gain.description.into(),
            causality: Causality::Parameter,
            variability: Variability::Fixed,
            kind: real(gain.unit, Some(min), max),
            start: Some(Value::Real((gain.get)(&gains))),
            derivative: None,
        });
    }
    // Model Exchange: the derivative of each state of this model, after the common table.
    for &state in M::STATES {
        let (k, of) = (output_index(state), v.iter().position(|x| x.name == state));
        let (name, unit, _) = DERIVATIVES[k];
        v.push(Variable {
            name,
            description: format!("Time derivative of {state} (Model Exchange)"),
            causality: Causality::Local,
            variability: Variability::Continuous,
            kind: real(unit, None, None),
            start: None,
            derivative: of.map(ValueReference::at),
        });
    }
    v
}

/// The position of a model output in `OUTPUTS` (0, F_c, for a name that is none).
pub fn output_index(name: &str) -> usize {
    OUTPUTS.iter().position(|o| *o == name).unwrap_or(0)
}
