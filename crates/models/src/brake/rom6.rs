use super::{Model, ModelId, Neglected, StateSpace, output_matrix, unit};
use crate::brake::parameters::{Pads, Parameters};
use nalgebra::{DMatrix, DVector};

/// Case 6, motor inductance, axial damping and wedge mass neglected; x = [theta_m, omega_m].
///
/// The quasi-static wedge of eq. (24) in the inductance-free motor of eq. (22) gives
/// eq. (28):
/// ```text
/// X_w       = g theta_m,  g = K_a a_3 a_4/(K_a + a_1 a_4^2)                        (24)
/// domega/dt = -K_a a_3^2/(eta J_m) a_1 a_4^2/(K_a + a_1 a_4^2) theta_m
///             - (D_m/J_m + K_t K_e/(J_m R_m)) omega_m + K_t/(J_m R_m) V_m         (28)
/// ```
/// The theta_m coefficient equals a_1 a_3 a_4 g/(eta J_m); eq. (28) prints K_theta for K_e.
/// Outputs: F_c by eq. (26); X_w = g theta_m; V_w = g omega_m; I_m by eq. (8), fed through.
///
/// # Pads lifted (theta_m < 0, i.e. X_w < 0)
/// a_1 = 0 and F_c = 0: g = a_3 a_4 and the theta_m term of domega/dt vanishes, so the motor
/// turns freely against its own damping. The switching surface is theta_m = 0; there the
/// output V_w = g omega_m jumps by the change of g (about 0.2 % for the paper design).
pub struct Rom6;

impl Model for Rom6 {
    const ID: ModelId = ModelId::Rom6;
    const STATES: &'static [&'static str] = &["theta_m", "omega_m"];
    const NEGLECTS: &'static [Neglected] = &[
        Neglected::MotorInductance,
        Neglected::AxialDamping,
        Neglected::WedgeMass,
    ];
    const EQUATIONS: &'static [&'static str] = &[
        "g = K_a a_3 a_4/(K_a + a_1 a_4^2)",
        "X_w = g theta_m",
        "V_w = g omega_m",
        "I_m = (V_m - K_e omega_m)/R_m",
        "der(theta_m) = omega_m",
        "der(omega_m) = (K_t I_m - D_m omega_m - a_1 a_3 a_4 g theta_m/eta)/J_m",
        "F_c = K_cal tan(alpha) g theta_m",
    ];

    fn state_space_in(p: &Parameters, pads: Pads) -> StateSpace {
        let c = p.coefficients_in(pads);
        let g = p.k_a * c.a3 * c.a4 / c.wedge_stiffness;
        #[rustfmt::skip]
        let a = DMatrix::from_row_slice(2, 2, &[
            0.0, 1.0,
            -c.a1 * c.a3 * c.a4 * g / (p.eta * p.j_m),
                -(p.d_m / p.j_m + p.k_t * p.k_e / (p.j_m * p.r_m)),
        ]);
        let b = DVector::from_row_slice(&[0.0, p.k_t / (p.j_m * p.r_m)]);
        let cm = output_matrix(
            2,
            &[
                (0, &[c.force_per_travel * g, 0.0]),
                (1, &[g, 0.0]),
                (2, &[0.0, g]),
                (3, &unit(2, 0)),
                (4, &unit(2, 1)),
                (5, &[0.0, -p.k_e / p.r_m]),
            ],
        );
        let mut d = DVector::zeros(6);
        d[5] = 1.0 / p.r_m;
        StateSpace { a, b, c: cm, d }
    }
}
