//! The physical parameters of an electronic wedge brake and their validation.
//!
//! Names follow the paper (Che Hasan et al., 2023, section 2.1) and are the names used in
//! design files, on the `ewb` command line and in the FMUs.

use serde::{Deserialize, Serialize};
use std::fmt;

/// Direction in which the lead screw pushes the wedge (the paper's actuation angle beta).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Actuation {
    /// beta = 0: the screw acts parallel to the disc surface.
    Tangential,
    /// beta = alpha: the screw acts along the wedge surface (the paper's design).
    Optimised,
}

impl Actuation {
    /// The names accepted in design files and on the command line.
    pub const NAMES: [&'static str; 2] = ["tangential", "optimised"];

    pub const fn name(self) -> &'static str {
        match self {
            Actuation::Tangential => "tangential",
            Actuation::Optimised => "optimised",
        }
    }

    pub fn from_name(name: &str) -> Option<Self> {
        match name {
            "tangential" => Some(Actuation::Tangential),
            "optimised" => Some(Actuation::Optimised),
            _ => None,
        }
    }
}

/// The 15 physical parameters of the EWB (SI units, angles in rad) and its actuation type.
///
/// `Default` is the paper's design, as published by one of its co-authors in the MATLAB
/// script `scripts/parameters_chehasan.m` of the public repository
/// earasteh/ElectronicWedgeBrake (the paper itself does not print its parameters).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Parameters {
    /// Motor resistance R_m [ohm].
    #[serde(rename = "R_m")]
    pub r_m: f64,
    /// Motor inductance L_m [H].
    #[serde(rename = "L_m")]
    pub l_m: f64,
    /// Back-EMF constant K_e [V s/rad].
    #[serde(rename = "K_e")]
    pub k_e: f64,
    /// Torque constant K_t [N m/A].
    #[serde(rename = "K_t")]
    pub k_t: f64,
    /// Motor (and reflected) inertia J_m [kg m^2].
    #[serde(rename = "J_m")]
    pub j_m: f64,
    /// Motor viscous friction D_m [N m s/rad].
    #[serde(rename = "D_m")]
    pub d_m: f64,
    /// Reduction gear ratio N_a [1].
    #[serde(rename = "N_a")]
    pub n_a: f64,
    /// Lead-screw axial stiffness K_a [N/m].
    #[serde(rename = "K_a")]
    pub k_a: f64,
    /// Lead-screw axial damping D_a [N s/m].
    #[serde(rename = "D_a")]
    pub d_a: f64,
    /// Lead-screw lead L_a [m per revolution].
    #[serde(rename = "L_a")]
    pub l_a: f64,
    /// Lead-screw efficiency eta [1].
    pub eta: f64,
    /// Wedge mass M_w [kg].
    #[serde(rename = "M_w")]
    pub m_w: f64,
    /// Wedge angle alpha [rad].
    pub alpha: f64,
    /// Pad friction coefficient mu [1].
    pub mu: f64,
    /// Caliper stiffness K_cal [N/m].
    #[serde(rename = "K_cal")]
    pub k_cal: f64,
    /// Actuation type (sets beta).
    pub actuation: Actuation,
}

impl Default for Parameters {
    fn default() -> Self {
        Parameters {
            r_m: 0.4781,
            l_m: 0.0230,
            k_e: 0.0158,
            k_t: 0.0156,
            j_m: 7.094e-3,
            d_m: 1.9175e-5,
            n_a: 1.0 / 24.0,
            k_a: 750e6,
            d_a: 9.3279e-5,
            l_a: 3e-3,
            eta: 0.63,
            m_w: 0.3,
            alpha: 24.5 * std::f64::consts::PI / 180.0,
            mu: 0.35,
            k_cal: 44.8385e6,
            actuation: Actuation::Optimised,
        }
    }
}

pub use crate::settings::{Range, Setting};

/// One real parameter of the design.
pub type RealParameter = Setting<Parameters>;

/// The largest pad friction coefficient: brake pads run at 0.3 to 0.5; 2 is beyond any
/// (and keeps T_b = n mu r_eff F_c far from overflow).
pub const MAX_MU: f64 = 2.0;

/// The 15 real parameters, in the paper's order (section 2.1).
pub const REAL_PARAMETERS: [RealParameter; 15] = crate::settings::settings![
    r_m: "R_m", "Ohm", Range::Positive, "Motor resistance";
    l_m: "L_m", "H", Range::Positive, "Motor inductance";
    k_e: "K_e", "V.s/rad", Range::Positive, "Motor back-EMF constant";
    k_t: "K_t", "N.m/A", Range::Positive, "Motor torque constant";
    j_m: "J_m", "kg.m2", Range::Positive, "Motor (and reflected) inertia";
    d_m: "D_m", "N.m.s/rad", Range::NonNegative, "Motor viscous friction";
    n_a: "N_a", "1", Range::Positive, "Reduction gear ratio";
    k_a: "K_a", "N/m", Range::Positive, "Lead-screw axial stiffness";
    d_a: "D_a", "N.s/m", Range::NonNegative, "Lead-screw axial damping";
    l_a: "L_a", "m", Range::Positive, "Lead-screw lead (per revolution)";
    eta: "eta", "1", Range::Fraction, "Lead-screw efficiency";
    m_w: "M_w", "kg", Range::Positive, "Wedge mass";
    alpha: "alpha", "rad", Range::AcuteAngle, "Wedge angle";
    k_cal: "K_cal", "N/m", Range::Positive, "Caliper stiffness";
    mu: "mu", "1", Range::Within(0.0, MAX_MU), "Pad friction coefficient";
];

