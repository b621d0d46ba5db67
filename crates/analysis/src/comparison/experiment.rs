//! The experiment of a comparison: its input, fmpy's schedule of communication points, and
//! the noise input's generator.

use super::*;

/// The input the models are driven with.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum InputKind {
    /// V from t = 0.
    Step,
    /// V sin(2 pi (f0 t + (f1 - f0) t^2 / (2 T))), 0.1 to 20 Hz, sampled at the steps.
    Chirp,
    /// Levels uniform in [-V, V] held 0.1 s each, from SplitMix64 seeded with `seed`.
    Random { seed: u64 },
}

impl InputKind {
    pub fn name(self) -> &'static str {
        match self {
            InputKind::Step => "step",
            InputKind::Chirp => "chirp",
            InputKind::Random { .. } => "random",
        }
    }
}

/// What the comparison runs and how it judges: compare_roms.py's options.
#[derive(Clone, Debug, PartialEq)]
pub struct Experiment {
    pub input: InputKind,
    /// Input amplitude [V].
    pub voltage: f64,
    /// Simulated time [s].
    pub duration: f64,
    /// Communication step [s].
    pub step: f64,
    /// Largest acceptable RMSE of F_c, in % of the benchmark's peak.
    pub tolerance_pct: f64,
    /// Frequency [rad/s] up to which the Bode magnitude must stay within 1 dB.
    pub bandwidth: f64,
    /// The models compared, the benchmark first.
    pub models: Vec<ModelId>,
    /// How many frequencies, log-spaced from 1e-2 to 1e6 rad/s.
    pub frequencies: usize,
    /// Whether the comparison keeps the frequency responses for its report (`--responses`).
    pub keep_responses: bool,
}

impl Default for Experiment {
    fn default() -> Self {
        Experiment {
            input: InputKind::Step,
            voltage: 12.0,
            duration: 2.0,
            step: 1e-3,
            tolerance_pct: 1.0,
            bandwidth: 1e3,
            models: ModelId::ALL.to_vec(),
            frequencies: FREQUENCIES,
            keep_responses: false,
        }
    }
}

/// One communication step of a schedule.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CommunicationStep {
    /// Its start time [s].
    pub start: f64,
    /// Its length [s].
    pub length: f64,
    /// The input value held over it.
    pub input: f64,
}

impl Experiment {
    /// Checks the options; an error names the offending value (compare_roms.py's messages).
    pub fn check(&self) -> Result<(), String> {
        for (name, v, positive) in [
            ("voltage", self.voltage, false),
            ("duration", self.duration, true),
            ("step", self.step, true),
            ("tolerance-pct", self.tolerance_pct, true),
        ] {
            if !v.is_finite() || (positive && v <= 0.0) {
                return Err(format!(
                    "--{name} = {v:?} is not allowed: it must be a finite number{}",
                    if positive { " > 0" } else { "" }
                ));
            }
        }
        if self.step > self.duration {
            return Err(format!(
                "--step = {:?} s is longer than --duration = {:?} s",
                self.step, self.duration
            ));
        }
        if self.duration / self.step > MAX_STEPS {
            return Err(format!(
                "--duration / --step = {:.3e} steps: at most 1e7",
                self.duration / self.step
            ));
        }
        if !(2..=MAX_FREQUENCIES).contains(&self.frequencies) {
            return Err(format!(
                "--frequencies = {} is not allowed: it must be an integer from 2 to \
                 {MAX_FREQUENCIES}",
                self.frequencies
            ));
        }
        // The deviation is checked on the grid: a bandwidth beyond it would be reported as
        // met without a frequency checked there.
        let (lowest, highest) = FREQUENCY_RANGE;
        if !(self.bandwidth.is_finite() && (lowest..=highest).contains(&self.bandwidth)) {
            return Err(format!(
                "--bandwidth = {:?} rad/s is not allowed: it must lie within the frequency \
                 grid, {lowest:e} to {highest:e} rad/s",
                self.bandwidth
            ));
        }
        if self.models.len() < 2 {
            return Err(
                "--models names no model to compare with the benchmark: give one \
                        or more of EwbRom1 ... EwbRom6 (or leave --models out for all)"
                    .into(),
            );
        }
        if self.models.first() != Some(&ModelId::Benchmark) {
            return Err("the benchmark must be the first model compared".into());
        }
        Ok(())
    }

