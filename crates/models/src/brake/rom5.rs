use super::{Model, ModelId, Neglected, StateSpace, output_matrix, unit};
use crate::brake::parameters::{Pads, Parameters};
use nalgebra::{DMatrix, DVector};

/// Case 5, axial damping and wedge mass neglected; x = [theta_m, omega_m, I_m].
///
/// The undamped screw force of eq. (10) balances the massless wedge of eq. (12),
/// a_1 a_4 X_w = K_a a_3 theta_m - (K_a/a_4) X_w, so that
/// ```text
/// X_w       = g theta_m,  g = K_a a_3 a_4/(K_a + a_1 a_4^2)                        (24)
/// T_screw   = a_3 a_1 a_4 g theta_m / eta                                    (4, 12, 24)
/// domega/dt = -a_1 a_3 a_4 g/(eta J_m) theta_m - D_m/J_m omega_m + K_t/J_m I_m     (25)
/// F_c       = K_cal tan(alpha) g theta_m                                          (26)
/// ```
/// Eq. (25) writes the theta_m coefficient as K_a^2 a_3^2/(eta J_m (K_a + a_1 a_4^2))
/// minus K_a a_3^2/(eta J_m), which is the same. The current follows eq. (1). Outputs:
/// X_w = g theta_m and V_w = g omega_m.
///
/// # Pads lifted (theta_m < 0, i.e. X_w < 0)
/// a_1 = 0 and F_c = 0: the wedge follows the screw rigidly, g = a_3 a_4, and the theta_m
/// term of eq. (25) vanishes, so the motor turns freely against its own damping. Since g > 0
/// in both modes, X_w = g theta_m changes sign with theta_m: the switching surface is
/// theta_m = 0. There X_w = 0 in both modes, but the output V_w = g omega_m jumps by the
/// change of g, a factor K_a/(K_a + a_1 a_4^2) (about 0.2 % for the paper design).
pub struct Rom5;

impl Model for Rom5 {
    const ID: ModelId = ModelId::Rom5;
    const STATES: &'static [&'static str] = &["theta_m", "omega_m", "I_m"];
    const NEGLECTS: &'static [Neglected] = &[Neglected::AxialDamping, Neglected::WedgeMass];
    const EQUATIONS: &'static [&'static str] = &[
        "g = K_a a_3 a_4/(K_a + a_1 a_4^2)",
        "X_w = g theta_m",
        "V_w = g omega_m",
        "der(theta_m) = omega_m",
        "der(omega_m) = (K_t I_m - D_m omega_m - a_1 a_3 a_4 g theta_m/eta)/J_m",
        "der(I_m) = (V_m - R_m I_m - K_e omega_m)/L_m",
        "F_c = K_cal tan(alpha) g theta_m",
    ];

    fn state_space_in(p: &Parameters, pads: Pads) -> StateSpace {
        let c = p.coefficients_in(pads);
        let g = p.k_a * c.a3 * c.a4 / c.wedge_stiffness;
        #[rustfmt::skip]
        let a = DMatrix::from_row_slice(3, 3, &[
            0.0, 1.0, 0.0,
            -c.a1 * c.a3 * c.a4 * g / (p.eta * p.j_m), -p.d_m / p.j_m, p.k_t / p.j_m,
            0.0, -p.k_e / p.l_m, -p.r_m / p.l_m,
        ]);
        let b = DVector::from_row_slice(&[0.0, 0.0, 1.0 / p.l_m]);
        let cm = output_matrix(
            3,
            &[
                (0, &[c.force_per_travel * g, 0.0, 0.0]),
                (1, &[g, 0.0, 0.0]),
                (2, &[0.0, g, 0.0]),
                (3, &unit(3, 0)),
                (4, &unit(3, 1)),
                (5, &unit(3, 2)),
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
