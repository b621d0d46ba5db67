use super::{Model, ModelId, Neglected, StateSpace, output_matrix, unit};
use crate::brake::parameters::{Pads, Parameters};
use nalgebra::{DMatrix, DVector};

/// The 5th-order benchmark model, eqs. (1)-(7); x = [X_w, V_w, theta_m, omega_m, I_m].
///
/// With the screw force of eq. (3) and the screw torque T_screw = a_3 F_m / eta (eqs. 4, 5):
/// ```text
/// F_m        = K_a (a_3 theta_m - X_w/a_4) + D_a (a_3 omega_m - V_w/a_4)          (3)
/// dX_w/dt    = V_w
/// dV_w/dt    = -(a_1/a_2) X_w + F_m/(a_2 a_4)                                      (6)
///            = -(K_a + a_1 a_4^2)/(a_2 a_4^2) X_w - D_a/(a_2 a_4^2) V_w
///              + K_a a_3/(a_2 a_4) theta_m + D_a a_3/(a_2 a_4) omega_m            (14)
/// dtheta/dt  = omega_m
/// domega/dt  = -D_m/J_m omega_m + K_t/J_m I_m - T_screw/J_m                        (2)
///            = K_a a_3/(eta J_m a_4) X_w + D_a a_3/(eta J_m a_4) V_w
///              - K_a a_3^2/(eta J_m) theta_m - (D_m/J_m + D_a a_3^2/(eta J_m)) omega_m
///              + K_t/J_m I_m
/// dI_m/dt    = -K_e/L_m omega_m - R_m/L_m I_m + V_m/L_m                            (1)
/// F_c        = K_cal tan(alpha) X_w                                                (7)
/// ```
/// Eq. (14) prints a_4 a_2^2 for a_2 a_4^2 in its first denominator: a typo. Every output
/// but F_c is a state.
///
/// # Pads lifted (X_w < 0)
/// The caliper exerts no force: a_1 = 0 and F_c = 0 (see `Parameters::coefficients_in`), so
/// the wedge is held by the screw alone:
/// ```text
/// dV_w/dt    = -K_a/(a_2 a_4^2) X_w - D_a/(a_2 a_4^2) V_w
///              + K_a a_3/(a_2 a_4) theta_m + D_a a_3/(a_2 a_4) omega_m
/// F_c        = 0
/// ```
/// and the other rows are unchanged. Nothing restores the motor angle: A is singular (the
/// motor and wedge turn and slide together freely), so a held negative V_m retracts the
/// wedge without bound (the model has no retraction stop).
pub struct Benchmark;

impl Model for Benchmark {
    const ID: ModelId = ModelId::Benchmark;
    const STATES: &'static [&'static str] = &["X_w", "V_w", "theta_m", "omega_m", "I_m"];
    const NEGLECTS: &'static [Neglected] = &[];
    const EQUATIONS: &'static [&'static str] = &[
        "F_m = K_a (a_3 theta_m - X_w/a_4) + D_a (a_3 omega_m - V_w/a_4)",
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
            -c.wedge_stiffness / (a2 * a4 * a4), -p.d_a / (a2 * a4 * a4),
                p.k_a * a3 / (a2 * a4), p.d_a * a3 / (a2 * a4), 0.0,
            0.0, 0.0, 0.0, 1.0, 0.0,
            p.k_a * a3 / (ej * a4), p.d_a * a3 / (ej * a4), -p.k_a * a3 * a3 / ej,
                -(p.d_m / p.j_m + p.d_a * a3 * a3 / ej), p.k_t / p.j_m,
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
