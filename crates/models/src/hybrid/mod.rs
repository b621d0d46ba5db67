//! Exact stepping of a brake whose pads can lift off the disc, with a supply limit.
//!
//! The paper's equations hold while the pads touch the disc (X_w >= 0). Lifted (X_w < 0)
//! the caliper exerts no force: the same model with a_1 = 0 and F_c = 0
//! ([`Parameters::coefficients_in`]). The vector field is continuous at X_w = 0, so the
//! state is continuous at a switch; the mode is a function of the state: lifted exactly when
//! X_w < 0 (at rest at X_w = 0 the pads touch).
//!
//! A step is cut where the held or ramped input meets the supply limit and where the pads
//! touch or leave the disc. Within each piece the step is the exact ZOH/FOH solution of one
//! mode. A piece that the modal bound ([`Modal::reach_with`]) proves free of crossings (most of
//! them) costs one bound; the others are scanned on the modal form, at least 8 points per
//! period of the fastest oscillation and at least 16 per piece, and each crossing found is
//! placed on the exact solution: the stepper steps exactly to it, corrects it by Newton's
//! method on the exact X_w and its rate, and continues in the other mode from there. Those
//! part-steps are sums of the exact steps of 2^k s (the binary digits of the time) that
//! each mode's model shares between all its steppers ([`Stepper::step_part`],
//! [`HybridStepper::share_ladders`]), so that no step after the first allocates. A dip
//! through zero and back within less than 1/64 of the fastest period can be missed: such a
//! dip moves F_c by less than 1e-12 of its peak on the designs tested.

use crate::brake::parameters::{Pads, Parameters};
use crate::brake::{ModelId, StateSpace};
use crate::numerics::discretize::DiscretizeError;
use crate::numerics::modal::{Modal, PROPAGATOR_TOLERANCE, Propagator};
use crate::numerics::stepper::{DdState, Stepper, ladder};
use crate::shared::{Registry, Shared};
use std::fmt;

/// The output that decides contact: X_w (in ROMs 5 and 6 X_w = g theta_m with g > 0 in both
/// modes, so the surface is theta_m = 0).
const TRAVEL: usize = 1;

/// At most this many contact events (switches, and crossings the exact solution did not
/// confirm) within one step.
pub const MAX_EVENTS_PER_STEP: usize = 64;

/// How the pads meet the disc.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ContactLaw {
    /// The paper's equations for every X_w: the brake can pull (F_c < 0).
    Linear,
    /// No force while lifted (X_w < 0).
    Unilateral,
}

/// Why a hybrid step failed; the state is unchanged.
#[derive(Clone, Debug, PartialEq)]
pub enum HybridError {
    Step(DiscretizeError),
    /// More than [`MAX_EVENTS_PER_STEP`] events within one step, of which `switches` were
    /// confirmed switches (the others crossings the modal form found and the exact solution
    /// did not confirm).
    Chatter {
        h: f64,
        switches: usize,
    },
    /// The modal form of a mode could not be built (a defective A, or eigenvalues that do
    /// not converge).
    NotDiagonalisable(Pads),
}

impl fmt::Display for HybridError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            HybridError::Step(e) => e.fmt(f),
            // Real chatter: a shorter step holds fewer switches.
            HybridError::Chatter { h, switches } if 2 * switches > MAX_EVENTS_PER_STEP => write!(
                f,
                "the pads touched and left the disc more than {MAX_EVENTS_PER_STEP} times \
                 within one step of {h:?} s: use a shorter step"
            ),
            HybridError::Chatter { h, switches } => write!(
                f,
                "the contact events within one step of {h:?} s could not be resolved: the modal \
                 form of this design reported {MAX_EVENTS_PER_STEP} crossings of X_w = 0 that \
                 the exact solution confirmed only {switches} times (a shorter step does not \
                 help): use contact = linear, or change the design slightly"
            ),
            HybridError::NotDiagonalisable(pads) => write!(
                f,
                "the modal form of the {} model of this design cannot be computed (a \
                 defective A, with coinciding eigenvalues, or an eigenvalue iteration that \
                 does not converge for such extreme parameters), so the contact events \
                 cannot be bounded: use contact = linear, or change the design slightly",
                if *pads == Pads::Contact {
                    "contact"
                } else {
                    "lifted"
                }
            ),
        }
    }
}

