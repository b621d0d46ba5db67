//! A whole brake as its FMUs are parametrised: the paper's parameters ([`Parameters`]), how
//! the brake is installed (friction radius and faces, contact law, clearance, supply limit)
//! and how it is commanded (voltage or the ECU's force request, with the ECU's gains).
//!
//! Every setting has the name of its FMU parameter, so design files, `--set NAME=VALUE`,
//! sweeps and the FMUs speak one language. Enumerations are given by item name or by the
//! FMUs' item value (1, 2); `force_control` by `true`/`false`.

use crate::brake::ModelId;
use crate::brake::parameters::{
    Actuation, Parameters, REAL_PARAMETERS, Range, RealParameter, Setting, Warning,
};
use crate::ecu::{GAINS, Gain, Gains};
use crate::hybrid::ContactLaw;

/// The default effective friction radius of the disc [m]. The paper stops at the clamping
/// force and its design gives no disc; 0.12 m is an assumption: a typical passenger-car front
/// disc of about 300 mm diameter with the pads' centre of pressure at 0.8 of its radius.
pub const DEFAULT_R_EFF: f64 = 0.12;

/// The default supply limit [V]: the paper's 12 V step input is the supply voltage.
pub const DEFAULT_V_MAX: f64 = 12.0;

/// The default number of friction faces on the disc.
pub const DEFAULT_N_FACES: i32 = 2;

/// The largest number of friction faces allowed.
pub const MAX_N_FACES: i32 = 16;

/// How the motor is commanded.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Control {
    /// The input V_m drives the motor.
    Voltage,
    /// The brake ECU's sampled controller drives the motor to track the input F_req.
    Force,
}

/// One item of an enumeration setting.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Item<T> {
    /// What the item means to the models.
    pub value: T,
    /// Its item value, in the FMUs and design files.
    pub code: i32,
    /// Its name, in the FMUs and design files.
    pub name: &'static str,
    /// What it means, in words.
    pub meaning: &'static str,
}

/// The items of an enumeration setting.
pub type Items<T> = [Item<T>];

/// The items of `actuation`.
pub const ACTUATIONS: [Item<Actuation>; 2] = [
    Item {
        value: Actuation::Tangential,
        code: 1,
        name: Actuation::Tangential.name(),
        meaning: "beta = 0: the screw acts parallel to the disc",
    },
    Item {
        value: Actuation::Optimised,
        code: 2,
        name: Actuation::Optimised.name(),
        meaning: "beta = alpha: the screw acts along the wedge",
    },
];

/// The items of `contact`.
pub const CONTACTS: [Item<ContactLaw>; 2] = [
    Item {
        value: ContactLaw::Linear,
        code: 1,
        name: "linear",
        meaning: "the paper's equations for every X_w: the brake can pull (F_c < 0)",
    },
    Item {
        value: ContactLaw::Unilateral,
        code: 2,
        name: "unilateral",
        meaning: "no force while the pads are lifted off the disc (X_w < 0)",
    },
];

/// The items of `control`.
pub const CONTROLS: [Item<Control>; 2] = [
    Item {
        value: Control::Voltage,
        code: 1,
        name: "voltage",
        meaning: "the input V_m drives the motor (clamped to the supply limit)",
    },
    Item {
        value: Control::Force,
        code: 2,
        name: "force",
        meaning: "the brake ECU's sampled controller drives the motor to track the input F_req",
    },
];

/// The value of an item value (`default` for a value that is no item: checks refuse those
/// before a model sees them).
pub fn model_value<T: Copy>(items: &Items<T>, code: i32, default: T) -> T {
    items
        .iter()
        .find(|item| item.code == code)
        .map_or(default, |item| item.value)
}

/// The item value of `x`.
pub fn item_value<T: PartialEq>(items: &Items<T>, x: T) -> i32 {
    items
        .iter()
        .find(|item| item.value == x)
        .map_or(0, |item| item.code)
}

/// The name of `x` among `items`.
pub fn item_name<T: PartialEq>(items: &Items<T>, x: T) -> &'static str {
    items
        .iter()
        .find(|item| item.value == x)
        .map_or("?", |item| item.name)
}

/// A whole brake, by its FMU parameters.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Design {
    pub parameters: Parameters,
    /// Effective friction radius r_eff [m].
    pub r_eff: f64,
    /// Friction faces on the disc.
    pub n_faces: i32,
    pub contact: ContactLaw,
    /// Clearance x_gap [m]: at rest the pads stand x_gap off the disc.
    pub x_gap: f64,
    /// Supply limit V_max [V].
    pub v_max: f64,
    pub control: Control,
    pub gains: Gains,
}

