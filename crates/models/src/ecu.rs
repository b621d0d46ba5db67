//! The brake ECU's force controller: the digital loop that drives the motor so that the
//! clamping force tracks a request, sampled on its own clock.
//!
//! At the instants t_k = t_start + k T_ctrl, with e = F_req(t_k) - F_c(t_k) and
//! w = omega_m(t_k), it computes v = Kp e + Ki z - Kw w; unless |v| >= V_max in the direction
//! of the error (anti-windup), z += T_ctrl e and v is computed again. The motor voltage
//! clamp(v, -V_max, V_max) is held until t_(k+1). The speed term damps the brake's slowest
//! mode (the motor inertia against the wedge's stiffness rings under force feedback alone).
//!
//! On release (F_req(t_k) <= 0) the force error says nothing once the pads lift, so the ECU
//! holds the motor at its rest angle instead, v = -K_theta (theta_m - theta_rest) - Kw w,
//! and resets z; without this the frozen integrator keeps driving and the wedge retracts
//! without bound.

use crate::brake::parameters::{Range, Setting};
use crate::brake::{F_C, OMEGA_M, THETA_M};
use crate::hybrid::{HybridError, HybridStepper};
use std::fmt;

/// The controller's gains and sample period.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Gains {
    /// Force gain Kp [V/N].
    pub kp: f64,
    /// Integral gain Ki [V/(N s)].
    pub ki: f64,
    /// Motor-speed damping Kw [V s/rad].
    pub kw: f64,
    /// Rest-angle gain K_theta [V/rad], on release.
    pub k_theta: f64,
    /// Sample period T_ctrl [s].
    pub period: f64,
}

impl Default for Gains {
    /// The gains of scripts/braking.py's controller on the paper design, sampled at 1 kHz.
    /// K_theta = 7 V/rad: with Kw = 2 V s/rad and the pads lifted, it puts the three slowest
    /// closed-loop poles of the sampled loop at a decay rate of about 6.9 1/s each (the
    /// largest slowest rate over K_theta; the complex pair's damping ratio is 0.70), so the
    /// motor settles at its rest angle in about 0.5 s without overshoot to speak of.
    fn default() -> Self {
        Gains {
            kp: 2e-2,
            ki: 2e-3,
            kw: 2.0,
            k_theta: 7.0,
            period: 1e-3,
        }
    }
}

/// One of the controller's settings, by name, for tables and the FMUs.
pub type Gain = Setting<Gains>;

/// The controller's settings.
pub const GAINS: [Gain; 5] = crate::settings::settings![
    kp: "Kp", "V/N", Range::NonNegative,
        "Force-request mode: proportional gain on the force error";
    ki: "Ki", "V/(N.s)", Range::NonNegative,
        "Force-request mode: integral gain on the force error (with anti-windup)";
    kw: "Kw", "V.s/rad", Range::NonNegative, "Force-request mode: motor-speed damping";
    k_theta: "K_theta", "V/rad", Range::NonNegative,
        "Force-request mode: gain holding the motor at its rest angle on release (F_req <= 0)";
    period: "T_ctrl", "s", Range::AtLeast(MIN_PERIOD),
        "Force-request mode: the controller's sample period";
];

/// Instants closer than this fraction of T_ctrl to a step's end belong to the next step
/// (a master's accumulated time differs from t_start + k T_ctrl in its last bits): the
/// least tolerance, at times whose ulps are far below it.
pub const SAME_INSTANT: f64 = 1e-9;

/// The largest tolerance, as a fraction of the shorter of the step and T_ctrl: a master's
/// clock that drifted further from the instants' grid is no longer "the same time".
pub const MAX_SAME_INSTANT: f64 = 1e-3;

