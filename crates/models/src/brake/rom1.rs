use super::{Model, ModelId, Neglected, StateSpace, output_matrix, unit};
use crate::brake::parameters::{Pads, Parameters};
use nalgebra::{DMatrix, DVector};

/// Case 1, motor inductance neglected (L_m = 0); x = [X_w, V_w, theta_m, omega_m].
///
/// With L_m = 0, eq. (1) becomes eq. (8) and eq. (2) becomes eq. (9); the screw torque of
/// eq. (5) in eq. (9) gives eq. (13):
/// ```text
/// I_m       = (V_m - K_e omega_m)/R_m                                              (8)
/// domega/dt = K_a a_3/(eta J_m a_4) X_w + D_a a_3/(eta J_m a_4) V_w
///             - K_a a_3^2/(eta J_m) theta_m
///             - (D_m/J_m + K_t K_e/(J_m R_m) + D_a a_3^2/(eta J_m)) omega_m
///             + K_t/(J_m R_m) V_m                                                 (13)
/// ```
/// The wedge follows eq. (14) as in the benchmark. Eq. (15) as printed lists the fourth row
/// of A as a fifth column of B: a typo. Outputs: F_c by eq. (7); I_m by eq. (8), so I_m
/// feeds through from V_m (D = 1/R_m).
///
/// # Pads lifted (X_w < 0)
/// a_1 = 0 and F_c = 0: the wedge row becomes
/// dV_w/dt = (-K_a X_w - D_a V_w)/(a_2 a_4^2) + (K_a theta_m + D_a omega_m) a_3/(a_2 a_4),
/// the rest is unchanged; the motor angle has no restoring force.
pub struct Rom1;

impl Model for Rom1 {
    const ID: ModelId = ModelId::Rom1;
    const STATES: &'static [&'static str] = &["X_w", "V_w", "theta_m", "omega_m"];
    const NEGLECTS: &'static [Neglected] = &[Neglected::MotorInductance];
    const EQUATIONS: &'static [&'static str] = &[
        "F_m = K_a (a_3 theta_m - X_w/a_4) + D_a (a_3 omega_m - V_w/a_4)",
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
            -c.wedge_stiffness / (a2 * a4 * a4), -p.d_a / (a2 * a4 * a4),
                p.k_a * a3 / (a2 * a4), p.d_a * a3 / (a2 * a4),
            0.0, 0.0, 0.0, 1.0,
            p.k_a * a3 / (ej * a4), p.d_a * a3 / (ej * a4), -p.k_a * a3 * a3 / ej,
                -(p.d_m / p.j_m + p.k_t * p.k_e / (p.j_m * p.r_m) + p.d_a * a3 * a3 / ej),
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