impl Default for Design {
    /// The paper's design, installed as the FMUs' defaults.
    fn default() -> Self {
        Design {
            parameters: Parameters::default(),
            r_eff: DEFAULT_R_EFF,
            n_faces: DEFAULT_N_FACES,
            contact: ContactLaw::Unilateral,
            x_gap: 0.0,
            v_max: DEFAULT_V_MAX,
            control: Control::Voltage,
            gains: Gains::default(),
        }
    }
}

/// The largest clearance [m]: a caliper's pads stand a fraction of a millimetre off the
/// disc; 10 mm is beyond any brake, and the wedge travel to close it stays far from overflow.
pub const MAX_X_GAP: f64 = 1e-2;

/// The effective friction radius's range [m]: a disc's effective radius is some 0.1 to
/// 0.25 m on cars and trucks; 1 mm to 2 m keeps every brake and keeps T_b = n mu r_eff F_c
/// far from overflow.
pub const R_EFF_RANGE: (f64, f64) = (1e-3, 2.0);

/// The supply limit's range [V]: vehicle supplies are 12 V to 800 V; 1 mV to 1 kV keeps
/// every one of them.
pub const V_MAX_RANGE: (f64, f64) = (1e-3, 1e3);

/// The real settings of the installation (the others are the paper's parameters and the
/// ECU's gains). `{default}` in a description stands for the default value.
pub const INSTALLATION_REALS: [Setting<Design>; 3] = crate::settings::settings![
    r_eff: "r_eff", "m", Range::Within(R_EFF_RANGE.0, R_EFF_RANGE.1),
        "Effective friction radius of the disc, for T_b. The paper gives none: the default \
         {default} m assumes a typical passenger-car disc of 300 mm diameter";
    x_gap: "x_gap", "m", Range::Within(0.0, MAX_X_GAP),
        "Clearance: at rest the pads stand x_gap off the disc (the start state is then X_w = \
         -x_gap, theta_m = -x_gap/(a_3 a_4); unilateral contact)";
    v_max: "V_max", "V", Range::Within(V_MAX_RANGE.0, V_MAX_RANGE.1),
        "Supply limit: the motor sees V_m clamped to [-V_max, V_max] (the driver saturates; \
         default {default} V)";
];

/// A setting that is not a real number: its name, its meaning and which values it takes.
pub struct Choice {
    pub name: &'static str,
    pub description: &'static str,
    pub values: ChoiceValues,
}

/// The values of a [`Choice`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ChoiceValues {
    /// An integer from 1 to [`MAX_N_FACES`] (`Design::n_faces`).
    Faces,
    /// An item of [`ACTUATIONS`] (`Parameters::actuation`).
    Actuation,
    /// An item of [`CONTACTS`] (`Design::contact`).
    Contact,
    /// An item of [`CONTROLS`] (`Design::control`).
    Control,
    /// A boolean that selects [`Control::Force`] when true.
    ForceFlag,
}

/// The settings that are not real numbers.
pub const CHOICES: [Choice; 5] = [
    Choice {
        name: "n_faces",
        description: "Number of friction faces (pads) acting on the disc, for T_b",
        values: ChoiceValues::Faces,
    },
    Choice {
        name: "actuation",
        description: "Actuation angle beta: tangential (beta = 0) or optimised (beta = alpha)",
        values: ChoiceValues::Actuation,
    },
    Choice {
        name: "contact",
        description: "How the pads meet the disc: linear (the paper's equations for every \
                      X_w) or unilateral (no force while lifted, X_w < 0)",
        values: ChoiceValues::Contact,
    },
    Choice {
        name: "control",
        description: "How the motor is commanded: voltage (the input V_m) or force (the \
                      brake ECU's sampled controller tracks the input F_req)",
        values: ChoiceValues::Control,
    },
    Choice {
        name: "force_control",
        description: "true selects force-request mode, as control = force does: for \
                      importers that cannot set Enumerations (libcosim ignores them)",
        values: ChoiceValues::ForceFlag,
    },
];