/// A parameter value the models cannot use.
#[derive(Clone, Debug, PartialEq)]
pub struct ParameterError {
    pub name: &'static str,
    pub value: f64,
    pub allowed: String,
}

impl fmt::Display for ParameterError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "parameter {} = {:?} is not allowed: it must be {}",
            self.name, self.value, self.allowed
        )
    }
}

impl std::error::Error for ParameterError {}

/// A design the models accept but that the user should know about.
#[derive(Clone, Debug, PartialEq)]
pub enum Warning {
    /// mu >= tan(alpha): the wedge locks itself and the linear model is unstable.
    SelfLocking { mu: f64, tan_alpha: f64 },
}

impl fmt::Display for Warning {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Warning::SelfLocking { mu, tan_alpha } => write!(
                f,
                "mu = {mu:?} >= tan(alpha) = {tan_alpha:?}: the wedge is self-locking and the \
                 linear model is unstable (the clamping force grows without bound)"
            ),
        }
    }
}

/// Whether the pads touch the disc. The paper's equations hold in contact (X_w >= 0); with
/// the wedge retracted past the disc (X_w < 0) the caliper exerts no force.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Pads {
    Contact,
    Lifted,
}

/// The paper's auxiliary terms a_1 ... a_4 (section 2.1) and the gains built from them.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Coefficients {
    /// a_1 = K_cal tan(alpha) (tan(alpha) - mu) [N/m]
    pub a1: f64,
    /// a_2 = M_w (tan^2(alpha) + 1) [kg]
    pub a2: f64,
    /// a_3 = L_a N_a / (2 pi) [m/rad]
    pub a3: f64,
    /// a_4 = cos(beta) [1]
    pub a4: f64,
    /// K_cal tan(alpha): clamping force per wedge displacement, eq. (7) [N/m]
    pub force_per_travel: f64,
    /// K_a + a_1 a_4^2: the wedge's total stiffness against the screw [N/m]
    pub wedge_stiffness: f64,
}

