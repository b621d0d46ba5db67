//! What every instance of one design shares (issue 33): the stepper at rest, with both contact
//! modes' matrices, modal forms and ladders, and the paper's matrices for Model Exchange. An
//! instance copies the stepper's fixed-size parts and keeps a handle; the first instance of a
//! design makes it, the last one releases it.

use super::*;
use ewb_models::brake::parameters::Actuation;
use ewb_models::hybrid::HybridError;
use ewb_models::shared::{Registry, Shared};

/// The immutable part of an instance of one design.
pub(super) struct DesignData {
    /// At rest with the pads touching, its modes' ladders shared, no step size made: each
    /// instance steps a copy.
    pub(super) stepper: HybridStepper,
    /// Model Exchange: the model in its own coordinates with the pads in contact and lifted.
    pub(super) paper: [StateSpace; 2],
}

/// The model, the bits of every parameter that shapes its matrices, the contact law and the
/// supply limit: two instances share a design only if all are equal.
type DesignKey = (&'static str, Vec<u64>);

static DESIGNS: Registry<DesignKey, DesignData> = Registry::new();

pub(super) type SharedDesign = Shared<DesignKey, DesignData>;

/// The design of model M with parameters `p`, under `law` and the supply limit `v_max`: the
/// one in use, or made now.
pub(super) fn shared_design<M: Model>(
    p: &Parameters,
    law: ContactLaw,
    v_max: f64,
) -> Result<SharedDesign, HybridError> {
    let bits = REAL_PARAMETERS
        .iter()
        .map(|rp| (rp.get)(p).to_bits())
        .chain([
            u64::from(p.actuation == Actuation::Optimised),
            u64::from(law == ContactLaw::Unilateral),
            v_max.to_bits(),
        ])
        .collect();
    DESIGNS.share((M::ID.name(), bits), || {
        let mut stepper = HybridStepper::new(M::ID, p, law, v_max)?;
        // Every instance of this design shares its ladders: no step after the first
        // discretises, whatever its size.
        stepper.share_ladders();
        Ok(DesignData {
            stepper,
            paper: [
                M::state_space_in(p, Pads::Contact),
                M::state_space_in(p, Pads::Lifted),
            ],
        })
    })
}

/// How many designs have an instance (for tests of the sharing).
pub fn designs_in_use() -> usize {
    DESIGNS.in_use()
}
