//! Model Exchange's side of the glue: the model of the pads' mode, the ECU's reading, the
//! event indicator and the mode switched in Event Mode, all from the continuous states the
//! importer sets (part of `brake_fmu`: an `impl BrakeFmu` block).

use super::*;

impl<M: Model> BrakeFmu<M> {
    /// Model Exchange: the model of the current mode.
    pub(super) fn me_model(&self) -> &StateSpace {
        &self.design.paper[usize::from(self.pads == Pads::Lifted)]
    }

    /// Model Exchange: what the ECU reads from the continuous states in `values`.
    pub(super) fn me_reading(&self, values: &Values) -> Reading {
        let ss = self.me_model();
        let (u, _) = self.drive(values);
        let output =
            |row: usize| self.times_states(ss.c.row(row).iter().copied(), values) + ss.d[row] * u;
        Reading {
            f_req: values.real(self.layout.f_req),
            f_c: output(ewb_models::brake::F_C),
            theta_m: output(ewb_models::brake::THETA_M),
            omega_m: output(ewb_models::brake::OMEGA_M),
        }
    }

    /// Model Exchange: X_w of the current mode (g theta_m in ROMs 5, 6, whose sign is
    /// theta_m's).
    pub(super) fn me_travel(&self, values: &Values) -> f64 {
        let ss = self.me_model();
        self.times_states(ss.c.row(TRAVEL).iter().copied(), values)
    }

    /// Model Exchange: the event indicator for the continuous states in `values`, -X_w -
    /// [`CONTACT_BAND`]: the pads lift where X_w falls below -CONTACT_BAND, so that a solver's
    /// rounding of a brake pressed onto the disc from rest (X_w some 1e-42 m below 0) changes
    /// no domain.
    pub(super) fn indicator(&self, values: &Values) -> f64 {
        match self.law {
            ContactLaw::Linear => -1.0,
            ContactLaw::Unilateral => -self.me_travel(values) - CONTACT_BAND,
        }
    }

    /// Model Exchange: the pads' mode for the continuous states in `values`.
    pub(super) fn update_pads(&mut self, values: &Values) {
        let travel = self.me_travel(values);
        // On the surface itself, the side the state is moving to.
        let moving = || {
            let ss = self.me_model();
            let (u, _) = self.drive(values);
            let dx: Vec<f64> = (0..ss.order())
                .map(|k| self.times_states(ss.a.row(k).iter().copied(), values) + ss.b[k] * u)
                .collect();
            ss.c.row(TRAVEL)
                .iter()
                .zip(&dx)
                .map(|(c, d)| c * d)
                .sum::<f64>()
        };
        self.pads = if travel < -CONTACT_BAND || (travel == -CONTACT_BAND && moving() < 0.0) {
            Pads::Lifted
        } else {
            Pads::Contact
        };
    }
}