impl Parameters {
    /// Looks a real parameter up by name.
    pub fn real(name: &str) -> Option<&'static RealParameter> {
        REAL_PARAMETERS.iter().find(|p| p.name == name)
    }

    /// The actuation angle beta [rad].
    pub fn beta(&self) -> f64 {
        match self.actuation {
            Actuation::Tangential => 0.0,
            Actuation::Optimised => self.alpha,
        }
    }

    /// The coefficients with the pads on the disc (the paper's equations).
    pub fn coefficients(&self) -> Coefficients {
        self.coefficients_in(Pads::Contact)
    }

    /// The coefficients with the pads on the disc or lifted off it. Lifted, the caliper
    /// exerts no force: its net force on the wedge, a_1 X_w, and the clamping force
    /// K_cal tan(alpha) X_w of eq. (7) vanish, so a_1 = 0 and F_c = 0; the screw (K_a, D_a),
    /// the wedge mass and the motor stay.
    pub fn coefficients_in(&self, pads: Pads) -> Coefficients {
        let tan_a = libm::tan(self.alpha);
        let touching = match pads {
            Pads::Contact => 1.0,
            Pads::Lifted => 0.0,
        };
        let a1 = touching * self.k_cal * tan_a * (tan_a - self.mu);
        let a4 = libm::cos(self.beta());
        Coefficients {
            a1,
            a2: self.m_w * (tan_a * tan_a + 1.0),
            a3: self.l_a * self.n_a / (2.0 * std::f64::consts::PI),
            a4,
            force_per_travel: touching * self.k_cal * tan_a,
            wedge_stiffness: self.k_a + a1 * a4 * a4,
        }
    }

    /// Checks every parameter; returns the warnings of a usable design or the first error.
    pub fn validate(&self) -> Result<Vec<Warning>, ParameterError> {
        for p in &REAL_PARAMETERS {
            let value = (p.get)(self);
            if !p.range.contains(value) {
                return Err(ParameterError {
                    name: p.name,
                    value,
                    allowed: p.range.to_string(),
                });
            }
        }
        let c = self.coefficients();
        // The quasi-static wedge (eqs. 12, 20, 24) divides by K_a + a_1 a_4^2; it can only
        // vanish for a self-locking wedge (a_1 < 0). Reject it when it is not clearly
        // non-zero relative to K_a (all values are finite here).
        if c.wedge_stiffness.abs() <= 1e-9 * self.k_a {
            return Err(ParameterError {
                name: "mu",
                value: self.mu,
                allowed: format!(
                    "such that K_a + a_1 a_4^2 != 0 (it is {:e} N/m with K_a = {:e} N/m)",
                    c.wedge_stiffness, self.k_a
                ),
            });
        }
        let tan_alpha = libm::tan(self.alpha);
        let mut warnings = Vec::new();
        if self.mu >= tan_alpha {
            warnings.push(Warning::SelfLocking {
                mu: self.mu,
                tan_alpha,
            });
        }
        Ok(warnings)
    }

    /// Sets a parameter by name from text, as `--set NAME=VALUE` and design tools do.
    /// The value is not validated here; call [`Parameters::validate`].
    pub fn set_by_name(&mut self, name: &str, value: &str) -> Result<(), String> {
        if name == "actuation" {
            self.actuation = Actuation::from_name(value).ok_or_else(|| {
                format!(
                    "actuation = {value:?} is not allowed: it must be one of {}",
                    Actuation::NAMES.join(", ")
                )
            })?;
            return Ok(());
        }
        let p = Parameters::real(name).ok_or_else(|| {
            let names: Vec<_> = REAL_PARAMETERS.iter().map(|p| p.name).collect();
            format!(
                "unknown parameter {name:?}: the parameters are {} and actuation",
                names.join(", ")
            )
        })?;
        let v: f64 = value.trim().parse().map_err(|_| {
            format!(
                "{name} = {value:?} is not a number: it must be {} ({})",
                p.range, p.unit
            )
        })?;
        (p.set)(self, v);
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_bad_value_is_named() {
        for p in &REAL_PARAMETERS {
            let mut bad = vec![f64::NAN, f64::INFINITY, f64::NEG_INFINITY, -1.0];
            match p.range {
                Range::Positive => bad.push(0.0),
                Range::NonNegative => {}
                Range::Fraction => bad.extend([0.0, 1.0 + 1e-12]),
                Range::AcuteAngle => bad.extend([0.0, std::f64::consts::FRAC_PI_2, 2.0]),
                Range::Within(min, max) => bad.extend([min - 1e-12, max * (1.0 + 1e-12)]),
                Range::AtLeast(min) => bad.push(min * (1.0 - 1e-12)),
            }
            for v in bad {
                let mut params = Parameters::default();
                (p.set)(&mut params, v);
                let err = params.validate().unwrap_err();
                assert_eq!(err.name, p.name);
                assert!(err.value.is_nan() && v.is_nan() || err.value == v);
                let msg = err.to_string();
                assert!(msg.contains(p.name) && msg.contains("must be"), "{msg}");
            }
        }
    }

    #[test]
    fn boundary_values_are_allowed() {
        let p = Parameters {
            d_a: 0.0,
            d_m: 0.0,
            mu: 0.0,
            eta: 1.0,
            ..Default::default()
        };
        assert_eq!(p.validate(), Ok(vec![]));
    }

    #[test]
    fn paper_design_is_valid_without_warning() {
        assert_eq!(Parameters::default().validate(), Ok(vec![]));
    }

    #[test]
    fn self_locking_is_a_warning() {
        let mut p = Parameters::default();
        p.mu = libm::tan(p.alpha);
        let w = p.validate().unwrap();
        assert!(matches!(w[..], [Warning::SelfLocking { .. }]));
        p.mu = 0.6;
        assert!(matches!(
            p.validate().unwrap()[..],
            [Warning::SelfLocking { .. }]
        ));
        assert!(
            p.validate().unwrap()[0]
                .to_string()
                .contains("self-locking")
        );
    }

    #[test]
    fn vanishing_wedge_stiffness_is_an_error() {
        // A soft screw, so that the vanishing point lies within mu's range (<= 2).
        let mut p = Parameters {
            k_a: 1e6,
            ..Parameters::default()
        };
        // K_a + a_1 a_4^2 = 0  <=>  mu = tan(alpha) + K_a / (K_cal tan(alpha) cos^2(beta)).
        let t = libm::tan(p.alpha);
        p.mu = t + p.k_a / (p.k_cal * t * libm::cos(p.beta()).powi(2));
        let err = p.validate().unwrap_err();
        assert_eq!(err.name, "mu");
        assert!(err.allowed.contains("K_a + a_1 a_4^2"));
    }

    #[test]
    fn set_by_name() {
        let mut p = Parameters::default();
        p.set_by_name("mu", "0.4").unwrap();
        assert_eq!(p.mu, 0.4);
        assert!(p.set_by_name("mu", "x").unwrap_err().contains("mu"));
        assert!(p.set_by_name("nu", "1").unwrap_err().contains("nu"));
        assert!(p.set_by_name("actuation", "up").unwrap_err().contains("up"));
    }
}
