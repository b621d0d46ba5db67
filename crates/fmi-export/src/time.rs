//! The instance's clock: how far a time may lie from another and still be taken as it, and
//! how far past stopTime an instance may go.

use crate::state::Interface;

/// The instance's time may differ from the master's communication point by this many
/// rounding units of the time (plus 1e-9 of the step) and still be taken as the same point.
pub const TIME_ULPS: f64 = 16.0;

/// How far a time may lie from a reference time `t` and still be taken as it: rounding of
/// the time (TIME_ULPS units of it) plus 1e-9 of the step `h`.
pub(crate) fn time_tolerance(t: f64, h: f64) -> f64 {
    TIME_ULPS * f64::EPSILON * t.abs() + 1e-9 * h
}

/// The stopTime of fmi2SetupExperiment, with the startTime it was set with.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StopTime {
    /// The stop time \[s\].
    pub stop: f64,
    /// The start time \[s\] it was set with.
    pub start: f64,
}

/// How far past stopTime a Model Exchange importer may evaluate, as a share of the
/// experiment: an integrator may step beyond its last output point and interpolate back
/// (CVODE in CV_NORMAL mode, as fmpy calls it, with steps of at most 1/50 of the experiment).
pub const ME_STOP_MARGIN: f64 = 0.05;

impl StopTime {
    /// The latest time an instance of `interface` may reach: stopTime with rounding in
    /// Co-Simulation, plus the integrator's margin in Model Exchange.
    pub fn limit(self, interface: Interface, h: f64) -> f64 {
        let rounding = self.stop + time_tolerance(self.stop, h);
        match interface {
            Interface::CoSimulation => rounding,
            Interface::ModelExchange => rounding + ME_STOP_MARGIN * (self.stop - self.start),
        }
    }
}
