use super::{Model, ModelId, Neglected, Realization, StateSpace, output_matrix, unit};
use crate::brake::parameters::{Pads, ParameterError, Parameters, Warning};
use nalgebra::{DMatrix, DVector};

/// Case 3, wedge mass neglected (M_w = 0); x = [X_w, theta_m, omega_m, I_m].
///
/// With M_w = 0 the wedge is in equilibrium, eq. (12). Equating it with the screw force of
/// eq. (3) and solving for V_w = dX_w/dt gives eq. (20); the screw torque
/// T_screw = a_3 a_1 a_4 X_w / eta (eqs. 4, 12) in eq. (2) gives eq. (19):
/// ```text
/// F_m       = a_1 a_4 X_w                                                          (12)
/// dX_w/dt   = -(K_a + a_1 a_4^2)/D_a X_w + K_a a_3 a_4/D_a theta_m + a_3 a_4 omega_m (20)
/// domega/dt = -a_1 a_3 a_4/(eta J_m) X_w - D_m/J_m omega_m + K_t/J_m I_m           (19)
/// ```
/// The current follows eq. (1); eq. (21) as printed has five entries in A's last row.
/// Outputs: F_c by eq. (7); V_w = dX_w/dt by eq. (20) (no feed-through). The model divides
/// by D_a, which must be positive; its fast eigenvalue -lambda = -(K_a + a_1 a_4^2)/D_a is
/// about -8e12 rad/s for the paper design (see `discretize` for why that needs care).
///
/// # Stepping coordinates
/// In the paper's state, V_w = -lambda (X_w - X_q) with the quasi-static travel
/// X_q = q_1 theta_m + q_2 omega_m (q_1 = K_a a_3 a_4 / (K_a + a_1 a_4^2),
/// q_2 = D_a a_3 a_4 / (K_a + a_1 a_4^2)): a difference of two nearly equal numbers times
/// 8e12, which leaves about 3 correct digits of V_w in double precision. ROM 3 is therefore
/// stepped in z = [e, theta_m, omega_m, I_m] with the lag e = X_w - X_q, so that
/// V_w = -lambda e and X_w = e + X_q are computed without cancellation. With
/// k = a_1 a_3 a_4 / (eta J_m), eqs. (19) and (20) become
/// ```text
/// de/dt     = (-lambda + q_2 k) e + q_1 q_2 k theta_m + (q_2 (q_2 k + D_m/J_m) - q_1) omega_m
///             - q_2 K_t/J_m I_m
/// domega/dt = -k (e + q_1 theta_m + q_2 omega_m) - D_m/J_m omega_m + K_t/J_m I_m
/// ```
///
/// # Pads lifted (X_w < 0)
/// a_1 = 0 and F_c = 0: the massless wedge follows the damped screw alone,
/// dX_w/dt = -K_a/D_a X_w + K_a a_3 a_4/D_a theta_m + a_3 a_4 omega_m, and the screw torque
/// vanishes (k = 0 in the stepping coordinates, lambda = K_a/D_a, q_1 = a_3 a_4,
/// q_2 = D_a a_3 a_4/K_a). The motor then turns freely against its own damping.
pub struct Rom3;

