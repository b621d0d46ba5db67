//! The ECU's own tests: its law, its clock and its saved state.
use super::*;

fn reading(f_req: f64, f_c: f64, theta_m: f64, omega_m: f64) -> Reading {
    Reading {
        f_req,
        f_c,
        theta_m,
        omega_m,
    }
}

#[test]
fn the_readings_are_the_named_outputs() {
    use crate::brake::OUTPUTS;
    assert_eq!(
        [OUTPUTS[F_C], OUTPUTS[THETA_M], OUTPUTS[OMEGA_M]],
        ["F_c", "theta_m", "omega_m"]
    );
}

#[test]
fn the_integrator_stops_while_the_voltage_saturates_with_the_error() {
    let mut ecu = Ecu::new(Gains::default(), 0.0, 12.0);
    // e = 8000 N: Kp e = 160 V saturates in the error's direction, z stays.
    ecu.start(0.0, reading(8000.0, 0.0, 0.0, 0.0));
    assert_eq!((ecu.held(), ecu.integral()), (12.0, 0.0));
    // e = 100 N, w = 0: v = 2 V is within the limit, z += T e, v = 2 + 2e-3 * 0.1.
    ecu.sample(reading(100.0, 0.0, 0.0, 0.0));
    assert_eq!(ecu.integral(), 1e-3 * 100.0);
    assert_eq!(ecu.held(), 2e-2 * 100.0 + 2e-3 * 0.1);
}

#[test]
fn on_release_the_motor_is_held_at_its_rest_angle_and_z_resets() {
    let mut ecu = Ecu::new(Gains::default(), -0.5, 12.0);
    ecu.start(0.0, reading(100.0, 0.0, 0.0, 0.0));
    assert!(ecu.integral() > 0.0);
    ecu.sample(reading(0.0, 50.0, 0.25, 0.1));
    assert_eq!(ecu.integral(), 0.0);
    assert_eq!(ecu.held(), -7.0 * (0.25 + 0.5) - 2.0 * 0.1);
}

/// Kp = Ki = 0 with a request of 1.7e308 N (each allowed), and a denormal Ki: z stays
/// finite (it reached inf after about 1058 instants) and the voltage is a number.
#[test]
fn the_integrator_stays_finite_for_any_request() {
    for ki in [0.0, 5e-324, 2e-3] {
        let gains = Gains {
            kp: 0.0,
            ki,
            ..Gains::default()
        };
        let mut ecu = Ecu::new(gains, 0.0, 12.0);
        ecu.start(0.0, reading(1.7e308, 0.0, 0.0, 0.0));
        for _ in 0..3000 {
            ecu.sample(reading(1.7e308, -1.7e308, 0.0, 1e308));
            assert!(
                ecu.integral().is_finite(),
                "Ki = {ki}: z = {}",
                ecu.integral()
            );
            assert!(ecu.held().abs() <= 12.0, "Ki = {ki}: {}", ecu.held());
        }
    }
}

/// A Model Exchange integrator may pass instants before it handles their time event:
/// a clock behind the time is reachable there, not in Co-Simulation.
#[test]
fn a_clock_behind_the_time_is_reachable_in_model_exchange_only() {
    let mut ecu = Ecu::new(Gains::default(), 0.0, 12.0);
    let behind = [0.0, 0.0, 0.0, 1.0];
    assert!(ecu.restore(&behind, 0.005, false).is_ok());
    assert!(ecu.restore(&behind, 0.005, true).is_err());
}

#[test]
fn a_period_below_the_resolution_of_time_cannot_start() {
    let gains = Gains {
        period: 1e-17,
        ..Gains::default()
    };
    let ecu = Ecu::new(gains, 0.0, 12.0);
    assert!(ecu.check_start(0.0).is_ok());
    let refused = ecu.check_start(1.0).unwrap_err();
    assert!(
        refused.contains("below the resolution of time"),
        "{refused}"
    );
    assert!(
        Ecu::new(Gains::default(), 0.0, 12.0)
            .check_start(1e6)
            .is_ok()
    );
}