impl std::error::Error for HybridError {}

impl From<DiscretizeError> for HybridError {
    fn from(e: DiscretizeError) -> Self {
        HybridError::Step(e)
    }
}

/// One mode: its exact stepper, its modal form, and the bound's factors for the prepared
/// step size (shared by every stepper of the model that prepared it) and for the last other
/// length it stepped.
#[derive(Clone, Debug)]
struct Mode {
    stepper: Stepper,
    /// Shared by copies: it does not change.
    modal: Option<std::sync::Arc<Modal>>,
    prepared_bound: Option<Shared<BoundKey, Propagator>>,
    bound: Option<Propagator>,
}

/// The bits of a mode's A, B, C and D (its modal form's) and of a step size.
type BoundKey = (ladder::Key, u64);

/// The bounds' factors of the prepared step sizes, shared as the step matrices are.
static BOUNDS: Registry<BoundKey, Propagator> = Registry::new();

/// The step matrices' key of A and B (`ladder::key_of`), with C's and D's bits: the modal
/// form reads the output too.
fn bound_key(ss: &StateSpace, h: f64) -> BoundKey {
    let mut bits = ladder::key_of(&ss.a, &ss.b);
    bits.extend(ss.c.iter().chain(ss.d.iter()).map(|v| v.to_bits()));
    (bits, h.to_bits())
}

impl PartialEq for Mode {
    fn eq(&self, other: &Self) -> bool {
        // The bound's factors are a cache.
        self.stepper == other.stepper && self.modal == other.modal
    }
}

/// A brake model stepped exactly across lift-off and re-contact, with the motor voltage
/// clamped to the supply limit.
#[derive(Clone, Debug)]
pub struct HybridStepper {
    contact: Mode,
    lifted: Mode,
    pads: Pads,
    law: ContactLaw,
    v_max: f64,
    switches: u64,
    /// How many pieces of steps the modal bound could not clear and were scanned.
    scans: u64,
    /// The step size both modes were prepared for (see [`Self::prepare`]); NaN until the
    /// first step or [`Self::prepare_step_size`].
    prepared: f64,
}

impl PartialEq for HybridStepper {
    fn eq(&self, other: &Self) -> bool {
        // `prepared` is a cache.
        (self.contact == other.contact && self.lifted == other.lifted)
            && (self.pads, self.law, self.switches, self.scans)
                == (other.pads, other.law, other.switches, other.scans)
            && self.v_max == other.v_max
    }
}

/// What a step changes, kept to undo a failed one (instead of a copy of the steppers, whose
/// caches would be copied to the heap).
#[derive(Clone, Copy)]
pub struct Checkpoint {
    contact: DdState,
    lifted: DdState,
    pads: Pads,
    switches: u64,
    scans: u64,
}

/// The least length of a step from `t` that moves the time: an early return at a switch
/// sooner than this would leave the importer where it was (its lastSuccessfulTime equal to
/// its communication point), so such a switch is stepped across instead.
pub fn least_progress(t: f64) -> f64 {
    let t = t.abs();
    if t.is_finite() { t.next_up() - t } else { 0.0 }
}

/// The voltage the motor sees: V_m clamped to [-v_max, v_max].
pub fn drive(v_m: f64, v_max: f64) -> f64 {
    v_m.clamp(-v_max, v_max)
}

impl HybridStepper {
    /// The model `id` for design `p`, at rest with the pads touching (X_w = 0).
    pub fn new(
        id: ModelId,
        p: &Parameters,
        law: ContactLaw,
        v_max: f64,
    ) -> Result<Self, HybridError> {
        let mode = |pads| -> Result<Mode, HybridError> {
            let r = id.realization_in(p, pads);
            let modal = match law {
                ContactLaw::Linear => None,
                ContactLaw::Unilateral => Some(std::sync::Arc::new(
                    Modal::new(&r.ss, TRAVEL).ok_or(HybridError::NotDiagonalisable(pads))?,
                )),
            };
            Ok(Mode {
                stepper: Stepper::new(r),
                modal,
                prepared_bound: None,
                bound: None,
            })
        };
        let (mut contact, mut lifted) = (mode(Pads::Contact)?, mode(Pads::Lifted)?);
        contact.stepper.expect_states_from(&lifted.stepper);
        lifted.stepper.expect_states_from(&contact.stepper);
        Ok(HybridStepper {
            contact,
            lifted,
            pads: Pads::Contact,
            law,
            v_max,
            switches: 0,
            scans: 0,
            prepared: f64::NAN,
        })
    }

