//! The QuarterVehicle FMU through the C ABI: Co-Simulation only, its Boolean output, its
//! input's bounds and its state. Its numbers are tested against scipy in
//! tests/python/test_vehicle.py.

use ewb::ModelId;
use ewb::fmi::model::Model;
use ewb::fmi::sys::*;
use ewb::vehicle_fmu::VehicleFmu;
use ewb_test_support::fmi2::*;

type GetB = GetI;

/// The vehicle's library, found as the brakes' are (`Fmu::load`).
fn vehicle() -> Fmu {
    // The id is unused: instances are made with the vehicle's own GUID below.
    Fmu::load_from(ModelId::Benchmark, &library("QuarterVehicle"))
}

fn vr(name: &str) -> u32 {
    VehicleFmu::info().value_reference(name).unwrap().0
}

fn instance(fmu: &Fmu, name: &str, ty: fmi2Type) -> fmi2Component {
    fmu.instantiate_with(Some(name), ty, &VehicleFmu::info().guid, Some(&callbacks()))
}

#[test]
fn a_model_exchange_instance_is_refused_with_a_message() {
    let fmu = vehicle();
    let c = instance(&fmu, "vehicle-me", fmi2Type_fmi2ModelExchange);
    assert!(c.is_null());
    assert!(
        logged(
            "vehicle-me",
            "fmuType = fmi2ModelExchange is not allowed: QuarterVehicle offers Co-Simulation only"
        ),
        "{:?}",
        messages("vehicle-me")
    );
}

#[test]
fn a_negative_torque_is_refused() {
    let fmu = vehicle();
    let c = instance(&fmu, "vehicle-pull", fmi2Type_fmi2CoSimulation);
    fmu.initialize(c);
    assert_eq!(fmu.set(c, &[vr("T_b")], &[-1.0]), ERROR);
    assert!(
        logged("vehicle-pull", "T_b = -1"),
        "{:?}",
        messages("vehicle-pull")
    );
    fmu.free(c);
}

#[test]
fn it_stops_says_so_and_continues_bit_for_bit_from_a_saved_state() {
    let fmu = vehicle();
    let c = instance(&fmu, "vehicle", fmi2Type_fmi2CoSimulation);
    assert!(!c.is_null());
    // 4 m/s, a torque far above the tyre's: the wheel locks and the vehicle slides to a stop.
    assert_eq!(
        fmu.set(c, &[vr("v0")], &[4.0]),
        OK,
        "{:?}",
        messages("vehicle")
    );
    fmu.initialize(c);
    assert_eq!(fmu.set(c, &[vr("T_b")], &[5e3]), OK);
    let get_boolean: GetB = fmu.sym("fmi2GetBoolean");
    let stopped = |c| {
        let mut flag = -1;
        // SAFETY: a live instance, one-element arrays.
        assert_eq!(unsafe { get_boolean(c, &vr("stopped"), 1, &mut flag) }, OK);
        flag
    };
    assert_eq!(stopped(c), 0);
    let run = |c, from: usize| -> Vec<f64> {
        (from..from + 300)
            .flat_map(|k| {
                assert_eq!(fmu.step(c, k as f64 * 1e-3, 1e-3), OK);
                fmu.get(c, &[vr("v"), vr("distance"), vr("t_stop")]).1
            })
            .collect()
    };
    run(c, 0);
    let state = fmu.new_state(c);
    let first = run(c, 300);
    assert_eq!(stopped(c), 1, "stopped after 0.6 s");
    let last = &first[first.len() - 3..];
    assert_eq!(last[0], 0.0);
    assert!(last[2] > 0.3 && last[2] < 0.6, "t_stop = {}", last[2]);
    assert_eq!(fmu.set_state(c, state), OK);
    assert_eq!(stopped(c), 0);
    assert_eq!(run(c, 300), first);
    fmu.free(c);
}

/// Parameters beyond any vehicle are refused when set, naming the range (c3 = DBL_MAX gave
/// v = NaN, v0 = 1e308 distance = inf and c3 = 1e300 propelled the car to 1e299 m/s, each
/// with fmi2OK), and so is a tyre whose friction at lock-up is negative.
#[test]
fn parameters_beyond_any_vehicle_are_refused() {
    let fmu = vehicle();
    let cases: [(&[(&str, f64)], &str); 6] = [
        (
            &[("c3", f64::MAX)],
            "c3 = 1.7976931348623157e308 is not allowed",
        ),
        (&[("c3", 1e300)], "c3 = 1e300 is not allowed"),
        (&[("v0", 1e308)], "v0 = 1e308 is not allowed"),
        (&[("m", 1e9)], "m = 1000000000.0 is not allowed"),
        // Each within its range, but c3 above c1 (1 - exp(-c2)) = 0.9.
        (&[("c1", 0.9), ("c3", 0.95)], "the friction at lock-up"),
        // Item 9: below 1 cm/s the last approach to standstill needs 1/v_stop sub-steps.
        (&[("v_stop", 1e-6)], "v_stop = 1e-6 is not allowed"),
    ];
    for (k, (settings, message)) in cases.into_iter().enumerate() {
        let instance_name = format!("vehicle-bounds-{k}");
        let c = instance(&fmu, &instance_name, fmi2Type_fmi2CoSimulation);
        let refused = settings
            .iter()
            .any(|(name, value)| fmu.set(c, &[vr(name)], &[*value]) == ERROR);
        assert!(refused, "{settings:?}");
        assert!(
            logged(&instance_name, message),
            "{settings:?}: {:?}",
            messages(&instance_name)
        );
        fmu.free(c);
    }
}

/// At the lowest v_stop (1 cm/s) and h = 1 ms the vehicle brakes from 100 km/h to a stop,
/// every step accepted (at 1 um/s the stop was out of reach: 3.7e7 sub-steps refused, with
/// advice to lengthen dt_max that could not help).
#[test]
fn the_lowest_standstill_speed_is_reached_at_millisecond_steps() {
    let fmu = vehicle();
    let c = instance(&fmu, "vehicle-slow-stop", fmi2Type_fmi2CoSimulation);
    assert_eq!(fmu.set(c, &[vr("v_stop")], &[ewb::vehicle::MIN_V_STOP]), OK);
    fmu.initialize(c);
    assert_eq!(fmu.set(c, &[vr("T_b")], &[1500.0]), OK);
    let mut k = 0;
    while fmu.get(c, &[vr("v")]).1[0] > 0.0 {
        assert_eq!(
            fmu.step(c, f64::from(k) * 1e-3, 1e-3),
            OK,
            "{:?}",
            messages("vehicle-slow-stop")
        );
        k += 1;
        assert!(k < 20_000, "no stop within 20 s");
    }
    fmu.free(c);
}

#[test]
fn the_advice_for_too_many_substeps_names_what_helps() {
    use ewb::vehicle::VehicleError;
    for (slip_bound, advice) in [(true, "a larger v_stop"), (false, "a longer dt_max")] {
        let e = VehicleError::TooLong {
            h: 1.0,
            substeps: 1e8,
            slip_bound,
        }
        .to_string();
        assert!(e.contains(advice), "{e}");
    }
}