/// How far a master's time at `time` may lie from an instant and still be the same time:
/// a master that adds up its steps of `h` (t += h, or continuing from lastSuccessfulTime)
/// rounds each sum by up to half an ulp of the time, always the same way while the time
/// stays within one binade, so after the |time|/h steps that led there it is off by up to
/// |time|/h half-ulps. Twice that, at least SAME_INSTANT T_ctrl, at most MAX_SAME_INSTANT of
/// the shorter of h and T_ctrl.
pub fn same_instant_tolerance(time: f64, h: f64, period: f64) -> f64 {
    let floor = SAME_INSTANT * period;
    let ulp = |x: f64| {
        let x = x.abs();
        if x.is_finite() {
            f64::from_bits(x.to_bits() + 1) - x
        } else {
            0.0
        }
    };
    let steps = if h > 0.0 {
        (time.abs() / h).min(1e300)
    } else {
        0.0
    };
    let drift = (steps + 1.0) * ulp(time);
    floor.max(drift.min(MAX_SAME_INSTANT * h.min(period)))
}

/// The shortest sample period [s]: brake ECUs sample at 1 to 10 kHz; 1 MHz is far beyond
/// them, and keeps t + T_ctrl apart from t for every time below 4e9 s.
pub const MIN_PERIOD: f64 = 1e-6;

/// The most controller instants one step may hold: a bound on the work of one call. An
/// instant near X_w = 0 costs up to about 40 us on a 2-core VM (a plant step at a new
/// offset, scanned for contact), so that one call returns within about a second.
pub const MAX_INSTANTS_PER_STEP: u64 = 20_000;

/// Why a force-request step failed; nothing has changed.
#[derive(Clone, Debug, PartialEq)]
pub enum EcuError {
    /// The plant's step between two instants failed.
    Plant(HybridError),
    /// A step holding more than [`MAX_INSTANTS_PER_STEP`] controller instants.
    TooManyInstants { step: f64, period: f64 },
}

impl fmt::Display for EcuError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            EcuError::Plant(e) => e.fmt(f),
            EcuError::TooManyInstants { step, period } => write!(
                f,
                "a step of {step:?} s holds more than {MAX_INSTANTS_PER_STEP} controller \
                 instants of T_ctrl = {period:?} s: use shorter steps or a longer T_ctrl"
            ),
        }
    }
}

impl std::error::Error for EcuError {}

impl From<HybridError> for EcuError {
    fn from(e: HybridError) -> Self {
        EcuError::Plant(e)
    }
}

/// What the ECU reads at an instant.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Reading {
    /// The requested clamping force [N].
    pub f_req: f64,
    /// The clamping force [N].
    pub f_c: f64,
    /// The motor angle [rad].
    pub theta_m: f64,
    /// The motor speed [rad/s].
    pub omega_m: f64,
}

impl Reading {
    /// The brake's outputs as the plant gives them, with the request.
    pub fn of(plant: &HybridStepper, voltage: f64, f_req: f64) -> Reading {
        Reading {
            f_req,
            f_c: plant.output(F_C, voltage),
            theta_m: plant.output(THETA_M, voltage),
            omega_m: plant.output(OMEGA_M, voltage),
        }
    }
}

/// The ECU: its gains, its integrator z, the voltage it holds and its clock.
#[derive(Clone, Debug, PartialEq)]
pub struct Ecu {
    gains: Gains,
    /// The motor's rest angle, -x_gap / (a_3 a_4) [rad].
    theta_rest: f64,
    v_max: f64,
    integral: f64,
    held: f64,
    start: f64,
    /// The index k of the next instant t_k.
    next: u64,
}

impl Ecu {
    /// An ECU holding 0 V until its clock starts.
    pub fn new(gains: Gains, theta_rest: f64, v_max: f64) -> Ecu {
        Ecu {
            gains,
            theta_rest,
            v_max,
            integral: 0.0,
            held: 0.0,
            start: 0.0,
            next: 0,
        }
    }

    /// The voltage held until the next instant [V].
    pub fn held(&self) -> f64 {
        self.held
    }

    /// The integrator z [N s].
    pub fn integral(&self) -> f64 {
        self.integral
    }