/// Force mode under a master that adds up its time (t += h) gives the plain master's
/// results (t = k h) bit for bit: the instants on its communication points stay at the
/// steps' starts, and no step is cut into pieces of new lengths. With the fixed 1e-9
/// T_ctrl tolerance the accumulated clock passed it near t = 8 s and the two runs parted.
#[test]
fn a_master_that_adds_up_its_time_meets_the_same_instants() {
    use crate::brake::parameters::Parameters;
    use crate::brake::{ModelId, OUTPUTS};
    use crate::hybrid::ContactLaw;
    let p = Parameters::default();
    let h = 1e-3;
    let run = |accumulate: bool| {
        let mut plant =
            HybridStepper::new(ModelId::Rom5, &p, ContactLaw::Unilateral, 12.0).unwrap();
        let mut ecu = Ecu::new(Gains::default(), 0.0, 12.0);
        ecu.start(0.0, Reading::of(&plant, 0.0, 4000.0));
        let (mut t, mut trace) = (0.0f64, Vec::new());
        for k in 0..12_000u32 {
            let time = if accumulate { t } else { f64::from(k) * h };
            let f_req = if (k / 1000) % 2 == 0 { 4000.0 } else { 0.0 };
            ecu.step(&mut plant, time, h, f_req, 0.0).unwrap();
            t += h;
            trace.push(
                (0..OUTPUTS.len())
                    .map(|i| plant.output(i, ecu.held()))
                    .collect::<Vec<_>>(),
            );
        }
        (trace, plant.stepper().discretizations(), t)
    };
    let (plain, plain_steps, _) = run(false);
    let (added, added_steps, t) = run(true);
    // The clock did drift beyond the old tolerance.
    assert!((t - 12.0).abs() > SAME_INSTANT * 1e-3, "{t}");
    assert_eq!(added_steps, plain_steps, "no new step sizes");
    for (k, (a, b)) in added.iter().zip(&plain).enumerate() {
        assert_eq!(a, b, "step {k}");
    }
}

#[test]
fn the_tolerance_grows_with_the_time_and_stays_below_the_step() {
    let period = 1e-3;
    assert_eq!(
        same_instant_tolerance(0.0, 1e-3, period),
        SAME_INSTANT * period
    );
    let at_8 = same_instant_tolerance(8.0, 1e-3, period);
    // 8000 steps of half an ulp of 8 (1.8e-15 s): about 1.4e-11 s.
    assert!(at_8 > 8000.0 * 0.5 * 1.7e-15 && at_8 < 1e-10, "{at_8}");
    // Capped at a thousandth of the shorter of h and T_ctrl.
    assert_eq!(
        same_instant_tolerance(1e9, 1e-4, period),
        MAX_SAME_INSTANT * 1e-4
    );
    assert!(same_instant_tolerance(f64::MAX, 1e-3, period).is_finite());
}

#[test]
fn instants_near_a_step_end_belong_to_the_next_step() {
    let mut ecu = Ecu::new(Gains::default(), 0.0, 12.0);
    ecu.start(1.0, reading(0.0, 0.0, 0.0, 0.0));
    assert_eq!(ecu.next_instant(), 1.0 + 1e-3);
    // A time event a rounding early still runs its instant; the next is the one after.
    assert_eq!(
        ecu.sample_due(1.0 + 1e-3 - 1e-15, reading(0.0, 0.0, 0.0, 0.0)),
        Some(0)
    );
    assert_eq!(ecu.next, 2);
    assert_eq!(ecu.sample_due(1.0015, reading(0.0, 0.0, 0.0, 0.0)), None);
    // An integrator that stepped past instants 2..4 continues after them: 2 passed
    // (instants 3 and 4), instant 2 runs late.
    assert_eq!(ecu.sample_due(1.0045, reading(0.0, 0.0, 0.0, 0.0)), Some(2));
    assert_eq!(ecu.next, 5);
}

#[test]
fn a_saved_state_out_of_reach_is_refused() {
    let mut ecu = Ecu::new(Gains::default(), 0.0, 12.0);
    for bad in [
        [f64::NAN, 0.0, 0.0, 1.0],
        [0.0, 12.5, 0.0, 1.0],
        [0.0, 0.0, 0.0, 1.5],
        [0.0, 0.0, 0.0, -1.0],
    ] {
        assert!(ecu.restore(&bad, 0.0, true).is_err(), "{bad:?}");
    }
    assert!(ecu.restore(&[1.0, -12.0, 0.5, 3.0], 0.502, true).is_ok());
    assert_eq!(ecu.save(), [1.0, -12.0, 0.5, 3.0]);
    // Clocks no run reaches: not started, started long ago with the next instant far
    // behind, the next instant far ahead, z beyond V_max/Ki.
    for (bad, time) in [
        ([0.0, 0.0, 1e300, 1.0], 0.0),
        ([0.0, 0.0, -1e300, 1.0], 0.0),
        ([0.0, 0.0, 0.0, 30.0], 1e6),
        ([0.0, 0.0, 0.0, 2f64.powi(53)], 0.001),
        ([1e300, 0.0, 0.0, 1.0], 0.001),
    ] {
        assert!(ecu.restore(&bad, time, true).is_err(), "{bad:?} at {time}");
    }
}
