use super::{Model, ModelId, Neglected, StateSpace, output_matrix, unit};
use crate::brake::parameters::{Pads, Parameters};
use nalgebra::{DMatrix, DVector};

/// Case 2, axial damping neglected (D_a = 0); x = [X_w, V_w, theta_m, omega_m, I_m].
///
/// The screw force and torque lose their damping terms, eqs. (10), (11); (10) in (6) gives
/// eq. (16) and (11) in (2) gives eq. (17):
/// ```text
/// F_m       = K_a a_3 theta_m - (K_a/a_4) X_w                                      (10)
/// dV_w/dt   = -(K_a + a_1 a_4^2)/(a_2 a_4^2) X_w + K_a a_3/(a_2 a_4) theta_m       (16)
/// domega/dt = K_a a_3/(eta J_m a_4) X_w - K_a a_3^2/(eta J_m) theta_m
///             - D_m/J_m omega_m + K_t/J_m I_m                                      (17)
/// ```
/// The current follows eq. (1). Eq. (18) as printed has six entries in the last row of A:
/// a typo. The order stays 5; D_a is ignored.
///
/// # Pads lifted (X_w < 0)
/// a_1 = 0 and F_c = 0: the wedge row becomes -K_a/(a_2 a_4^2) X_w + K_a a_3/(a_2 a_4)
/// theta_m, the rest is unchanged; the motor angle has no restoring force.
pub struct Rom2;

impl Model for Rom2 {
    const ID: ModelId = ModelId::Rom2;
    const STATES: &'static [&'static str] = &["X_w", "V_w", "theta_m", "omega_m", "I_m"];
    const NEGLECTS: &'static [Neglected] = &[Neglected::AxialDamping];
    const EQUATIONS: &'static [&'static str] = &[
        "F_m = K_a (a_3 theta_m - X_w/a_4)",
        "der(X_w) = V_w",
        "der(V_w) = (F_m/a_4 - a_1 X_w)/a_2",
        "der(theta_m) = omega_m",
        "der(omega_m) = (K_t I_m - D_m omega_m - a_3 F_m/eta)/J_m",
        "der(I_m) = (V_m - R_m I_m - K_e omega_m)/L_m",
        "F_c = K_cal tan(alpha) X_w",
    ];

    fn state_space_in(p: &Parameters, pads: Pads) -> StateSpace {
        let c = p.coefficients_in(pads);
        let (a2, a3, a4) = (c.a2, c.a3, c.a4);
        let ej = p.eta * p.j_m;
        #[rustfmt::skip]
        let a = DMatrix::from_row_slice(5, 5, &[
            0.0, 1.0, 0.0, 0.0, 0.0,
            -c.wedge_stiffness / (a2 * a4 * a4), 0.0, p.k_a * a3 / (a2 * a4), 0.0, 0.0,
            0.0, 0.0, 0.0, 1.0, 0.0,
            p.k_a * a3 / (ej * a4), 0.0, -p.k_a * a3 * a3 / ej, -p.d_m / p.j_m, p.k_t / p.j_m,
            0.0, 0.0, 0.0, -p.k_e / p.l_m, -p.r_m / p.l_m,
        ]);
        let b = DVector::from_row_slice(&[0.0, 0.0, 0.0, 0.0, 1.0 / p.l_m]);
        let cm = output_matrix(
            5,
            &[
                (0, &[c.force_per_travel, 0.0, 0.0, 0.0, 0.0]),
                (1, &unit(5, 0)),
                (2, &unit(5, 1)),
                (3, &unit(5, 2)),
                (4, &unit(5, 3)),
                (5, &unit(5, 4)),
            ],
        );
        StateSpace {
            a,
            b,
            c: cm,
            d: DVector::zeros(6),
        }
    }
}