    /// The instant t_k.
    pub fn instant(&self, k: u64) -> f64 {
        self.start + k as f64 * self.gains.period
    }

    /// The index k of the next instant t_k.
    pub fn next_instant_index(&self) -> u64 {
        self.next
    }

    /// The next instant.
    pub fn next_instant(&self) -> f64 {
        self.instant(self.next)
    }

    /// How far from an instant a master's time near `time`, reached by steps of about `h`,
    /// is still that instant ([`same_instant_tolerance`]).
    fn tolerance(&self, time: f64, h: f64) -> f64 {
        same_instant_tolerance(time, h, self.gains.period)
    }

    /// Whether the clock can start at t_0: the instants t_0 + k T_ctrl must be distinct
    /// times, which they are not once T_ctrl is below the resolution of time at t_0 (a
    /// Model Exchange importer would then wait for a time event at the current time forever).
    pub fn check_start(&self, t0: f64) -> Result<(), String> {
        let period = self.gains.period;
        let first = t0 + period;
        if !(first.is_finite() && first - t0 >= 0.5 * period) {
            return Err(format!(
                "T_ctrl = {period:?} s is below the resolution of time at the start time \
                 {t0:?} s (t + T_ctrl rounds to {first:?}): the instants would not advance; \
                 use a longer T_ctrl or an earlier start time"
            ));
        }
        Ok(())
    }

    /// The largest |z| that can matter: beyond V_max/Ki the integral term alone saturates
    /// the drive, so z is kept within it (and finite when Ki is 0 or denormal).
    fn integral_limit(&self) -> f64 {
        (self.v_max / self.gains.ki).min(f64::MAX)
    }

    /// Starts the clock at t_0 and runs instant 0, so that the voltage is defined from the
    /// start.
    pub fn start(&mut self, t0: f64, reading: Reading) {
        self.start = t0;
        self.next = 0;
        self.integral = 0.0;
        self.sample(reading);
    }

    /// Runs instant 0 again for the request `f_req`, if it is the only instant run and `time`
    /// is its own: FMI 3.0's importer sets the start's inputs in the Event Mode that follows
    /// initialization, where the instant's discrete state is computed. Instant 0 starts from
    /// z = 0 and reads the plant at its start state under the 0 V an ECU holds before its
    /// clock starts, so running it again is the same as running it once with this request.
    pub fn rerun_start(&mut self, time: f64, plant: &HybridStepper, f_req: f64) -> bool {
        if self.next != 1 || time.to_bits() != self.start.to_bits() {
            return false;
        }
        self.start(time, Reading::of(plant, 0.0, f_req));
        true
    }

    /// Runs the instant t_next for a reading at it.
    fn sample(&mut self, r: Reading) {
        let g = self.gains;
        // Each term within +-f64::MAX/4, so that their sum is a number (a huge request and
        // a huge speed would otherwise give inf - inf); the clamp to V_max follows.
        let term = |x: f64| x.clamp(-f64::MAX / 4.0, f64::MAX / 4.0);
        let v = if r.f_req <= 0.0 {
            self.integral = 0.0;
            term(-g.k_theta * (r.theta_m - self.theta_rest)) - term(g.kw * r.omega_m)
        } else {
            let e = term(r.f_req - r.f_c);
            let law = |z: f64| term(g.kp * e) + term(g.ki * z) - term(g.kw * r.omega_m);
            let v = law(self.integral);
            if v.abs() >= self.v_max && v.signum() == e.signum() {
                v
            } else {
                let limit = self.integral_limit();
                self.integral = (self.integral + g.period * e).clamp(-limit, limit);
                law(self.integral)
            }
        };
        // + 0.0: a voltage of -0 V is written +0.
        self.held = v.clamp(-self.v_max, self.v_max) + 0.0;
        self.next += 1;
    }

