use super::{Model, ModelId, Neglected, StateSpace, output_matrix, unit};
use crate::brake::parameters::{Pads, Parameters};
use nalgebra::{DMatrix, DVector};

/// Case 4, motor inductance and axial damping neglected; x = [X_w, V_w, theta_m, omega_m].
///
/// The torque of eq. (11) in the inductance-free motor of eq. (9) gives eq. (22); the wedge
/// follows eq. (16):
/// ```text
/// domega/dt = K_a a_3/(J_m eta a_4) X_w - K_a a_3^2/(J_m eta) theta_m
///             - (D_m/J_m + K_t K_e/(J_m R_m)) omega_m + K_t/(J_m R_m) V_m         (22)
/// ```
/// Eq. (23) as printed writes tan(infinity) for tan(alpha) in C. Outputs: F_c by eq. (7);
/// I_m by eq. (8), fed through from V_m (D = 1/R_m).
///
/// # Pads lifted (X_w < 0)
/// a_1 = 0 and F_c = 0: the wedge row becomes -K_a/(a_2 a_4^2) X_w + K_a a_3/(a_2 a_4)
/// theta_m, the rest is unchanged; the motor angle has no restoring force.
pub struct Rom4;

impl Model for Rom4 {
    const ID: ModelId = ModelId::Rom4;
    const STATES: &'static [&'static str] = &["X_w", "V_w", "theta_m", "omega_m"];
    const NEGLECTS: &'static [Neglected] = &[Neglected::MotorInductance, Neglected::AxialDamping];
    const EQUATIONS: &'static [&'static str] = &[
        "F_m = K_a (a_3 theta_m - X_w/a_4)",
        "I_m = (V_m - K_e omega_m)/R_m",
        "der(X_w) = V_w",
        "der(V_w) = (F_m/a_4 - a_1 X_w)/a_2",
        "der(theta_m) = omega_m",
        "der(omega_m) = (K_t I_m - D_m omega_m - a_3 F_m/eta)/J_m",
        "F_c = K_cal tan(alpha) X_w",
    ];

    fn state_space_in(p: &Parameters, pads: Pads) -> StateSpace {
        let c = p.coefficients_in(pads);
        let (a2, a3, a4) = (c.a2, c.a3, c.a4);
        let ej = p.eta * p.j_m;
        #[rustfmt::skip]
        let a = DMatrix::from_row_slice(4, 4, &[
            0.0, 1.0, 0.0, 0.0,
            -c.wedge_stiffness / (a2 * a4 * a4), 0.0, p.k_a * a3 / (a2 * a4), 0.0,
            0.0, 0.0, 0.0, 1.0,
            p.k_a * a3 / (ej * a4), 0.0, -p.k_a * a3 * a3 / ej,
                -(p.d_m / p.j_m + p.k_t * p.k_e / (p.j_m * p.r_m)),
        ]);
        let b = DVector::from_row_slice(&[0.0, 0.0, 0.0, p.k_t / (p.j_m * p.r_m)]);
        let cm = output_matrix(
            4,
            &[
                (0, &[c.force_per_travel, 0.0, 0.0, 0.0]),
                (1, &unit(4, 0)),
                (2, &unit(4, 1)),
                (3, &unit(4, 2)),
                (4, &unit(4, 3)),
                (5, &[0.0, 0.0, 0.0, -p.k_e / p.r_m]),
            ],
        );
        let mut d = DVector::zeros(6);
        d[5] = 1.0 / p.r_m;
        StateSpace { a, b, c: cm, d }
    }
}