    /// What a step changes (to undo it with [`Self::undo`]).
    pub fn checkpoint(&self) -> Checkpoint {
        Checkpoint {
            contact: self.contact.stepper.dd_state(),
            lifted: self.lifted.stepper.dd_state(),
            pads: self.pads,
            switches: self.switches,
            scans: self.scans,
        }
    }

    /// Returns to a checkpoint (the step matrices made since stay: they are a cache).
    pub fn undo(&mut self, c: Checkpoint) {
        self.contact.stepper.set_dd_state(c.contact);
        self.lifted.stepper.set_dd_state(c.lifted);
        self.pads = c.pads;
        self.switches = c.switches;
        self.scans = c.scans;
    }

    /// Under the unilateral law, the first step makes both modes' step matrices of its size h
    /// (a switch into the other mode then steps on exactly as in this one) and their bounds.
    /// Any later size is composed from the shared ladders (see [`Self::share_ladders`]).
    fn prepare(&mut self, h: f64) -> Result<(), HybridError> {
        if self.law == ContactLaw::Linear || !self.prepared.is_nan() {
            return Ok(());
        }
        self.prepare_step_size(h)
    }

    /// Makes both modes' step matrices of h (the contact mode's only, under the linear law)
    /// and their bounds now, as a first step of h would: for an importer that declares its
    /// step size, so that even its first step allocates nothing. Only the current mode's
    /// failure fails: the other mode may overflow over a step it is never entered in (a free
    /// wedge's ramp over 1e18 s); a switch into it then steps by its own discretisation, and
    /// fails there if that overflows.
    pub fn prepare_step_size(&mut self, h: f64) -> Result<(), HybridError> {
        if !(h.is_finite() && h > 0.0) {
            return Err(DiscretizeError::BadStep(h).into());
        }
        let active = self.pads;
        let law = self.law;
        for (pads, mode) in [
            (Pads::Contact, &mut self.contact),
            (Pads::Lifted, &mut self.lifted),
        ] {
            if law == ContactLaw::Linear && pads == Pads::Lifted {
                continue;
            }
            match mode.stepper.prepare_step(h) {
                Err(e) if pads == active => return Err(e.into()),
                Err(_) => continue,
                Ok(()) => {}
            }
            if let Some(modal) = &mode.modal {
                let made: Result<_, std::convert::Infallible> = BOUNDS
                    .share(bound_key(mode.stepper.model(), h), || {
                        Ok(modal.propagator(h))
                    });
                let Ok(bound) = made;
                mode.prepared_bound = Some(bound);
            }
        }
        self.prepared = h;
        Ok(())
    }

    /// Takes both modes' ladders of exact steps of 2^k s (shared with every other stepper of
    /// this design, or made now), so that no step after the first discretises or allocates,
    /// whatever its size: a new size, a piece between ECU instants and the part of a step up
    /// to a switch are all sums of them. Without this they are made at the first part of a
    /// step, and a new step size is discretised.
    pub fn share_ladders(&mut self) {
        self.contact.stepper.share_ladder();
        if self.law == ContactLaw::Unilateral {
            self.lifted.stepper.share_ladder();
        }
    }

    pub fn pads(&self) -> Pads {
        self.pads
    }

    pub fn law(&self) -> ContactLaw {
        self.law
    }

    pub fn v_max(&self) -> f64 {
        self.v_max
    }

    /// How many times the pads touched or left the disc.
    pub fn switches(&self) -> u64 {
        self.switches
    }

    /// How many pieces of steps were scanned for a crossing (the modal bound could not
    /// rule one out): the slow path.
    pub fn scans(&self) -> u64 {
        self.scans
    }

    fn active(&self) -> &Mode {
        match self.pads {
            Pads::Contact => &self.contact,
            Pads::Lifted => &self.lifted,
        }
    }

    fn active_mut(&mut self) -> &mut Mode {
        match self.pads {
            Pads::Contact => &mut self.contact,
            Pads::Lifted => &mut self.lifted,
        }
    }

    /// The stepper of the current mode.
    pub fn stepper(&self) -> &Stepper {
        &self.active().stepper
    }

