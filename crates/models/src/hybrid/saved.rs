//! A hybrid stepper's exact state as numbers, for saved FMU states, and back (part of
//! `hybrid`: an `impl HybridStepper` block): the mode, the state, and the step sizes the
//! bits of later steps depend on.

use super::*;

impl HybridStepper {
    /// The exact state and mode: the mode (0 contact, 1 lifted) and the stepper's state;
    /// then what the bits of later steps depend on besides: the size both modes were
    /// prepared for (0: none yet) and each mode's discretised sizes (their count, then the
    /// sizes, contact first).
    pub fn save(&self) -> Vec<f64> {
        let mut saved = vec![match self.pads {
            Pads::Contact => 0.0,
            Pads::Lifted => 1.0,
        }];
        saved.extend(self.stepper().save());
        saved.push(if self.prepared.is_nan() {
            0.0
        } else {
            self.prepared
        });
        for mode in [&self.contact, &self.lifted] {
            let sizes = mode.stepper.cached_sizes();
            saved.push(sizes.len() as f64);
            saved.extend(sizes);
        }
        saved
    }

    /// Restores a state from `save`: refuses an unknown mode and a mode the state does not
    /// belong to (lifted with X_w >= 0, in contact with X_w < 0, lifted under the linear law),
    /// and step sizes that are not finite and > 0, or more than a stepper keeps. The sizes
    /// are discretised again.
    pub fn restore(&mut self, saved: &[f64]) -> Result<(), String> {
        let (&code, rest) = saved
            .split_first()
            .ok_or("a saved state holds at least its mode")?;
        let pads = if code == 0.0 {
            Pads::Contact
        } else if code == 1.0 {
            Pads::Lifted
        } else {
            return Err(format!(
                "the saved mode {code:?} is neither 0 (pads in contact) nor 1 (lifted)"
            ));
        };
        let state_len = 2 * self.contact.stepper.model().order();
        let (state, sizes) = rest.split_at(state_len.min(rest.len()));
        let mut trial = self.clone();
        trial.pads = pads;
        trial.active_mut().stepper.restore(state)?;
        let travel = trial.stepper().output(TRAVEL, 0.0);
        if trial.pads_for(travel) != pads {
            return Err(format!(
                "the saved mode ({}) does not fit the saved state (X_w = {travel:e}): the pads \
                 are lifted exactly when X_w < 0, and never under the linear contact law",
                if pads == Pads::Lifted {
                    "lifted"
                } else {
                    "in contact"
                }
            ));
        }
        trial.restore_sizes(sizes)?;
        *self = trial;
        Ok(())
    }

    /// The step-size part of a saved state (see [`Self::save`]).
    fn restore_sizes(&mut self, saved: &[f64]) -> Result<(), String> {
        let size = |what: &str, h: f64| -> Result<f64, String> {
            if h.is_finite() && h > 0.0 {
                Ok(h)
            } else {
                Err(format!(
                    "the saved {what} {h:?} s is not allowed: it must be finite and > 0"
                ))
            }
        };
        let (&prepared, mut rest) = saved
            .split_first()
            .ok_or("a saved state holds its step sizes after its state")?;
        self.prepared = if prepared == 0.0 {
            f64::NAN
        } else {
            size("prepared step size", prepared)?
        };
        for pads in [Pads::Contact, Pads::Lifted] {
            let (&count, after) = rest
                .split_first()
                .ok_or("a saved state holds the count of each mode's step sizes")?;
            let most = Stepper::CACHED_SIZES;
            if !(count >= 0.0 && count <= most as f64 && count.fract() == 0.0) {
                return Err(format!(
                    "the saved count of step sizes {count:?} is not allowed: it must be a whole \
                     number from 0 to {most}"
                ));
            }
            let (sizes, after) = after.split_at((count as usize).min(after.len()));
            if sizes.len() < count as usize {
                return Err(format!(
                    "the saved state ends within its {count} step sizes"
                ));
            }
            for &h in sizes {
                size("step size", h)?;
            }
            let mode = match pads {
                Pads::Contact => &mut self.contact,
                Pads::Lifted => &mut self.lifted,
            };
            mode.stepper
                .prepare_sizes(sizes)
                .map_err(|e| format!("a saved step size cannot be prepared: {e}"))?;
            rest = after;
        }
        if !rest.is_empty() {
            return Err(format!(
                "the saved state has {} numbers after its step sizes: it must end there",
                rest.len()
            ));
        }
        Ok(())
    }
}