/// A setting of the installation or the command: a real one or a choice.
#[derive(Clone, Copy)]
pub enum Installed {
    Real(&'static Setting<Design>),
    Choice(&'static Choice),
}

impl Installed {
    /// The setting's name.
    pub fn name(self) -> &'static str {
        match self {
            Installed::Real(s) => s.name,
            Installed::Choice(c) => c.name,
        }
    }
}

/// The settings that are neither a real parameter of the paper nor an ECU gain, in the FMUs'
/// order (after the paper's 15).
pub const INSTALLATION: [Installed; 8] = [
    Installed::Real(&INSTALLATION_REALS[0]),
    Installed::Choice(&CHOICES[0]),
    Installed::Choice(&CHOICES[1]),
    Installed::Choice(&CHOICES[2]),
    Installed::Real(&INSTALLATION_REALS[1]),
    Installed::Real(&INSTALLATION_REALS[2]),
    Installed::Choice(&CHOICES[3]),
    Installed::Choice(&CHOICES[4]),
];

/// A real setting of a design, wherever it lives: a paper parameter, an ECU gain or an
/// installation setting.
#[derive(Clone, Copy)]
enum RealSetting {
    Paper(&'static RealParameter),
    Gain(&'static Gain),
    Installation(&'static Setting<Design>),
}

impl RealSetting {
    fn find(name: &str) -> Option<RealSetting> {
        Parameters::real(name)
            .map(RealSetting::Paper)
            .or_else(|| GAINS.iter().find(|g| g.name == name).map(RealSetting::Gain))
            .or_else(|| {
                INSTALLATION_REALS
                    .iter()
                    .find(|s| s.name == name)
                    .map(RealSetting::Installation)
            })
    }

    fn get(self, d: &Design) -> f64 {
        match self {
            RealSetting::Paper(p) => (p.get)(&d.parameters),
            RealSetting::Gain(g) => (g.get)(&d.gains),
            RealSetting::Installation(s) => (s.get)(d),
        }
    }

    fn set(self, d: &mut Design, x: f64) {
        match self {
            RealSetting::Paper(p) => (p.set)(&mut d.parameters, x),
            RealSetting::Gain(g) => (g.set)(&mut d.gains, x),
            RealSetting::Installation(s) => (s.set)(d, x),
        }
    }
}

impl Design {
    /// Every setting's name, in the FMUs' order of their parameters.
    pub fn names() -> Vec<&'static str> {
        REAL_PARAMETERS
            .iter()
            .map(|p| p.name)
            .chain(INSTALLATION.map(Installed::name))
            .chain(GAINS.iter().map(|g| g.name))
            .collect()
    }

    /// Whether a setting can change the comparison of ROMs (F_c under V_m, and its frequency
    /// response): not r_eff and n_faces (they scale T_b) nor the ECU's gains (force-request
    /// mode).
    pub fn affects_comparison(name: &str) -> bool {
        !matches!(name, "r_eff" | "n_faces") && !GAINS.iter().any(|g| g.name == name)
    }

    /// Sets a real setting by name (a paper parameter, an ECU gain or an installation
    /// setting); false for a name that is none. The value is not checked here: see
    /// [`Design::validate`].
    pub fn set_real(&mut self, name: &str, x: f64) -> bool {
        RealSetting::find(name)
            .map(|real| real.set(self, x))
            .is_some()
    }

    /// The value of a real setting by name (`None` for a name that is none).
    pub fn real(&self, name: &str) -> Option<f64> {
        RealSetting::find(name).map(|real| real.get(self))
    }

    /// Whether a setting is a number (a real one, or n_faces): what a sweep can vary.
    pub fn is_numeric(name: &str) -> bool {
        name == "n_faces" || RealSetting::find(name).is_some()
    }

    /// The name of the contact law ("linear" or "unilateral").
    pub fn contact_name(&self) -> &'static str {
        item_name(&CONTACTS, self.contact)
    }

    /// Checks every setting for model `id`, as the FMUs do at instantiation; returns the
    /// warnings of a usable design or an error naming the offending value.
    pub fn validate(&self, id: ModelId) -> Result<Vec<Warning>, String> {
        let warnings = id.validate(&self.parameters).map_err(|e| e.to_string())?;
        // The paper's parameters passed id.validate; the installation's and the ECU's now.
        for s in &INSTALLATION_REALS {
            s.check((s.get)(self))?;
        }
        for g in &GAINS {
            g.check((g.get)(&self.gains))?;
        }
        if !(1..=MAX_N_FACES).contains(&self.n_faces) {
            return Err(format!(
                "parameter n_faces = {} is not allowed: it must be an integer from 1 to {MAX_N_FACES}",
                self.n_faces
            ));
        }
        let x_gap = self.x_gap;
        if x_gap > 0.0 && self.contact == ContactLaw::Linear {
            return Err(format!(
                "x_gap = {x_gap:?} m is not allowed with contact = linear: a clearance needs \
                 the unilateral contact law (contact = 2)"
            ));
        }
        Ok(warnings)
    }

    /// The rest state of model `id` x_gap off the disc, in its state order (see
    /// [`rest_state`]).
    pub fn rest_state(&self, id: ModelId) -> Vec<f64> {
        rest_state(&self.parameters, self.x_gap, id.states())
    }
}

/// The rest state x_gap off the disc for the states named `states`: X_w = -x_gap, theta_m =
/// -x_gap/(a_3 a_4), all else 0 (in ROMs 5, 6 theta_m alone).
pub fn rest_state(p: &Parameters, x_gap: f64, states: &[&str]) -> Vec<f64> {
    let c = p.coefficients();
    states
        .iter()
        .map(|&name| match name {
            "X_w" => -x_gap,
            "theta_m" => -x_gap / (c.a3 * c.a4),
            _ => 0.0,
        })
        .collect()
}
