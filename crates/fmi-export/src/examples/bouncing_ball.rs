//! A ball dropped from 1 m that bounces off the floor: the Reference-FMUs' `BouncingBall`.

use super::{facts, real, saved_value, time};
use crate::model::{
    DiscreteUpdate, Model, ModelError, ModelExchange, ModelExchangeCalls, ModelResult,
};
use crate::state::Interface;
use crate::values::{InputRates, RealVariable, Values};
use crate::variables::{
    Causality, FmuInfo, Kind, Unit, Value, ValueReference, Variability, Variable,
};

/// The rebound speed below which the ball stays at rest [m/s] (the variable v_min).
pub const V_MIN: f64 = 0.1;

/// The most impacts one step may hold: each flight but the last lasts at least
/// 2 V_MIN / |g|, so a longer step at e = 1 would be a long loop; it is refused instead.
const MAX_IMPACTS_PER_STEP: usize = 100_000;

/// The band below the floor in which a ball that has just bounced does not count as crossing
/// it (the Reference-FMUs' hysteresis of the event indicator) [m].
const EVENT_EPSILON: f64 = 1e-10;

// The value references of the Reference-FMUs.
const H: ValueReference = ValueReference(1);
const DER_H: ValueReference = ValueReference(2);
const V: ValueReference = ValueReference(3);
const DER_V: ValueReference = ValueReference(4);
const G: ValueReference = ValueReference(5);
const V_MIN_VR: ValueReference = ValueReference(7);

/// h'' = g in free flight; at an impact (h = 0 falling) v becomes -e v, and the ball stays
/// at rest once it would rebound slower than v_min.
///
/// Co-Simulation steps the flight in closed form from the last impact (h = h_0 + v_0 s +
/// g s^2 / 2, s the time since it), each impact at its exact time: inside a step (FMI 2.0,
/// FMI 3.0 without Event Mode), or by returning early at it, the rebound then made in Event
/// Mode (FMI 3.0 with Event Mode and early return). Model Exchange gives h' = v, v' = g and
/// the event indicator h to the importer's integrator, and makes the rebound in Event Mode.
#[derive(Clone, Debug)]
pub struct BouncingBall {
    h: RealVariable,
    v: RealVariable,
    g: RealVariable,
    e: RealVariable,
    /// The flight since (t_0, h_0, v_0): an impact, or the start.
    t_0: f64,
    h_0: f64,
    v_0: f64,
    /// Whether the ball is at rest on the floor (for good).
    resting: bool,
    /// The end of the last step.
    now: f64,
}

/// The time from (h, v) to the floor under g < 0: the positive root of h + v s + g s^2/2,
/// in the form that does not cancel; 0 for a ball on or below the floor that falls.
fn time_to_floor(h: f64, v: f64, g: f64) -> f64 {
    let root = (v * v - 2.0 * g * h.max(0.0)).sqrt();
    if v >= 0.0 {
        (v + root) / -g
    } else {
        2.0 * h.max(0.0) / (root - v)
    }
}

impl BouncingBall {
    fn height(&self, g: f64, t: f64) -> f64 {
        if self.resting {
            return 0.0;
        }
        let s = t - self.t_0;
        self.h_0 + self.v_0 * s + 0.5 * g * s * s
    }

    fn speed(&self, g: f64, t: f64) -> f64 {
        if self.resting {
            return 0.0;
        }
        self.v_0 + g * (t - self.t_0)
    }

    /// The time of the next impact, if the ball flies.
    fn next_impact(&self, g: f64) -> Option<f64> {
        (!self.resting).then(|| self.t_0 + time_to_floor(self.h_0, self.v_0, g))
    }

    /// The rebound at the impact at `t`: v becomes -e v, or the ball comes to rest.
    fn rebound(&mut self, g: f64, e: f64, t: f64) {
        let v = -e * self.speed(g, t);
        (self.t_0, self.h_0, self.v_0) = (t, 0.0, v);
        if v < V_MIN {
            self.resting = true;
            self.v_0 = 0.0;
        }
    }