impl Model for Rom3 {
    const ID: ModelId = ModelId::Rom3;
    const STATES: &'static [&'static str] = &["X_w", "theta_m", "omega_m", "I_m"];
    const NEGLECTS: &'static [Neglected] = &[Neglected::WedgeMass];
    const EQUATIONS: &'static [&'static str] = &[
        "der(X_w) = (K_a a_3 a_4 theta_m - (K_a + a_1 a_4^2) X_w)/D_a + a_3 a_4 omega_m",
        "V_w = der(X_w)",
        "der(theta_m) = omega_m",
        "der(omega_m) = (K_t I_m - D_m omega_m - a_1 a_3 a_4 X_w/eta)/J_m",
        "der(I_m) = (V_m - R_m I_m - K_e omega_m)/L_m",
        "F_c = K_cal tan(alpha) X_w",
    ];

    fn state_space_in(p: &Parameters, pads: Pads) -> StateSpace {
        let c = p.coefficients_in(pads);
        let (a1, a3, a4) = (c.a1, c.a3, c.a4);
        let ej = p.eta * p.j_m;
        let wedge_row = [
            -c.wedge_stiffness / p.d_a,
            p.k_a * a3 * a4 / p.d_a,
            a3 * a4,
            0.0,
        ];
        #[rustfmt::skip]
        let a = DMatrix::from_row_slice(4, 4, &[
            wedge_row[0], wedge_row[1], wedge_row[2], wedge_row[3],
            0.0, 0.0, 1.0, 0.0,
            -a1 * a3 * a4 / ej, 0.0, -p.d_m / p.j_m, p.k_t / p.j_m,
            0.0, 0.0, -p.k_e / p.l_m, -p.r_m / p.l_m,
        ]);
        let b = DVector::from_row_slice(&[0.0, 0.0, 0.0, 1.0 / p.l_m]);
        let cm = output_matrix(
            4,
            &[
                (0, &[c.force_per_travel, 0.0, 0.0, 0.0]),
                (1, &unit(4, 0)),
                (2, &wedge_row),
                (3, &unit(4, 1)),
                (4, &unit(4, 2)),
                (5, &unit(4, 3)),
            ],
        );
        StateSpace {
            a,
            b,
            c: cm,
            d: DVector::zeros(6),
        }
    }

    fn realization_in(p: &Parameters, pads: Pads) -> Realization {
        let c = p.coefficients_in(pads);
        let lambda = c.wedge_stiffness / p.d_a;
        let q1 = p.k_a * c.a3 * c.a4 / c.wedge_stiffness;
        let q2 = p.d_a * c.a3 * c.a4 / c.wedge_stiffness;
        let k = c.a1 * c.a3 * c.a4 / (p.eta * p.j_m);
        let (dm, kt) = (p.d_m / p.j_m, p.k_t / p.j_m);
        #[rustfmt::skip]
        let a = DMatrix::from_row_slice(4, 4, &[
            -lambda + q2 * k, q1 * q2 * k, q2 * (q2 * k + dm) - q1, -q2 * kt,
            0.0, 0.0, 1.0, 0.0,
            -k, -k * q1, -(k * q2 + dm), kt,
            0.0, 0.0, -p.k_e / p.l_m, -p.r_m / p.l_m,
        ]);
        let b = DVector::from_row_slice(&[0.0, 0.0, 0.0, 1.0 / p.l_m]);
        let f = c.force_per_travel;
        let cm = output_matrix(
            4,
            &[
                (0, &[f, f * q1, f * q2, 0.0]),
                (1, &[1.0, q1, q2, 0.0]),
                (2, &[-lambda, 0.0, 0.0, 0.0]),
                (3, &unit(4, 1)),
                (4, &unit(4, 2)),
                (5, &unit(4, 3)),
            ],
        );
        #[rustfmt::skip]
        let to_state = DMatrix::from_row_slice(4, 4, &[
            1.0, q1, q2, 0.0,
            0.0, 1.0, 0.0, 0.0,
            0.0, 0.0, 1.0, 0.0,
            0.0, 0.0, 0.0, 1.0,
        ]);
        Realization {
            ss: StateSpace {
                a,
                b,
                c: cm,
                d: DVector::zeros(6),
            },
            to_state: Some(to_state),
        }
    }

    fn validate(p: &Parameters) -> Result<Vec<Warning>, ParameterError> {
        let warnings = p.validate()?;
        // p.validate() has checked that D_a is finite and >= 0.
        if p.d_a <= 0.0 {
            return Err(ParameterError {
                name: "D_a",
                value: p.d_a,
                allowed: "> 0 for EwbRom3, whose quasi-static wedge divides by D_a (eq. 20)".into(),
            });
        }
        super::finite_matrices(&Self::realization(p), p)?;
        Ok(warnings)
    }
}