    /// The mode a state belongs to: lifted exactly when X_w < 0 (unilateral law).
    fn pads_for(&self, travel: f64) -> Pads {
        match self.law {
            ContactLaw::Unilateral if travel < 0.0 => Pads::Lifted,
            _ => Pads::Contact,
        }
    }

    /// Starts from the model's own state x (the paper's state vector), in the mode it
    /// belongs to.
    pub fn set_state(&mut self, x: &[f64]) {
        self.contact.stepper.set_state(x);
        let travel = self.contact.stepper.output(TRAVEL, 0.0);
        self.pads = self.pads_for(travel);
        if self.pads == Pads::Lifted {
            self.lifted.stepper.set_state(x);
        }
    }

    /// The model's own state x.
    pub fn state(&self) -> Vec<f64> {
        self.stepper().state()
    }

    /// Continues with a changed design (a tunable parameter), from the same state and mode.
    pub fn retarget(&mut self, id: ModelId, p: &Parameters) -> Result<(), HybridError> {
        let next = HybridStepper::new(id, p, self.law, self.v_max)?;
        self.continue_in(next);
        Ok(())
    }

    /// As [`retarget`](Self::retarget), in `next`: a stepper of the same model at rest, for
    /// the changed design (a copy of a shared one, say).
    pub fn continue_in(&mut self, mut next: HybridStepper) {
        next.pads = self.pads;
        next.switches = self.switches;
        if self.contact.stepper.has_ladder() {
            next.share_ladders();
        }
        let (from, to) = (self.stepper(), &mut next.active_mut().stepper);
        to.carry_state_from(from);
        *self = next;
    }

    /// X_w from the exact state.
    fn travel(&self) -> f64 {
        self.stepper().output(TRAVEL, 0.0)
    }

    /// Output `i` (in the order of `OUTPUTS`) for the current state and the voltage V_m.
    pub fn output(&self, i: usize, v_m: f64) -> f64 {
        self.stepper().output(i, drive(v_m, self.v_max))
    }

    /// The time derivative of output `i` for V_m changing at dv_m.
    pub fn output_derivative(&self, i: usize, v_m: f64, dv_m: f64) -> f64 {
        let (u, du) = self.drive_and_rate(v_m, dv_m);
        self.stepper().output_derivative(i, u, du)
    }

    /// The clamped voltage and its rate (0 beyond the limit, and at it when moving out).
    fn drive_and_rate(&self, v_m: f64, dv_m: f64) -> (f64, f64) {
        let u = drive(v_m, self.v_max);
        let outward = (v_m >= self.v_max && dv_m > 0.0) || (v_m <= -self.v_max && dv_m < 0.0);
        let du = if v_m.abs() > self.v_max || outward {
            0.0
        } else {
            dv_m
        };
        (u, du)
    }

    /// Advances over h with V_m + dv_m t, the motor seeing it clamped to the supply limit.
    /// On error nothing changes.
    pub fn step(&mut self, v_m: f64, dv_m: f64, h: f64) -> Result<(), HybridError> {
        self.advance(v_m, dv_m, h, None).map(|_| ())
    }

    /// Like [`step`](Self::step), but stops just past the first switch of the pads (where
    /// the state has crossed to the other side and the mode has switched) that lies at least
    /// `least` into the step (a switch before it is stepped across, as in `step`: an early
    /// return must move the importer's time, see [`least_progress`]): returns the length
    /// stepped, h if the pads did not switch. On error nothing changes.
    pub fn step_to_switch(
        &mut self,
        v_m: f64,
        dv_m: f64,
        h: f64,
        least: f64,
    ) -> Result<f64, HybridError> {
        self.advance(v_m, dv_m, h, Some(least))
    }

