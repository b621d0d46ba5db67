//! The quarter vehicle the brake is tried in: a quarter of the car's mass on one wheel, the
//! tyre force from the wheel slip by Burckhardt's curve, and the brake torque against the
//! wheel's rotation. Straight-line braking from a speed to standstill, as in
//! scripts/braking.py:
//!
//!   m dv/dt = -F_x,   J dω/dt = F_x R - T_b,   F_x = μ(s) m g,
//!   s = (v - ω R) / v,   μ(s) = c_1 (1 - e^(-c_2 s)) - c_3 s.
//!
//! It is not stiff at speed, but the slip dynamics speed up as 1/v (about 9e4 1/s at
//! 0.1 m/s on dry asphalt): the classical Runge-Kutta method takes sub-steps of at most
//! `dt_max` and at most 0.25/λ, where λ = m g R² c_1 c_2 / (J v) bounds the slip's rate, so
//! each sub-step is well inside RK4's stability region (λ taken at the lowest speed the
//! step can reach) and its error is negligible (the
//! test measures the distance against a 16 times finer integration). The wheel cannot turn
//! backwards: a locked wheel (ω = 0) stays locked while the brake holds it. The vehicle
//! stops when v reaches `v_stop`; the stop is located within the sub-step, and the vehicle
//! then stands (v = ω = 0) with its distance frozen.

use crate::settings::{Range, Setting};

/// The gravitational acceleration [m/s²].
pub const G: f64 = 9.81;

/// Burckhardt's tyre-road friction curve μ(s) = c_1 (1 - exp(-c_2 s)) - c_3 s.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Tyre {
    pub c1: f64,
    pub c2: f64,
    pub c3: f64,
}

impl Tyre {
    /// The friction coefficient at slip s.
    pub fn friction(&self, slip: f64) -> f64 {
        self.c1 * (1.0 - libm::exp(-self.c2 * slip)) - self.c3 * slip
    }
}

/// The roads of M. Burckhardt, Fahrwerktechnik: Radschlupf-Regelsysteme (Vogel 1993), as
/// tabulated in U. Kiencke and L. Nielsen, Automotive Control Systems (Springer 2005); dry
/// asphalt also in the paper's co-author's script (earasteh/ElectronicWedgeBrake).
pub const ROADS: [(&str, Tyre); 2] = [
    (
        "dry",
        Tyre {
            c1: 1.2801,
            c2: 23.99,
            c3: 0.52,
        },
    ),
    (
        "wet",
        Tyre {
            c1: 0.857,
            c2: 33.822,
            c3: 0.347,
        },
    ),
];

/// The vehicle's parameters (SI units).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct VehicleParameters {
    /// The quarter vehicle's mass [kg].
    pub mass: f64,
    /// The wheel's inertia [kg m²].
    pub inertia: f64,
    /// The wheel's rolling radius [m].
    pub radius: f64,
    pub tyre: Tyre,
    /// The speed taken as standstill [m/s].
    pub v_stop: f64,
    /// The longest integration sub-step [s].
    pub dt_max: f64,
}

impl Default for VehicleParameters {
    /// braking.py's vehicle (from the same script as the brake design): 400 kg on a wheel of
    /// 1.17 kg m² and 0.3 m, on dry asphalt; standstill below 0.1 m/s.
    fn default() -> Self {
        VehicleParameters {
            mass: 400.0,
            inertia: 1.17,
            radius: 0.3,
            tyre: ROADS[0].1,
            v_stop: 0.1,
            dt_max: 1e-4,
        }
    }
}

/// The braking manoeuvre of the QuarterVehicle FMU: the vehicle, its initial speed and the
/// driver's request, a ramp to `f_peak` from `t_brake` over `t_rise` (0: a step).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Manoeuvre {
    pub vehicle: VehicleParameters,
    /// The initial speed [m/s]; the wheel rolls freely.
    pub v0: f64,
    /// The request after the ramp [N].
    pub f_peak: f64,
    /// When the driver starts braking [s].
    pub t_brake: f64,
    /// The ramp time of the request [s].
    pub t_rise: f64,
}