    /// Advances the plant over the communication step [t, t + h] with the request
    /// F_req(t) + dF_req (s - t), running every instant t <= t_k < t + h (those within
    /// SAME_INSTANT T_ctrl of t + h belong to the next step). Between instants the plant is
    /// stepped exactly with the held voltage. On error nothing changes.
    pub fn step(
        &mut self,
        plant: &mut HybridStepper,
        t: f64,
        h: f64,
        f_req: f64,
        df_req: f64,
    ) -> Result<(), EcuError> {
        let end = t + h;
        // The same tolerance at both ends of a step: the instant at its end that it leaves to
        // the next step is one that step finds at its start.
        let tol = self.tolerance(end, h);
        let due = |ecu: &Ecu| ecu.next_instant() < end - tol;
        if !due(self) {
            return Ok(plant.step(self.held, 0.0, h)?);
        }
        // The usual step (h <= T_ctrl, the instant at its start): sample, then one plant
        // step, which changes nothing on error; the ECU is committed after it. No copy of the
        // plant is needed, and the result is the general path's, bit for bit.
        let offset = self.next_instant() - t;
        if offset <= tol {
            let mut ecu = self.clone();
            ecu.sample(Reading::of(
                plant,
                ecu.held,
                f_req + df_req * offset.max(0.0),
            ));
            if !due(&ecu) {
                plant.step(ecu.held, 0.0, h)?;
                *self = ecu;
                return Ok(());
            }
        }
        let count = ((end - tol - self.next_instant()) / self.gains.period).ceil();
        // NaN (an infinite step) is refused too.
        if count.is_nan() || count > MAX_INSTANTS_PER_STEP as f64 {
            return Err(EcuError::TooManyInstants {
                step: h,
                period: self.gains.period,
            });
        }
        // The plant is stepped in place and undone on error (a copy would copy its caches to
        // the heap); the ECU is a few numbers.
        let (mut ecu, before) = (self.clone(), plant.checkpoint());
        let stepped = ecu.step_instants(plant, t, h, count as u64, f_req, df_req);
        match stepped {
            Ok(()) => *self = ecu,
            Err(_) => plant.undo(before),
        }
        stepped
    }

    /// The instants inside a step (at most `count` + 1, for rounding: bounded), with the
    /// plant stepped exactly between them. On error the plant is half-way: `step` undoes it.
    fn step_instants(
        &mut self,
        plant: &mut HybridStepper,
        t: f64,
        h: f64,
        count: u64,
        f_req: f64,
        df_req: f64,
    ) -> Result<(), EcuError> {
        let end = t + h;
        let tol = self.tolerance(end, h);
        // Times within the step as offsets from t, so that a step whose instant is at its
        // start is stepped over exactly h (not (t + h) - t), as in voltage mode.
        let mut done = 0.0;
        for _ in 0..=count {
            if self.next_instant() >= end - tol {
                break;
            }
            let offset = self.next_instant() - t;
            if offset - done > tol {
                plant.step(self.held, 0.0, offset - done)?;
                done = offset;
            }
            let reading = Reading::of(plant, self.held, f_req + df_req * offset.max(0.0));
            self.sample(reading);
        }
        if h - done > 0.0 {
            plant.step(self.held, 0.0, h - done)?;
        }
        Ok(())
    }

    /// Like [`step`](Self::step), but stops at the first event strictly inside the step: the
    /// next instant (left to [`sample_due`](Self::sample_due) in the importer's Event Mode)
    /// or a switch of the pads, whichever comes first. An instant at the step's start runs
    /// first, as in `step`. Returns the length stepped, h if no event came. On error
    /// nothing changes.
    pub fn step_to_event(
        &mut self,
        plant: &mut HybridStepper,
        t: f64,
        h: f64,
        f_req: f64,
        df_req: f64,
    ) -> Result<f64, EcuError> {
        let tol = self.tolerance(t + h, h);
        let mut ecu = self.clone();
        let offset = ecu.next_instant() - t;
        if offset <= tol {
            let reading = Reading::of(plant, ecu.held, f_req + df_req * offset.max(0.0));
            ecu.sample(reading);
        }
        let next = ecu.next_instant() - t;
        let horizon = if next < h - tol { next } else { h };
        // The plant changes nothing on error, and the ECU is committed after it.
        let least = crate::hybrid::least_progress(t);
        let reached = plant.step_to_switch(ecu.held, 0.0, horizon, least)?;
        *self = ecu;
        Ok(reached)
    }

