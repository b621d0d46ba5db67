//! The one table of variables all seven brake FMUs share, with its units and enumeration.

use crate::setting_variables::{parameter, real, setting_kind};
use ewb_models::brake::parameters::{Actuation, REAL_PARAMETERS};
use ewb_models::brake::{Model, OUTPUT_UNITS, OUTPUTS};
use ewb_models::design::{Choice, ChoiceValues, Design, INSTALLATION, Installed};
use ewb_models::ecu::GAINS;
use ewb_models::hybrid::ContactLaw;
use fmi_export::variables::{
    Causality, EnumerationItem, EnumerationType, Kind, Unit, Value, ValueReference, Variability,
    Variable,
};

pub use ewb_models::design::{
    ACTUATIONS, CONTACTS, CONTROLS, Control, DEFAULT_R_EFF, DEFAULT_V_MAX, MAX_N_FACES,
};
use ewb_models::design::{Items, item_value, model_value};

/// An enumeration as the modelDescription declares it.
fn enumeration_type<T>(name: &'static str, items: &Items<T>) -> EnumerationType {
    EnumerationType {
        name,
        items: items
            .iter()
            .map(|item| EnumerationItem {
                name: item.name,
                value: item.code,
                description: item.meaning,
            })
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

/// The Control enumeration value of a control mode.
pub fn control_value(control: Control) -> i32 {
    ewb_models::design::item_value(&CONTROLS, control)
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

/// The table of variables, identical in all seven FMUs except for the descriptions of the
/// parameters a model neglects, and the state derivatives (Model Exchange) after it. Every
/// setting's name, unit, range and description comes from its one declaration in
/// ewb-models (the paper's parameters, the installation, the ECU's gains).
pub fn variables<M: Model>() -> Vec<Variable> {
    let design = Design::default();
    let p = &design.parameters;
    let mut v = vec![
        Variable::input("V_m", real("V", None, None), Value::Real(0.0))
            .described("Motor voltage, held over each communication step"),
    ];
    // A state starts from its start value (0: the brake released and at rest).
    let output = |name, unit, description: &str| {
        let kind = real(unit, None, None);
        if M::STATES.contains(&name) {
            Variable::state(name, kind, 0.0).with_nominal(nominal(name))
        } else {
            Variable::output(name, kind)
        }
        .described(description)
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
        let mut kind = setting_kind(rp);
        if let Kind::Real { display_unit, .. } = &mut kind {
            *display_unit = (rp.name == "alpha").then_some("deg");
        }
        let mut variable =
            Variable::parameter(rp.name, kind, Value::Real((rp.get)(p))).described(description);
        // Pad friction changes during a braking manoeuvre: mu may change between steps.
        if rp.name == "mu" {
            variable = variable.with_variability(Variability::Tunable);
        }
        v.push(variable);
    }
    for setting in INSTALLATION {
        // Force-request mode, after the variables of earlier versions (whose value
        // references stay as they were): its input before its parameters.
        if setting.name() == "control" {
            v.push(
                Variable::input("F_req", real("N", None, None), Value::Real(0.0)).described(
                    "Requested clamping force (control = force): sampled by the ECU at its \
                     instants; <= 0 releases the brake",
                ),
            );
        }
        v.push(match setting {
            Installed::Real(s) => parameter(s, &design),
            Installed::Choice(c) => choice(c, &design).described(c.description),
        });
    }
    for gain in &GAINS {
        v.push(parameter(gain, &design.gains));
    }
    // Issue 33: at the end of the table the seven share, so that its value reference is the
    // same in all of them (the state derivatives after it move by one).
    v.push(
        Variable::parameter(
            PREPARED_STEP_SIZE,
            real("s", Some(0.0), None),
            Value::Real(0.0),
        )
        .described(
            "Prepares this communication step size: an importer that declares the step \
                 size it will use here has it prepared at the exit of Initialization Mode, so \
                 that even the first step at it makes no heap call; 0 (the default) prepares \
                 none, and the first step prepares its own. Any other size is stepped \
                 exactly too",
        ),
    );
    // Model Exchange: the derivative of each state of this model, after the common table.
    for &state in M::STATES {
        // Every state is an output of the table above.
        let Some(of) = v.iter().position(|x| x.name == state) else {
            continue;
        };
        let (name, unit, _) = DERIVATIVES[output_index(state)];
        v.push(
            Variable::derivative_of(name, real(unit, None, None), ValueReference::at(of))
                .described(format!("Time derivative of {state} (Model Exchange)")),
        );
    }
    // FMI 3.0 only, after everything FMI 2.0 has: time, and the event indicator FMI 3.0
    // declares as a variable.
    v.push(Variable::time("s"));
    v.push(
        Variable::new(
            CONTACT_INDICATOR,
            Causality::Local,
            Variability::Continuous,
            real("m", None, None),
        )
        .fmi3_only()
        .described(
            "Event indicator of the contact switch (Model Exchange): -X_w (-g theta_m in ROMs \
             5 and 6), > 0 exactly while the pads are lifted; -1 under the linear contact law",
        ),
    );
    v
}

/// The name of the parameter by which an importer declares its step size.
pub const PREPARED_STEP_SIZE: &str = "prepared_step_size";

/// The name of the FMI 3.0 event indicator variable.
pub const CONTACT_INDICATOR: &str = "contact_indicator";

/// A state's magnitude in the paper's 12 V step (peaks, to a power of ten: X_w 1.7 mm,
/// V_w 1.6 mm/s, theta_m 96 rad, omega_m 91 rad/s, I_m 25 A), FMI 3.0's nominal.
fn nominal(state: &str) -> f64 {
    match state {
        "X_w" | "V_w" => 1e-3,
        "theta_m" | "omega_m" => 100.0,
        _ => 10.0,
    }
}

/// A choice as a parameter with the design's value as its start value.
fn choice(c: &Choice, design: &Design) -> Variable {
    let enumeration =
        |declared_type, item| (Kind::Enumeration { declared_type }, Value::Integer(item));
    let (kind, start) = match c.values {
        ChoiceValues::Faces => (
            Kind::Integer {
                min: Some(1),
                max: Some(MAX_N_FACES),
            },
            Value::Integer(design.n_faces),
        ),
        ChoiceValues::Actuation => enumeration(
            ACTUATION_TYPE,
            item_value(&ACTUATIONS, design.parameters.actuation),
        ),
        ChoiceValues::Contact => enumeration(CONTACT_TYPE, item_value(&CONTACTS, design.contact)),
        ChoiceValues::Control => enumeration(CONTROL_TYPE, item_value(&CONTROLS, design.control)),
        ChoiceValues::ForceFlag => (
            Kind::Boolean,
            Value::Boolean(design.control == Control::Force),
        ),
    };
    Variable::parameter(c.name, kind, start)
}

/// The position of a model output in `OUTPUTS` (0, F_c, for a name that is none).
pub fn output_index(name: &str) -> usize {
    OUTPUTS.iter().position(|o| *o == name).unwrap_or(0)
}