    /// Flies to `end`, rebounding at every impact up to it (one at `end` too); with
    /// `stop_inside`, stops at the first impact strictly before `end` and after `from`,
    /// before its rebound, and returns its time.
    fn fly(&mut self, values: &Values, from: f64, end: f64, stop_inside: bool) -> ModelResult<f64> {
        let (g, e) = (values.real(self.g), values.real(self.e));
        for _ in 0..MAX_IMPACTS_PER_STEP {
            match self.next_impact(g) {
                Some(t) if t > from && t < end && stop_inside => {
                    self.now = t;
                    return Ok(t);
                }
                Some(t) if t <= end => self.rebound(g, e, t),
                _ => {
                    self.now = end;
                    return Ok(end);
                }
            }
        }
        Err(ModelError::Discard(format!(
            "the step to t = {end:?} s holds more than {MAX_IMPACTS_PER_STEP} impacts \
             (e = {e:?}): take shorter steps"
        )))
    }
}

impl Model for BouncingBall {
    const MODEL_EXCHANGE: Option<ModelExchangeCalls<Self>> = Some(ModelExchangeCalls::of());

    fn info() -> FmuInfo {
        let restitution = Kind::Real {
            unit: "1",
            display_unit: None,
            min: Some(0.5),
            max: Some(1.0),
        };
        let unit = |name, base| Unit {
            name,
            base,
            display: vec![],
        };
        facts(
            "BouncingBall",
            *b"BOUNCEB\0",
            "This model calculates the trajectory, over time, of a ball dropped from a height \
             of 1 m",
        )
        .variables(vec![
            time(),
            Variable::state("h", real("m"), 1.0).described("Position of the ball"),
            Variable::derivative_of("der(h)", real("m/s"), H).described("Derivative of h"),
            Variable::state("v", real("m/s"), 0.0).described("Velocity of the ball"),
            Variable::derivative_of("der(v)", real("m/s2"), V).described("Derivative of v"),
            Variable::parameter("g", real("m/s2"), Value::Real(-9.81))
                .described("Gravity acting on the ball"),
            Variable::parameter("e", restitution, Value::Real(0.7))
                .with_variability(Variability::Tunable)
                .described("Coefficient of restitution"),
            Variable {
                start: Some(Value::Real(V_MIN)),
                ..Variable::new(
                    "v_min",
                    Causality::Local,
                    Variability::Constant,
                    real("m/s"),
                )
            }
            .described("Velocity below which the ball stops bouncing"),
            Variable::new("z", Causality::Local, Variability::Continuous, real("m"))
                .described("The event indicator: the height, crossing 0 at an impact")
                .fmi3_only(),
        ])
        .units(vec![
            unit("1", [0; 8]),
            unit("m", [0, 1, 0, 0, 0, 0, 0, 0]),
            unit("m/s", [0, 1, -1, 0, 0, 0, 0, 0]),
            unit("m/s2", [0, 1, -2, 0, 0, 0, 0, 0]),
            unit("s", [0, 0, 1, 0, 0, 0, 0, 0]),
        ])
        .default_experiment(0.0, 3.0, 1e-2)
        .states(vec![H, V])
        .event_indicators(1)
        .output_dependencies(vec![(H, vec![]), (V, vec![])])
        .derivative_dependencies(vec![(DER_H, vec![V]), (DER_V, vec![])])
        .initial_dependencies(vec![(DER_H, Some(vec![V])), (DER_V, Some(vec![G]))])
        .build()
    }

    fn check(info: &FmuInfo, values: &Values) -> ModelResult<Vec<String>> {
        let (h, v, g) = (
            values.real(info.real("h")?),
            values.real(info.real("v")?),
            values.real(info.real("g")?),
        );
        if !(g < 0.0 && g.is_finite()) {
            return Err(format!(
                "g = {g:?} m/s2 is not allowed: it must be finite and < 0 (the ball falls)"
            )
            .into());
        }
        if !v.is_finite() {
            return Err(format!("v = {v:?} m/s is not allowed: it must be finite").into());
        }
        if !(h >= 0.0 && h.is_finite()) {
            return Err(format!(
                "h = {h:?} m is not allowed: it must be finite and >= 0 (above the floor)"
            )
            .into());
        }
        Ok(vec![])
    }

    fn new(info: &FmuInfo, values: &Values) -> ModelResult<Self> {
        let (h, v) = (info.real("h")?, info.real("v")?);
        Ok(BouncingBall {
            h,
            v,
            g: info.real("g")?,
            e: info.real("e")?,
            t_0: 0.0,
            h_0: values.real(h),
            v_0: values.real(v),
            resting: false,
            now: 0.0,
        })
    }

    fn start(&mut self, _: &Values, time: f64) -> ModelResult<()> {
        self.t_0 = time;
        self.now = time;
        Ok(())
    }

    fn do_step(&mut self, values: &Values, _: &InputRates, t: f64, h: f64) -> ModelResult<()> {
        let mut ball = self.clone();
        ball.fly(values, t, t + h, false)?;
        *self = ball;
        Ok(())
    }