    /// Model Exchange, at a time event at `time`: runs the instant if it is due, and makes
    /// the next instant the first one after `time`. Returns None if none was due, else how
    /// many instants the importer's time passed before this event (their time events were
    /// not handled; they are gone).
    pub fn sample_due(&mut self, time: f64, reading: Reading) -> Option<u64> {
        let tol = self.tolerance(time, self.gains.period);
        if time < self.next_instant() - tol {
            return None;
        }
        let ran = self.next;
        self.sample(reading);
        if self.next_instant() <= time + tol {
            // The integrator stepped past instants: they are gone; continue after `time`.
            let behind = ((time - self.start) / self.gains.period).floor();
            self.next = if behind.is_finite() && behind >= 0.0 {
                behind as u64
            } else {
                self.next
            };
            // At most two more (rounding of `behind`).
            for _ in 0..3 {
                if self.next_instant() > time + tol {
                    break;
                }
                self.next += 1;
            }
        }
        Some(self.next.saturating_sub(ran + 1))
    }

    /// The ECU's state: z, the held voltage, t_start and the next instant's index.
    pub fn save(&self) -> [f64; 4] {
        [self.integral, self.held, self.start, self.next as f64]
    }

    /// Restores a state from `save` for an instance at `time`, refusing values no run can
    /// reach: z beyond its limit, a clock that has not started by `time`, a next instant more
    /// than T_ctrl after `time`, or, where every instant before `time` has run (`caught_up`:
    /// Co-Simulation), one before it.
    pub fn restore(&mut self, saved: &[f64], time: f64, caught_up: bool) -> Result<(), String> {
        let &[integral, held, start, next] = saved else {
            return Err(format!(
                "the controller's saved state has {} numbers; it has 4 (z, held voltage, \
                 t_start, next instant)",
                saved.len()
            ));
        };
        if !integral.is_finite() || !start.is_finite() {
            return Err(format!(
                "the controller's saved integrator z = {integral:?} or t_start = {start:?} is \
                 not finite"
            ));
        }
        if held.is_nan() || held.abs() > self.v_max {
            return Err(format!(
                "the controller's saved voltage {held:?} V is outside [-V_max, V_max] = \
                 [-{0:?}, {0:?}] V",
                self.v_max
            ));
        }
        if next.is_nan() || next < 0.0 || next.fract() != 0.0 || next > 2f64.powi(53) {
            return Err(format!(
                "the controller's saved instant index {next:?} is not a whole number >= 0"
            ));
        }
        let limit = self.integral_limit();
        if integral.abs() > limit {
            return Err(format!(
                "the controller's saved integrator z = {integral:?} N s is beyond V_max/Ki = \
                 {limit:?} N s, which it never exceeds"
            ));
        }
        let trial = Ecu {
            integral,
            held,
            start,
            next: next as u64,
            ..self.clone()
        };
        let (tol, at) = (
            trial.tolerance(time, self.gains.period),
            trial.next_instant(),
        );
        // After instant 0 at t_start, the next instant lies within one period after `time`
        // (at `time` itself, or before it in Model Exchange, before its time event is handled).
        let behind = caught_up && at < time - tol;
        if !(next >= 1.0 && start <= time + tol && !behind && at <= time + self.gains.period + tol)
        {
            return Err(format!(
                "the controller's saved clock (t_start = {start:?} s, next instant {next:?} at \
                 {at:?} s) does not fit the FMU state's time {time:?} s: the clock starts at or \
                 before that time and its next instant lies within T_ctrl = {:?} s after it",
                self.gains.period
            ));
        }
        *self = trial;
        Ok(())
    }
}

#[cfg(test)]
mod tests;