    /// A step over h, or (`to_switch`: Some(least)) up to the first switch at least `least`
    /// into it; returns the length stepped. Inlined, so that `step`'s fast path is the same
    /// code as before `to_switch` existed.
    #[inline]
    fn advance(
        &mut self,
        v_m: f64,
        dv_m: f64,
        h: f64,
        to_switch: Option<f64>,
    ) -> Result<f64, HybridError> {
        if !(h.is_finite() && h > 0.0) {
            return Err(DiscretizeError::BadStep(h).into());
        }
        self.prepare(h)?;
        let (u, du) = self.drive_and_rate(v_m, dv_m);
        let (end, limit) = (v_m + dv_m * h, self.v_max);
        let one_piece = dv_m == 0.0
            || (v_m.abs() <= limit && end.abs() <= limit)
            || (v_m >= limit && end >= limit)
            || (v_m <= -limit && end <= -limit);
        // The fast path: one piece the modal bound clears, stepped in place (the stepper
        // changes nothing on error).
        if one_piece && !self.may_cross(u, du, h) {
            self.active_mut().stepper.step(u, du, h)?;
            return Ok(h);
        }
        let before = self.checkpoint();
        let stepped = self.step_pieces(v_m, dv_m, h, to_switch);
        if stepped.is_err() {
            self.undo(before);
        }
        stepped
    }

    /// The slow path of `advance`: the pieces of the clamped input, each across its
    /// switches. On error the state is half-way: `advance` undoes it.
    fn step_pieces(
        &mut self,
        v_m: f64,
        dv_m: f64,
        h: f64,
        to_switch: Option<f64>,
    ) -> Result<f64, HybridError> {
        let mut events = Events::default();
        let mut done = 0.0;
        let (pieces, count) = self.pieces(v_m, dv_m, h);
        for &(length, u, du) in &pieces[..count] {
            let least = to_switch.map(|least| least - done);
            match self.step_piece(u, du, length, h, &mut events, least)? {
                Some(at) => return Ok(done + at),
                None => done += length,
            }
        }
        Ok(h)
    }

    /// Whether the modal bound leaves a crossing possible within h.
    fn may_cross(&mut self, u: f64, du: f64, h: f64) -> bool {
        let pads = self.pads;
        let mode = self.active_mut();
        let Some(modal) = &mode.modal else {
            return false;
        };
        let serves = |p: &Propagator| (h - p.dt).abs() <= PROPAGATOR_TOLERANCE * p.dt;
        let bound = match (&mode.prepared_bound, &mode.bound) {
            (Some(p), _) if serves(p) => &**p,
            (_, Some(p)) if serves(p) => p,
            _ => mode.bound.insert(modal.propagator(h)),
        };
        modal.may_cross(mode.stepper.stepping_state(), u, du, bound, pads)
    }

    /// One piece of a step with the input u + du t over `length`, switching modes where the
    /// pads touch or leave the disc.
    fn step_piece(
        &mut self,
        u: f64,
        du: f64,
        length: f64,
        h: f64,
        events: &mut Events,
        to_switch: Option<f64>,
    ) -> Result<Option<f64>, HybridError> {
        let mut done = 0.0;
        loop {
            let rest = length - done;
            let u_now = u + du * done;
            let scanned = self.may_cross(u_now, du, rest);
            let crossing = match &self.active().modal {
                Some(modal) if scanned => {
                    let (z, exact) = (self.stepper().stepping_state(), self.travel());
                    scan(modal, z, exact, u_now, du, rest, self.pads)
                }
                _ => None,
            };
            self.scans += u64::from(scanned);
            let Some(t) = crossing else {
                // The rest of a step after a switch or a cut: by the ladder's steps.
                self.active_mut().stepper.step_part(u_now, du, rest)?;
                return Ok(None);
            };
            events.found += 1;
            if events.found > MAX_EVENTS_PER_STEP {
                return Err(HybridError::Chatter {
                    h,
                    switches: events.switches,
                });
            }
            let (trial, confirmed) =
                self.step_to_crossing(u_now, du, t, rest, to_switch.is_some())?;
            let at = trial.h;
            self.active_mut().stepper.set_dd_state(trial.state);
            done += at;
            if confirmed {
                let (from, to, other) = match self.pads {
                    Pads::Contact => (&self.contact, &mut self.lifted, Pads::Lifted),
                    Pads::Lifted => (&self.lifted, &mut self.contact, Pads::Contact),
                };
                to.stepper.switch_from(&from.stepper);
                self.pads = other;
                self.switches += 1;
                events.switches += 1;
                if to_switch.is_some_and(|least| done >= least) && done < length {
                    return Ok(Some(done));
                }
            }
            if done >= length {
                return Ok(None);
            }
        }
    }
}

mod events;
mod pieces;
mod saved;

use events::{Events, scan};

#[cfg(test)]
mod tests;