    fn step_to_event(
        &mut self,
        values: &Values,
        _: &InputRates,
        t: f64,
        h: f64,
    ) -> ModelResult<f64> {
        let mut ball = self.clone();
        let reached = ball.fly(values, t, t + h, true)?;
        *self = ball;
        Ok(if reached < t + h { reached - t } else { h })
    }

    fn update_at_event(&mut self, values: &Values, time: f64) -> ModelResult<Option<f64>> {
        let g = values.real(self.g);
        if self.next_impact(g).is_some_and(|t| t <= time) {
            self.rebound(g, values.real(self.e), time);
        }
        Ok(None)
    }

    fn retune(&mut self, _: &FmuInfo, _: &Values) -> ModelResult<()> {
        Ok(())
    }

    fn output(&self, vr: ValueReference, values: &Values) -> f64 {
        let g = values.real(self.g);
        match vr {
            H => self.height(g, self.now),
            V | DER_H => self.speed(g, self.now),
            DER_V if self.resting => 0.0,
            DER_V => g,
            V_MIN_VR => V_MIN,
            _ => self.height(g, self.now),
        }
    }

    fn output_derivative(&self, vr: ValueReference, values: &Values, _: &InputRates) -> f64 {
        match vr {
            H => self.output(DER_H, values),
            _ => self.output(DER_V, values),
        }
    }

    fn save(&self) -> Vec<f64> {
        vec![
            self.t_0,
            self.h_0,
            self.v_0,
            f64::from(u8::from(self.resting)),
            self.now,
        ]
    }

    fn restore(
        info: &FmuInfo,
        values: &Values,
        saved: &[f64],
        _: Interface,
        _: f64,
    ) -> ModelResult<Self> {
        let mut ball = Self::new(info, values)?;
        ball.t_0 = saved_value(saved, 0, "time of the last impact")?;
        ball.h_0 = saved_value(saved, 1, "height at it")?;
        ball.v_0 = saved_value(saved, 2, "speed after it")?;
        ball.resting = match saved_value(saved, 3, "rest flag")? {
            0.0 => false,
            1.0 => true,
            other => return Err(format!("the saved rest flag {other} is not 0 or 1").into()),
        };
        ball.now = saved_value(saved, 4, "time")?;
        Ok(ball)
    }

    fn initial_values(&self, _: &Values) -> Vec<(ValueReference, Value)> {
        vec![(H, Value::Real(self.h_0)), (V, Value::Real(self.v_0))]
    }
}

impl ModelExchange for BouncingBall {
    fn continuous(&self, vr: ValueReference, values: &Values) -> f64 {
        let (h, v) = (values.real(self.h), values.real(self.v));
        match vr {
            H => h,
            V | DER_H => v,
            DER_V if self.resting => 0.0,
            DER_V => values.real(self.g),
            V_MIN_VR => V_MIN,
            _ => {
                let mut z = [0.0];
                self.event_indicators(values, &mut z);
                z[0]
            }
        }
    }

    fn continuous_partial(
        &self,
        unknown: ValueReference,
        known: ValueReference,
        _: &Values,
    ) -> f64 {
        f64::from(u8::from(
            unknown == known || (unknown == DER_H && known == V),
        ))
    }

    /// h, except just below the floor after a rebound (the Reference-FMUs' hysteresis).
    fn event_indicators(&self, values: &Values, out: &mut [f64]) {
        let (h, v) = (values.real(self.h), values.real(self.v));
        if let Some(z) = out.first_mut() {
            *z = if h > -EVENT_EPSILON && h <= 0.0 && v > 0.0 {
                -EVENT_EPSILON
            } else {
                h
            };
        }
    }

    fn update_discrete(&mut self, values: &Values, time: f64) -> DiscreteUpdate {
        let (h, v) = (values.real(self.h), values.real(self.v));
        if self.resting || !(h <= 0.0 && v < 0.0) {
            return DiscreteUpdate::default();
        }
        let rebound = -values.real(self.e) * v;
        let v_after = if rebound < V_MIN {
            self.resting = true;
            0.0
        } else {
            rebound
        };
        (self.t_0, self.h_0, self.v_0, self.now) = (time, 0.0, v_after, time);
        DiscreteUpdate {
            next_time_event: None,
            // Just above the floor, so that the indicator does not cross again at once.
            continuous_states: Some(vec![f64::MIN_POSITIVE, v_after]),
        }
    }
}