    /// The input as a table of (time, value) with repeated times at jumps, as compare_roms.py
    /// gives it to fmpy.
    fn table(&self) -> Vec<(f64, f64)> {
        let (t_end, v) = (self.duration, self.voltage);
        match self.input {
            InputKind::Step => vec![(0.0, v), (t_end, v)],
            InputKind::Chirp => {
                let n = (t_end / self.step).round() as usize;
                let (f0, f1) = (0.1, 20.0);
                (0..=n)
                    .map(|k| {
                        let t = k as f64 * self.step;
                        let phase = f0 * t + (f1 - f0) * t * t / (2.0 * t_end);
                        (t, v * libm::sin(2.0 * std::f64::consts::PI * phase))
                    })
                    .collect()
            }
            InputKind::Random { seed } => {
                // numpy's arange(0, t_end, 0.1): ceil(t_end / 0.1) edges k 0.1.
                let edges = (t_end / 0.1).ceil() as usize;
                let mut rng = SplitMix64(seed);
                let a = v.abs();
                let levels: Vec<f64> = (0..edges).map(|_| -a + 2.0 * a * rng.unit()).collect();
                let mut table = Vec::with_capacity(2 * edges + 1);
                for (k, &level) in levels.iter().enumerate() {
                    let t = k as f64 * 0.1;
                    if k > 0 {
                        table.push((t, levels[k - 1]));
                    }
                    table.push((t, level));
                }
                table.push((t_end, levels.last().copied().unwrap_or(0.0)));
                table
            }
        }
    }

    /// The communication steps as fmpy's `simulate_fmu`
    /// makes them for an FMU that handles variable steps: the regular points k h, cut at
    /// the input's jumps and at the stop time, with the value its `Input.interpolate` gives
    /// after an event.
    pub fn schedule(&self) -> Vec<CommunicationStep> {
        let table = self.table();
        let times: Vec<f64> = table.iter().map(|&(t, _)| t).collect();
        let events: Vec<f64> = times
            .windows(2)
            .filter(|p| p[0] == p[1])
            .map(|p| p[0])
            .collect();
        let (t_end, h) = (self.duration, self.step);
        let mut steps = Vec::with_capacity((t_end / h).ceil() as usize + events.len() + 1);
        let (mut time, mut n_steps, mut upcoming) = (0.0_f64, 0_u64, 0_usize);
        while !(time > t_end || isclose(time, t_end)) && (steps.len() as f64) <= 2.0 * MAX_STEPS {
            let next_regular = (n_steps + 1) as f64 * h;
            let mut next = next_regular;
            // fmpy's Input.nextEvent: the first event after `time` (time only grows).
            while upcoming < events.len()
                && (events[upcoming] <= time || isclose(events[upcoming], time))
            {
                upcoming += 1;
            }
            let event = events.get(upcoming).copied().unwrap_or(f64::INFINITY);
            if next > event && !isclose(next, event) {
                next = event;
            }
            if next > t_end && !isclose(next, t_end) {
                next = t_end;
            }
            steps.push(CommunicationStep {
                start: time,
                length: next - time,
                input: interpolate(&table, time),
            });
            time = next;
            if isclose(time, next_regular) {
                n_steps += 1;
            }
        }
        steps
    }
}

/// Python's math.isclose with its defaults (relative tolerance 1e-9), which fmpy uses.
fn isclose(a: f64, b: f64) -> bool {
    a == b || (a - b).abs() <= 1e-9 * a.abs().max(b.abs())
}

/// The value fmpy's `Input.interpolate` gives at `time` (continuous, after an event).
fn interpolate(table: &[(f64, f64)], time: f64) -> f64 {
    let n = table.len();
    // numpy's searchsorted (left): the first index with t >= time.
    let mut i0 = table.partition_point(|&(t, _)| t < time);
    if i0 == 0 {
        return table[0].1;
    }
    if i0 == n {
        return table[n - 1].1;
    }
    if isclose(time, table[i0].0) && i0 < n - 1 && isclose(table[i0].0, table[i0 + 1].0) {
        while i0 < n - 1 && isclose(table[i0].0, table[i0 + 1].0) {
            i0 += 1;
        }
        return table[i0].1;
    }
    let ((t0, v0), (t1, v1)) = (table[i0 - 1], table[i0]);
    let w0 = (t1 - time) / (t1 - t0);
    let w1 = 1.0 - w0;
    w0 * v0 + w1 * v1
}

/// SplitMix64 (Steele, Lea and Flood 2014): the random input's generator, small enough to be
/// the same in Rust and Python (compare_roms.py).
pub(super) struct SplitMix64(pub(super) u64);

impl SplitMix64 {
    pub(super) fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in [0, 1): the top 53 bits.
    fn unit(&mut self) -> f64 {
        (self.next() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }
}