impl Default for Manoeuvre {
    /// braking.py's manoeuvre: from 100 km/h, 8 kN requested over 0.3 s from the start.
    fn default() -> Self {
        Manoeuvre {
            vehicle: VehicleParameters::default(),
            v0: 100.0 / 3.6,
            f_peak: 8e3,
            t_brake: 0.0,
            t_rise: 0.3,
        }
    }
}

impl Manoeuvre {
    /// The driver's request at time t [N]: a ramp and hold.
    pub fn request(&self, t: f64) -> f64 {
        let since = t - self.t_brake;
        if since < 0.0 {
            0.0
        } else if self.t_rise > 0.0 {
            self.f_peak * (since / self.t_rise).min(1.0)
        } else {
            self.f_peak
        }
    }
}

/// The manoeuvre's settings, with their physical ranges: a passenger car's or a truck's
/// wheel on any of Burckhardt's roads, with room to spare; beyond them the manoeuvre
/// overflows or a step's work has no bound.
pub const MANOEUVRE: [Setting<Manoeuvre>; 12] = crate::settings::settings![
    vehicle.mass: "m", "kg", Range::Within(1.0, 1e5),
        "Quarter-vehicle mass (the load on this wheel)";
    vehicle.inertia: "J_w", "kg.m2", Range::Within(1e-3, 1e3),
        "Wheel inertia (with the brake disc)";
    vehicle.radius: "R_w", "m", Range::Within(0.05, 2.0), "Rolling radius of the wheel";
    vehicle.tyre.c1: "c1", "1", Range::Within(1e-2, 2.0),
        "Burckhardt tyre curve mu(s) = c1 (1 - exp(-c2 s)) - c3 s: c1 (dry asphalt; wet 0.857)";
    vehicle.tyre.c2: "c2", "1", Range::Within(1.0, 1e3),
        "Burckhardt tyre curve: c2 (dry asphalt; wet 33.822)";
    vehicle.tyre.c3: "c3", "1", Range::Within(0.0, 1.0),
        "Burckhardt tyre curve: c3 (dry asphalt; wet 0.347)";
    v0: "v0", "m/s", Range::Within(0.0, 100.0), "Initial speed (the wheel rolls freely)";
    vehicle.v_stop: "v_stop", "m/s", Range::Within(MIN_V_STOP, 1.0),
        "Speed taken as standstill: the stop is located where v reaches it";
    vehicle.dt_max: "dt_max", "s", Range::Within(1e-7, 1e-2),
        "Longest integration sub-step (RK4; shorter at low speed, where the slip is fast)";
    f_peak: "F_peak", "N", Range::Within(0.0, 1e6),
        "The driver's brake request after the ramp (output F_req)";
    t_brake: "t_brake", "s", Range::Within(0.0, 1e6), "When the driver starts braking";
    t_rise: "t_rise", "s", Range::Within(0.0, 1e3), "Ramp time of the request (0: a step)";
];

/// The most sub-steps one step may take: a bound on the work of one call.
pub const MAX_SUBSTEPS: u64 = 10_000_000;

/// The lowest standstill speed [m/s]: the slip's rate grows as 1/v, so the sub-steps of the
/// last approach grow as 1/v_stop (about 4,000 per millisecond at 1 cm/s on dry asphalt,
/// 3.7e7 at 1 um/s).
pub const MIN_V_STOP: f64 = 1e-2;

/// Why a step was refused; the vehicle is unchanged.
#[derive(Clone, Debug, PartialEq)]
pub enum VehicleError {
    /// The step needs more than [`MAX_SUBSTEPS`] sub-steps; `slip_bound` when the slip's rate
    /// (at v_stop), not dt_max, sets their length.
    TooLong {
        h: f64,
        substeps: f64,
        slip_bound: bool,
    },
    /// The step's result is not finite (parameters beyond any vehicle).
    NotFinite { h: f64 },
    /// The brake torque is negative or not finite.
    Torque(f64),
}

