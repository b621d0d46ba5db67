//! The workload that `scripts/memcheck.sh` runs under valgrind memcheck (ignored in the normal
//! test run, where it would prove nothing): 1,000 cycles per model of instantiate, set
//! parameters, initialise, step, the FMU-state calls (a stale state refused, states left
//! unfreed for fmi2FreeInstance), reset, step again, terminate and free, with logging on so
//! that every message path runs (every other cycle in force-request mode, so that the ECU's
//! paths run too); then a Model Exchange instance whose state is serialised in Continuous-Time
//! Mode; then the QuarterVehicle FMU's life cycle.

use ewb::ModelId;
use ewb::fmi::sys::*;
use ewb_test_support::fmi2::*;

#[test]
#[ignore = "run by scripts/memcheck.sh under valgrind"]
fn thousand_cycles_per_model() {
    let cycles: usize = std::env::var("EWB_CYCLES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(1000);
    for id in ModelId::ALL {
        let fmu = Fmu::load(id);
        let debug: DebugLogging = fmu.sym("fmi2SetDebugLogging");
        for k in 0..cycles {
            let name = format!("cycle-{id}");
            let c = fmu.instantiate(&name);
            // SAFETY: valid arguments.
            unsafe { assert_eq!(debug(c, 1, 0, std::ptr::null()), OK) };
            assert_eq!(fmu.set(c, &[vr("K_a")], &[5e8 + k as f64]), OK);
            let control = if k % 2 == 1 { 2 } else { 1 };
            assert_eq!(fmu.set_int(c, &[vr("control")], &[control]), OK);
            assert_eq!(fmu.set(c, &[vr("F_req")], &[3000.0]), OK);
            fmu.initialize(c);
            fmu.run(c, 20);
            let mut state = fmu.new_state(c);
            let mut bytes = fmu.serialize(c, state).unwrap();
            let mut copy = std::ptr::null_mut();
            assert_eq!(fmu.deserialize(c, &bytes, &mut copy), OK);
            assert_eq!(fmu.set_state(c, copy), OK);
            let n = bytes.len();
            bytes[n / 2] ^= 1;
            let mut refused = std::ptr::null_mut();
            assert_eq!(fmu.deserialize(c, &bytes, &mut refused), ERROR);
            assert_eq!(fmu.one("fmi2Reset", c), OK);
            // A stale state is refused without reading freed memory.
            let stale = state;
            assert_eq!(fmu.free_state(c, &mut state), OK);
            assert_eq!(fmu.set_state(c, stale), ERROR);
            assert_eq!(fmu.one("fmi2Reset", c), OK);
            assert_eq!(fmu.free_state(c, &mut copy), OK);
            // States left unfreed go with the instance.
            let _left_unfreed = fmu.new_state(c);
            assert_eq!(fmu.one("fmi2Reset", c), OK);
            fmu.initialize(c);
            fmu.run(c, 20);
            assert_eq!(fmu.one("fmi2Terminate", c), OK);
            let _left_unfreed_too = fmu.new_state(c);
            fmu.free(c);
            forget(&name);

            // Model Exchange: a state in Continuous-Time Mode, serialised and restored.
            let me = fmu.instantiate_me(&name);
            fmu.initialize(me);
            assert_eq!(fmu.one("fmi2EnterContinuousTimeMode", me), OK);
            assert_eq!(fmu.set_states(me, &vec![1e-3; id.order()]), OK);
            let s = fmu.new_state(me);
            let blob = fmu.serialize(me, s).unwrap();
            let mut back = std::ptr::null_mut();
            assert_eq!(fmu.deserialize(me, &blob, &mut back), OK);
            assert_eq!(fmu.set_state(me, back), OK);
            assert_eq!(fmu.derivatives(me).0, OK);
            fmu.free(me);
            forget(&name);
        }
    }
    vehicle_cycles(cycles / 5);
    println!(
        "memory cycles: {} per model, 7 models; {} of the vehicle",
        cycles,
        cycles / 5
    );
}

/// The QuarterVehicle's life cycle: instantiate, initialise, step to its stop, the
/// FMU-state calls, reset, free.
fn vehicle_cycles(cycles: usize) {
    use ewb::fmi::model::Model;
    use ewb::vehicle_fmu::VehicleFmu;
    let path = library("QuarterVehicle");
    // The id is unused: the instances carry the vehicle's own GUID.
    let fmu = Fmu::load_from(ModelId::Benchmark, &path);
    let info = VehicleFmu::info();
    let vr = |name| info.value_reference(name).unwrap().0;
    for _ in 0..cycles {
        let name = "cycle-vehicle";
        let c = fmu.instantiate_with(
            Some(name),
            fmi2Type_fmi2CoSimulation,
            &info.guid,
            Some(&callbacks()),
        );
        assert!(!c.is_null(), "{:?}", messages(name));
        assert_eq!(fmu.set(c, &[vr("v0")], &[2.0]), OK);
        fmu.initialize(c);
        assert_eq!(fmu.set(c, &[vr("T_b")], &[5e3]), OK);
        for k in 0..400 {
            assert_eq!(fmu.step(c, f64::from(k) * 1e-3, 1e-3), OK);
        }
        let state = fmu.new_state(c);
        let blob = fmu.serialize(c, state).unwrap();
        let mut copy = std::ptr::null_mut();
        assert_eq!(fmu.deserialize(c, &blob, &mut copy), OK);
        assert_eq!(fmu.set_state(c, copy), OK);
        assert_eq!(fmu.one("fmi2Reset", c), OK);
        fmu.free(c);
        forget(name);
    }
}
