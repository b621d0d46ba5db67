//! A brake's exact state as numbers, for the serialised FMU states, and back.

use super::*;

/// How many numbers the ECU's state takes in a saved state.
const ECU_SAVED: usize = 4;

impl<M: Model> BrakeFmu<M> {
    /// The mode (contact 0, lifted 1) for Model Exchange, the ECU's state (four zeros in
    /// voltage mode), then the stepper's exact state and mode.
    pub(super) fn saved(&self) -> Vec<f64> {
        let mut saved = vec![f64::from(u8::from(self.pads == Pads::Lifted))];
        saved.extend(self.ecu.as_ref().map_or([0.0; ECU_SAVED], Ecu::save));
        saved.extend(self.stepper.save());
        saved
    }

    /// The freshly built model put into a state from [`BrakeFmu::saved`], for an
    /// instance of `interface` at `time` (as `Model::restore`).
    pub(super) fn restored(
        mut self,
        saved: &[f64],
        interface: Interface,
        time: f64,
    ) -> ModelResult<Self> {
        let model = &mut self;
        let (&code, rest) = saved
            .split_first()
            .ok_or("a saved state holds at least its mode")?;
        model.pads = if code == 0.0 {
            Pads::Contact
        } else if code == 1.0 && model.law == ContactLaw::Unilateral {
            Pads::Lifted
        } else {
            return Err(format!(
                "the saved Model Exchange mode {code:?} is neither 0 (pads in contact) nor, under \
                 the unilateral law, 1 (lifted)"
            )
            .into());
        };
        if rest.len() < ECU_SAVED {
            return Err("a saved state holds the controller's state after its mode".into());
        }
        let (ecu, rest) = rest.split_at(ECU_SAVED);
        match &mut model.ecu {
            // Co-Simulation runs every instant before the step's end; a Model Exchange
            // integrator may have passed instants it has not handled yet.
            Some(saved) => saved.restore(ecu, time, interface == Interface::CoSimulation)?,
            None if ecu.iter().any(|&x| x != 0.0) => {
                return Err(format!(
                    "the saved controller state {ecu:?} is not allowed in voltage mode \
                     (control = voltage has no controller: it must be zeros)"
                )
                .into());
            }
            None => {}
        }
        model.stepper.restore(rest)?;
        Ok(self)
    }
}