impl std::fmt::Display for VehicleError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            VehicleError::TooLong {
                h,
                substeps,
                slip_bound,
            } => write!(
                f,
                "a step of {h:?} s needs {substeps:e} integration sub-steps, more than \
                 {MAX_SUBSTEPS}: use shorter steps or {}",
                if *slip_bound {
                    "a larger v_stop (the slip's rate near standstill sets the sub-steps)"
                } else {
                    "a longer dt_max"
                }
            ),
            VehicleError::NotFinite { h } => write!(
                f,
                "the vehicle's state after a step of {h:?} s is not finite: its parameters are \
                 beyond any vehicle (see their ranges)"
            ),
            VehicleError::Torque(t) => write!(
                f,
                "T_b = {t:?} N m is not allowed: the brake torque is a finite magnitude >= 0 \
                 (it acts against the wheel's rotation)"
            ),
        }
    }
}

/// The state: speed, wheel speed, distance, and whether (and when) it stopped.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct QuarterVehicle {
    p: VehicleParameters,
    v: f64,
    omega: f64,
    distance: f64,
    /// Time since the start [s].
    elapsed: f64,
    /// When it stopped, since the start [s].
    stopped_after: Option<f64>,
}

/// (v, ω, distance) and their rates.
type State = [f64; 3];

impl QuarterVehicle {
    /// Rolling freely at v0 (no slip), at distance 0.
    pub fn new(p: VehicleParameters, v0: f64) -> QuarterVehicle {
        let mut vehicle = QuarterVehicle {
            p,
            v: v0,
            omega: v0 / p.radius,
            distance: 0.0,
            elapsed: 0.0,
            stopped_after: None,
        };
        if v0 <= p.v_stop {
            vehicle.stand(0.0);
        }
        vehicle
    }

    pub fn speed(&self) -> f64 {
        self.v
    }

    pub fn wheel_speed(&self) -> f64 {
        self.omega
    }

    pub fn distance(&self) -> f64 {
        self.distance
    }

    /// The time since the start [s].
    pub fn elapsed(&self) -> f64 {
        self.elapsed
    }

    /// When it stopped, measured from the start.
    pub fn stopped_after(&self) -> Option<f64> {
        self.stopped_after
    }

    /// The wheel slip s = (v - ω R)/v in [0, 1] (0 at standstill).
    pub fn slip(&self) -> f64 {
        slip_of(&self.p, self.v, self.omega)
    }

    /// The longitudinal tyre force F_x [N] (positive: decelerating).
    pub fn tyre_force(&self) -> f64 {
        tyre_force(&self.p, self.v, self.omega)
    }

    fn stand(&mut self, after: f64) {
        self.v = 0.0;
        self.omega = 0.0;
        self.stopped_after = Some(after);
    }

