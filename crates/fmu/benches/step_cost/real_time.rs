//! The real-time figures of issues 26 and 33: the worst step at a fixed step size after the
//! first, at a step size that changes every step and in force mode at an h that does not fit
//! T_ctrl, the first step at a new or a declared step size, and the heap of an instance
//! before and after it.

use super::Api;
use ewb::ModelId;
use ewb::fmi::sys::*;
use ewb_test_support::heap::heap_in_use;
use std::time::Instant;

/// How a run commands the brake.
#[derive(Clone, Copy)]
pub enum Drive {
    /// A bang-bang master on X_w (+-12 V, switching at +-0.05 mm): lift-off and re-contact
    /// in a limit cycle, as in tests/real_time/scenarios.rs.
    Voltage,
    /// control = force, x_gap = 0.1 mm, F_req 4 kN and 0 in turns of 0.7 s.
    Force,
}

/// How a run's master takes its steps.
#[derive(Clone, Copy)]
pub struct Steps {
    /// The nominal step size [s].
    pub h: f64,
    /// Whether each step's size changes: h (0.5 + frac(k phi)), phi the golden ratio, as in
    /// tests/real_time/scenarios.rs (`Clock::Changing`); t += that.
    pub changing: bool,
    /// Whether the importer declares h (`prepared_step_size`) before initialisation.
    pub declared: bool,
}

impl Steps {
    pub fn fixed(h: f64) -> Steps {
        Steps {
            h,
            changing: false,
            declared: false,
        }
    }
}

/// Per step of one run, ns; and the number of contact switches seen (sign changes of X_w).
fn run(api: &Api, id: ModelId, drive: Drive, how: Steps, steps: usize) -> (Vec<f64>, u64) {
    let info = ewb::brake_fmu::info(id);
    let vr = |name| info.value_reference(name).unwrap().0;
    let force = matches!(drive, Drive::Force);
    let c = api.start_configured(
        &[("control", if force { 2 } else { 1 })],
        &[
            ("x_gap", if force { 1e-4 } else { 0.0 }),
            ("prepared_step_size", if how.declared { how.h } else { 0.0 }),
        ],
    );
    let (input, x_w, f_c) = (
        vr(if force { "F_req" } else { "V_m" }),
        vr("X_w"),
        vr("F_c"),
    );
    let outputs = [f_c, x_w];
    let mut times = Vec::with_capacity(steps);
    let (mut last_x, mut pushing, mut crossings) = (0.0f64, true, 0);
    let mut y = [0.0; 2];
    let mut t = 0.0;
    for k in 0..steps {
        // A changing step adds up its time; a fixed one is at k h.
        let h = if how.changing {
            how.h * (0.5 + (k as f64 * 0.618_033_988_749_895).fract())
        } else {
            t = k as f64 * how.h;
            how.h
        };
        let u = match drive {
            Drive::Voltage => {
                pushing = (pushing && last_x < 5e-5) || last_x < -5e-5;
                if pushing { 12.0 } else { -12.0 }
            }
            Drive::Force if ((t / 0.7) as u64).is_multiple_of(2) => 4000.0,
            Drive::Force => 0.0,
        };
        let start = Instant::now();
        // SAFETY: a live component; arrays of the lengths given.
        unsafe {
            assert_eq!((api.set_real)(c, &input, 1, &u), 0);
            assert_eq!((api.do_step)(c, t, h, 1), 0);
            assert_eq!((api.get_real)(c, outputs.as_ptr(), 2, y.as_mut_ptr()), 0);
        }
        times.push(start.elapsed().as_secs_f64() * 1e9);
        if how.changing {
            t += h;
        }
        if k > 0 && (y[1] < 0.0) != (last_x < 0.0) {
            crossings += 1;
        }
        last_x = y[1];
    }
    // SAFETY: a component from start_configured().
    unsafe { (api.free)(c) };
    (times, crossings)
}

/// One model's figures: (worst step after the first [us], the step at which it was, median
/// step [ns], first step [us], switches per run), the least of three runs step by step.
pub fn worst_case(api: &Api, id: ModelId, drive: Drive, how: Steps) -> (f64, usize, f64, f64, u64) {
    let steps = 20_000;
    let runs: Vec<(Vec<f64>, u64)> = (0..3).map(|_| run(api, id, drive, how, steps)).collect();
    let least: Vec<f64> = (0..steps)
        .map(|k| runs.iter().map(|r| r.0[k]).fold(f64::INFINITY, f64::min))
        .collect();
    let (at, worst) = least
        .iter()
        .enumerate()
        .skip(1)
        .fold((0, 0.0f64), |m, (k, &t)| if t > m.1 { (k, t) } else { m });
    let mut sorted = least[1..].to_vec();
    sorted.sort_by(f64::total_cmp);
    (
        worst / 1e3,
        at,
        sorted[sorted.len() / 2],
        least[0] / 1e3,
        runs[0].1,
    )
}

/// Heap per instance [KiB] of 1000 instances: initialised, then after one step of 1 ms.
pub fn heap_per_instance(api: &Api) -> (f64, f64) {
    let count = 1000usize;
    let before = heap_in_use();
    let many: Vec<fmi2Component> = (0..count).map(|_| api.start()).collect();
    let initialised = heap_in_use();
    for &c in &many {
        api.step(c, 0.0, 1e-3, 12.0);
    }
    let stepped = heap_in_use();
    for c in many {
        // SAFETY: components from start().
        unsafe { (api.free)(c) };
    }
    let kib = |bytes: usize| bytes as f64 / count as f64 / 1024.0;
    (kib(initialised - before), kib(stepped - before))
}

/// The mean step [ns] of one run of 20,000 steps at h (no least of three: a mean).
pub fn mean_step(api: &Api, id: ModelId, drive: Drive, h: f64) -> f64 {
    let (times, _) = run(api, id, drive, Steps::fixed(h), 20_000);
    times[1..].iter().sum::<f64>() / (times.len() - 1) as f64
}