    /// Advances over h with the brake torque T_b held. On error nothing changes.
    pub fn advance(&mut self, torque: f64, h: f64) -> Result<(), VehicleError> {
        if !(torque.is_finite() && torque >= 0.0) {
            return Err(VehicleError::Torque(torque));
        }
        if self.stopped_after.is_some() {
            self.elapsed += h;
            return Ok(());
        }
        let p = self.p;
        // The slip's fastest rate within the step is at the lowest speed it can reach: the
        // deceleration is at most c_1 g.
        let lowest = (self.v - p.tyre.c1 * G * h).max(p.v_stop);
        let rate = p.mass * G * p.radius * p.radius * p.tyre.c1 * p.tyre.c2 / (p.inertia * lowest);
        let dt = p.dt_max.min(0.25 / rate);
        let substeps = (h / dt).ceil();
        if substeps.is_nan() || substeps > MAX_SUBSTEPS as f64 {
            return Err(VehicleError::TooLong {
                h,
                substeps,
                slip_bound: dt < p.dt_max,
            });
        }
        let n = (substeps as u64).max(1);
        let dt = h / n as f64;
        let mut x: State = [self.v, self.omega, 0.0];
        for k in 0..n {
            let next = rk4(&p, torque, x, dt);
            if next[0] <= p.v_stop {
                // Locate v = v_stop within the sub-step by the secant method on the RK4
                // step's length (v falls monotonically there), to 1e-12 m/s.
                let tau = stop_within(&p, torque, x, dt);
                let at = rk4(&p, torque, x, tau);
                if !(self.distance + at[2]).is_finite() {
                    return Err(VehicleError::NotFinite { h });
                }
                self.distance += at[2];
                self.stand(self.elapsed + k as f64 * dt + tau);
                self.elapsed += h;
                return Ok(());
            }
            x = next;
        }
        if !(x.iter().all(|x| x.is_finite()) && (self.distance + x[2]).is_finite()) {
            return Err(VehicleError::NotFinite { h });
        }
        self.v = x[0];
        self.omega = x[1];
        self.distance += x[2];
        self.elapsed += h;
        Ok(())
    }

    /// The state as numbers: v, ω, distance, elapsed time, the stop time (or -1).
    pub fn save(&self) -> [f64; 5] {
        [
            self.v,
            self.omega,
            self.distance,
            self.elapsed,
            self.stopped_after.unwrap_or(-1.0),
        ]
    }

    /// Restores a state from `save`, refusing one no run can reach.
    pub fn restore(&mut self, saved: &[f64]) -> Result<(), String> {
        let &[v, omega, distance, elapsed, stop] = saved else {
            return Err(format!(
                "the vehicle's saved state has {} numbers; it has 5 (v, omega_wheel, \
                 distance, time, stop time)",
                saved.len()
            ));
        };
        for (name, x) in [
            ("v", v),
            ("omega_wheel", omega),
            ("distance", distance),
            ("time", elapsed),
        ] {
            if !(x.is_finite() && x >= 0.0) {
                return Err(format!(
                    "the vehicle's saved {name} = {x:?} is not allowed: it must be a finite \
                     number >= 0"
                ));
            }
        }
        let stopped_after = if stop == -1.0 {
            None
        } else if stop.is_finite() && (0.0..=elapsed).contains(&stop) && v == 0.0 && omega == 0.0 {
            Some(stop)
        } else {
            return Err(format!(
                "the vehicle's saved stop time {stop:?} is not allowed: -1 (moving), or a time \
                 in [0, {elapsed}] with v = omega_wheel = 0"
            ));
        };
        self.v = v;
        self.omega = omega;
        self.distance = distance;
        self.elapsed = elapsed;
        self.stopped_after = stopped_after;
        Ok(())
    }
}

fn slip_of(p: &VehicleParameters, v: f64, omega: f64) -> f64 {
    if v <= 0.0 {
        0.0
    } else {
        ((v - omega * p.radius) / v).clamp(0.0, 1.0)
    }
}

fn tyre_force(p: &VehicleParameters, v: f64, omega: f64) -> f64 {
    if v <= 0.0 {
        0.0
    } else {
        p.tyre.friction(slip_of(p, v, omega)) * p.mass * G
    }
}

/// The rates of (v, ω, distance); the wheel does not turn backwards: locked (ω = 0), it
/// stays locked while the brake torque exceeds the tyre's.
fn rates(p: &VehicleParameters, torque: f64, x: State) -> State {
    let (v, omega) = (x[0].max(0.0), x[1].max(0.0));
    let fx = tyre_force(p, v, omega);
    let mut dw = (fx * p.radius - torque) / p.inertia;
    if omega <= 0.0 && dw < 0.0 {
        dw = 0.0;
    }
    [-fx / p.mass, dw, v]
}

/// One classical Runge-Kutta step of length dt (ω kept >= 0).
fn rk4(p: &VehicleParameters, torque: f64, x: State, dt: f64) -> State {
    let along = |a: State, k: State, f: f64| [a[0] + f * k[0], a[1] + f * k[1], a[2] + f * k[2]];
    let k1 = rates(p, torque, x);
    let k2 = rates(p, torque, along(x, k1, 0.5 * dt));
    let k3 = rates(p, torque, along(x, k2, 0.5 * dt));
    let k4 = rates(p, torque, along(x, k3, dt));
    let mut y = [0.0; 3];
    for i in 0..3 {
        y[i] = x[i] + dt / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
    }
    y[1] = y[1].max(0.0);
    y
}

/// The length tau in (0, dt] of the RK4 step from x that ends at v = v_stop.
fn stop_within(p: &VehicleParameters, torque: f64, x: State, dt: f64) -> f64 {
    let miss = |tau: f64| rk4(p, torque, x, tau)[0] - p.v_stop;
    let (mut a, mut fa, mut b, mut fb) = (0.0, x[0] - p.v_stop, dt, miss(dt));
    // Regula falsi with the Illinois rule: at most 60 iterations.
    for _ in 0..60 {
        if fa - fb == 0.0 || fb.abs() <= 1e-12 {
            break;
        }
        let c = b - fb * (b - a) / (fb - fa);
        let fc = miss(c);
        if fc.signum() == fb.signum() {
            fa *= 0.5;
        } else {
            (a, fa) = (b, fb);
        }
        (b, fb) = (c, fc);
    }
    b.clamp(0.0, dt)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_locked_wheel_stays_locked_and_slides_to_a_stop() {
        // A torque far above the tyre's: the wheel locks, the vehicle slides at mu(1) g.
        let p = VehicleParameters::default();
        let mut car = QuarterVehicle::new(p, 10.0);
        car.advance(1e5, 0.05).unwrap();
        assert_eq!(car.wheel_speed(), 0.0);
        assert_eq!(car.slip(), 1.0);
        let a = p.tyre.friction(1.0) * G;
        let v1 = car.speed();
        car.advance(1e5, 0.1).unwrap();
        assert!(
            (v1 - car.speed() - a * 0.1).abs() < 1e-9,
            "{}",
            v1 - car.speed()
        );
    }

    #[test]
    fn the_stop_is_located_and_the_vehicle_then_stands() {
        let p = VehicleParameters::default();
        let mut car = QuarterVehicle::new(p, 1.0);
        for _ in 0..2000 {
            car.advance(1e5, 1e-3).unwrap();
        }
        let after = car.stopped_after().expect("stopped");
        // Sliding from 1 m/s at mu(1) g to v_stop: time and distance in closed form.
        let a = p.tyre.friction(1.0) * G;
        let slide = |v: f64| (1.0 - v) / a;
        assert!(
            after > slide(p.v_stop) - 0.01 && after < slide(p.v_stop),
            "{after}"
        );
        let d = (1.0 - p.v_stop * p.v_stop) / (2.0 * a);
        assert!(
            (car.distance() - d).abs() < 2e-3 * d,
            "{} {d}",
            car.distance()
        );
        assert_eq!((car.speed(), car.wheel_speed()), (0.0, 0.0));
    }

    #[test]
    fn a_saved_state_out_of_reach_is_refused() {
        let mut car = QuarterVehicle::new(VehicleParameters::default(), 20.0);
        for bad in [
            [f64::NAN, 0.0, 0.0, 0.0, -1.0],
            [-1.0, 0.0, 0.0, 0.0, -1.0],
            [1.0, 1.0, 0.0, 1.0, 0.5],
            [0.0, 0.0, 0.0, 1.0, 2.0],
        ] {
            assert!(car.restore(&bad).is_err(), "{bad:?}");
        }
        assert!(car.restore(&[0.0, 0.0, 12.0, 3.0, 2.5]).is_ok());
        assert_eq!(car.save(), [0.0, 0.0, 12.0, 3.0, 2.5]);
    }
}
