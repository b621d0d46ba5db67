//! Unilateral contact through the C ABI: the mode in FMU states and blobs, a tunable mu while
//! lifted, Model Exchange's event indicator and mode switch, and the rules for the new
//! parameters. The accuracy across switches is tested against an independent 40-digit
//! reference in tests/python/test_contact.py.

use ewb::fmi::sys::*;
use ewb::{ModelId, Pads, Parameters};
use ewb_test_support::fmi2::*;

type DirDeriv = DirectionalDerivative;

/// Applies the brake for 0.1 s, then retracts at -12 V until the pads have lifted.
/// Returns the time reached.
fn apply_then_lift(fmu: &Fmu, c: fmi2Component) -> f64 {
    let mut t = 0.0;
    for k in 0..1000 {
        let u = if k < 100 { 12.0 } else { -12.0 };
        assert_eq!(fmu.set(c, &[vr("V_m")], &[u]), OK);
        assert_eq!(fmu.step(c, t, 1e-3), OK);
        t += 1e-3;
        if fmu.get(c, &[vr("X_w")]).1[0] < -1e-6 {
            return t;
        }
    }
    panic!(
        "{:?}: the pads did not lift within 1 s",
        fmu.get(c, &[vr("X_w")])
    );
}

#[test]
fn a_state_saved_while_lifted_restores_lifted_bit_for_bit() {
    for id in ModelId::ALL {
        let fmu = Fmu::load(id);
        let c = fmu.instantiate(&format!("lifted-{id}"));
        fmu.initialize(c);
        let t = apply_then_lift(&fmu, c);
        assert_eq!(fmu.get(c, &[vr("F_c")]).1[0], 0.0, "{id}: lifted, no force");
        let state = fmu.new_state(c);
        let blob = fmu.serialize(c, state).unwrap();
        // Re-contact: +12 V until the pads touch again.
        let go_on = |c| -> Vec<f64> {
            (0..1000)
                .flat_map(|k| {
                    assert_eq!(fmu.set(c, &[vr("V_m")], &[12.0]), OK);
                    assert_eq!(fmu.step(c, t + f64::from(k) * 1e-3, 1e-3), OK);
                    fmu.get(c, &vrs(&["F_c", "X_w", "V_drive"])).1
                })
                .collect()
        };
        let first = go_on(c);
        assert!(first.chunks(3).any(|y| y[0] > 0.0), "{id}: re-contact");
        // Rollback to the lifted state, and a new instance from the blob.
        assert_eq!(fmu.set_state(c, state), OK);
        assert_eq!(fmu.get(c, &[vr("F_c")]).1[0], 0.0);
        assert_eq!(go_on(c), first, "{id}: rollback");
        let d = fmu.instantiate(&format!("lifted-copy-{id}"));
        fmu.initialize(d);
        let mut copy = std::ptr::null_mut();
        assert_eq!(fmu.deserialize(d, &blob, &mut copy), OK);
        assert_eq!(fmu.set_state(d, copy), OK);
        assert_eq!(go_on(d), first, "{id}: deserialised");
        fmu.free(d);
        fmu.free(c);
    }
}

#[test]
fn mu_can_change_while_the_pads_are_lifted() {
    let fmu = Fmu::load(ModelId::Benchmark);
    let c = fmu.instantiate("mu-lifted");
    fmu.initialize(c);
    let t = apply_then_lift(&fmu, c);
    let before = fmu.get(c, &vrs(&["X_w", "theta_m"])).1;
    assert_eq!(fmu.set(c, &[vr("mu")], &[0.2]), OK);
    assert_eq!(
        fmu.get(c, &vrs(&["X_w", "theta_m"])).1,
        before,
        "the state is kept"
    );
    assert_eq!(fmu.set(c, &[vr("V_m")], &[-12.0]), OK);
    assert_eq!(fmu.step(c, t, 1e-3), OK);
    assert_eq!(
        fmu.get(c, &vrs(&["F_c", "T_b"])).1,
        [0.0, 0.0],
        "still lifted"
    );
    fmu.free(c);
}

#[test]
fn model_exchange_switches_the_mode_in_event_mode() {
    let p = Parameters::default();
    for id in ModelId::ALL {
        let fmu = Fmu::load(id);
        let indicators: EventIndicators = fmu.sym("fmi2GetEventIndicators");
        let new_discrete: NewDiscrete = fmu.sym("fmi2NewDiscreteStates");
        let dir: DirDeriv = fmu.sym("fmi2GetDirectionalDerivative");
        let c = fmu.instantiate_me(&format!("me-{id}"));
        assert_eq!(fmu.setup(c), OK);
        assert_eq!(fmu.one("fmi2EnterInitializationMode", c), OK);
        assert_eq!(fmu.one("fmi2ExitInitializationMode", c), OK);
        let mut info = fmi2EventInfo::default();
        // SAFETY: a valid event info.
        assert_eq!(unsafe { new_discrete(c, &mut info) }, OK);
        assert_eq!(fmu.one("fmi2EnterContinuousTimeMode", c), OK);
        // A state with the pads off the disc (theta_m < 0), moving away.
        let n = id.order();
        let mut x = vec![0.0; n];
        let theta = id.states().iter().position(|s| *s == "theta_m").unwrap();
        x[theta] = -0.5;
        if let Some(k) = id.states().iter().position(|s| *s == "X_w") {
            x[k] = -1e-5;
        }
        assert_eq!(fmu.set_states(c, &x), OK);
        let mut z = [f64::NAN];
        // SAFETY: an array of one indicator.
        assert_eq!(unsafe { indicators(c, z.as_mut_ptr(), 1) }, OK);
        assert_eq!(
            z[0],
            -fmu.get(c, &[vr("X_w")]).1[0] - ewb::brake_fmu::CONTACT_BAND,
            "{id}: the indicator is -X_w - CONTACT_BAND"
        );
        assert!(z[0] > 0.0, "lifted: the domain z > 0");
        // The solver found the sign change: Event Mode switches the mode.
        assert_eq!(fmu.one("fmi2EnterEventMode", c), OK);
        // SAFETY: a valid event info.
        assert_eq!(unsafe { new_discrete(c, &mut info) }, OK);
        assert_eq!(
            fmu.get(c, &vrs(&["F_c", "T_b"])).1,
            [0.0, 0.0],
            "{id}: lifted"
        );
        // Lifted: dx/dt = A_lifted x, and the directional derivatives are A_lifted.
        assert_eq!(fmu.one("fmi2EnterContinuousTimeMode", c), OK);
        let lifted = id.state_space_in(&p, Pads::Lifted);
        let dx = fmu.derivatives(c).1;
        let derivatives: Vec<u32> = id
            .states()
            .iter()
            .map(|s| vr_of(id, &format!("der({s})")))
            .collect();
        for (i, d) in dx.iter().enumerate() {
            let expected: f64 = (0..n).map(|j| lifted.a[(i, j)] * x[j]).sum();
            assert!(
                (d - expected).abs() <= 1e-12 * expected.abs().max(1e-300),
                "{id} {i}"
            );
            for (j, s) in id.states().iter().enumerate() {
                let mut out = f64::NAN;
                // SAFETY: one unknown, one known.
                let known = vr(s);
                assert_eq!(
                    unsafe { dir(c, &derivatives[i], 1, &known, 1, &1.0, &mut out) },
                    OK
                );
                assert_eq!(out, lifted.a[(i, j)], "{id} A[{i}][{j}]");
            }
        }
        fmu.free(c);
    }
}

/// A refused setting: the instance name, the Real and Integer values set, the message.
type Refusal = (
    &'static str,
    &'static [(&'static str, f64)],
    &'static [(&'static str, i32)],
    &'static str,
);

#[test]
fn clearance_and_supply_limit_are_checked() {
    let fmu = Fmu::load(ModelId::Rom5);
    let cases: [Refusal; 8] = [
        (
            "gap-and-start",
            &[("x_gap", 1e-4), ("theta_m", 1.0)],
            &[],
            "x_gap = 0.0001 m and the start value theta_m = 1.0 are not allowed together",
        ),
        (
            "gap-linear",
            &[("x_gap", 1e-4)],
            &[("contact", 1)],
            "x_gap = 0.0001 m is not allowed with contact = linear",
        ),
        (
            "no-supply",
            &[("V_max", 0.0)],
            &[],
            "parameter V_max = 0.0 is not allowed: it must be a number with 0.001 <= value <= 1000.0 (V)",
        ),
        (
            "megavolt-supply",
            &[("V_max", 1e6)],
            &[],
            "parameter V_max = 1000000.0 is not allowed: it must be a number with 0.001 <= value <= 1000.0 (V)",
        ),
        (
            "huge-radius",
            &[("r_eff", 1e308)],
            &[],
            "parameter r_eff = 1e308 is not allowed: it must be a number with 0.001 <= value <= 2.0 (m)",
        ),
        (
            "negative-gap",
            &[("x_gap", -1e-3)],
            &[],
            "x_gap = -0.001 is not allowed: it must be a number with 0.0 <= value <= 0.01 (m)",
        ),
        // A clearance has a physical bound (it initialised into theta_m = -inf at 1e304 m,
        // and took 1 km silently).
        (
            "huge-gap",
            &[("x_gap", 1e304)],
            &[],
            "x_gap = 1e304 is not allowed: it must be a number with 0.0 <= value <= 0.01 (m)",
        ),
        (
            "kilometre-gap",
            &[("x_gap", 1e3)],
            &[],
            "x_gap = 1000.0 is not allowed: it must be a number with 0.0 <= value <= 0.01 (m)",
        ),
    ];
    for (name, reals, integers, message) in cases {
        let c = fmu.instantiate(name);
        assert_eq!(fmu.setup(c), OK);
        let mut status = OK;
        for (n, v) in integers {
            status = status.max(fmu.set_int(c, &[vr(n)], &[*v]));
        }
        for (n, v) in reals {
            status = status.max(fmu.set(c, &[vr(n)], &[*v]));
        }
        assert_eq!(status, ERROR, "{name}");
        assert!(logged(name, message), "{name}: {:?}", messages(name));
        fmu.free(c);
    }
}

#[test]
fn a_clearance_starts_the_brake_lifted_at_rest() {
    let p = Parameters::default();
    let c3 = p.coefficients();
    for id in ModelId::ALL {
        let fmu = Fmu::load(id);
        let c = fmu.instantiate(&format!("gap-{id}"));
        assert_eq!(fmu.set(c, &[vr("x_gap")], &[1e-4]), OK);
        fmu.initialize(c);
        let y = fmu.get(c, &vrs(&["X_w", "theta_m", "F_c", "omega_m"])).1;
        assert!((y[0] + 1e-4).abs() <= 1e-19, "{id}: X_w = {}", y[0]);
        assert!((y[1] + 1e-4 / (c3.a3 * c3.a4)).abs() <= 1e-15 * y[1].abs());
        assert_eq!((y[2], y[3]), (0.0, 0.0));
        // At rest with V_m = 0 the lifted brake stays where it is.
        fmu.run(c, 0);
        assert_eq!(fmu.step(c, 0.0, 0.5), OK);
        // (To the rounding of the rest state itself: a_3 a_4 theta_m = X_w to an ulp.)
        let after = fmu.get(c, &vrs(&["X_w", "theta_m"])).1;
        for (a, b) in after.iter().zip(&y[..2]) {
            assert!(
                (a - b).abs() <= 1e-12 * b.abs(),
                "{id}: {after:?} from {y:?}"
            );
        }
        fmu.free(c);
    }
}

/// With a clearance, initialization writes the rest state into the state variables; the
/// rule against start values set together with x_gap is for what the user sets, so the
/// instance's own state is accepted back and a tunable mu is accepted after initialization
/// (both were refused: "x_gap = 2e-5 m and the start value X_w = -2e-5 are not allowed
/// together"). All seven brakes, Co-Simulation and Model Exchange, both control modes.
#[test]
fn a_clearance_state_restores_and_mu_stays_tunable() {
    for id in ModelId::ALL {
        let fmu = Fmu::load(id);
        for me in [false, true] {
            for control in [1, 2] {
                let name = format!("gap-state-{id}-{me}-{control}");
                let c = if me {
                    fmu.instantiate_me(&name)
                } else {
                    fmu.instantiate(&name)
                };
                assert_eq!(fmu.set_int(c, &[vr("control")], &[control]), OK);
                assert_eq!(fmu.set(c, &[vr("x_gap")], &[2e-5]), OK);
                fmu.initialize(c);
                if !me {
                    assert_eq!(fmu.step(c, 0.0, 1e-3), OK, "{name}: {:?}", messages(&name));
                }
                let state = fmu.new_state(c);
                let blob = fmu.serialize(c, state).unwrap();
                let mut again = std::ptr::null_mut();
                assert_eq!(
                    fmu.deserialize(c, &blob, &mut again),
                    OK,
                    "{name}: {:?}",
                    messages(&name)
                );
                assert_eq!(fmu.set_state(c, again), OK, "{name}");
                assert_eq!(
                    fmu.set(c, &[vr("mu")], &[0.3]),
                    OK,
                    "{name}: {:?}",
                    messages(&name)
                );
                assert_eq!(fmu.get(c, &[vr("mu")]).1[0], 0.3);
                fmu.free(c);
            }
        }
    }
}

/// A blob edited to hold a controller state in voltage mode is refused with a message of
/// single spaces (a string literal continued without `\` carried a run of 22).
#[test]
fn a_controller_state_in_voltage_mode_is_refused_in_plain_words() {
    let fmu = Fmu::load(ModelId::Rom6);
    let c = fmu.instantiate("voltage-ecu");
    fmu.initialize(c);
    let state = fmu.new_state(c);
    let blob = fmu.serialize(c, state).unwrap();
    // The model's numbers end the blob: the ME mode, the ECU's four zeros, then the stepper's
    // mode and its state; the four zeros lie right after the last 0 that precedes them.
    let zero = 0f64.to_le_bytes();
    let stepper = ModelId::Rom6.order() * 2 + 1;
    let end = blob.len() - 8;
    let ecu = end - 8 * (stepper + 4);
    assert_eq!(blob[ecu..ecu + 8], zero, "the ECU's z in the blob");
    let mut edited = blob.clone();
    edited[ecu..ecu + 8].copy_from_slice(&1.0f64.to_le_bytes());
    let mut out = std::ptr::null_mut();
    assert_eq!(fmu.deserialize(c, &reseal(edited), &mut out), ERROR);
    let refusal = messages("voltage-ecu")
        .into_iter()
        .find(|m| m.contains("not allowed in voltage mode"))
        .expect("the refusal");
    assert!(!refusal.contains("  "), "{refusal}");
    fmu.free(c);
}

/// FMI's event-indicator domains are z > 0 and z <= 0. The indicator -X_w - CONTACT_BAND puts
/// the rest state (X_w = 0, pads touching) in the contact domain with every X_w > 0 and a
/// solver's rounding of X_w a hair below 0 (1e-15 m, the band), so a brake
/// leaving rest into the disc has no event (X_w itself changed domain as it left 0: CVODE
/// stopped at 3.3e-9 s); under the linear law the indicator never changes.
#[test]
fn leaving_rest_into_the_disc_changes_no_event_domain() {
    for id in ModelId::ALL {
        let fmu = Fmu::load(id);
        let indicators: EventIndicators = fmu.sym("fmi2GetEventIndicators");
        for linear in [false, true] {
            let name = format!("rest-domain-{id}-{linear}");
            let c = fmu.instantiate_me(&name);
            if linear {
                assert_eq!(fmu.set_int(c, &[vr("contact")], &[1]), OK);
            }
            fmu.initialize(c);
            let z = |x: &[f64]| {
                assert_eq!(fmu.set_states(c, x), OK);
                let mut z = [f64::NAN];
                // SAFETY: an array of one indicator.
                assert_eq!(unsafe { indicators(c, z.as_mut_ptr(), 1) }, OK);
                z[0]
            };
            let n = id.order();
            let theta = id.states().iter().position(|s| *s == "theta_m").unwrap();
            let mut pressed = vec![0.0; n];
            pressed[theta] = 1e-9;
            let mut lifted = vec![0.0; n];
            lifted[theta] = -1e-9;
            // A solver's rounding of the rest state: X_w (g theta_m in ROMs 5, 6) a hair
            // below 0. fmpy's CVODE from rest met X_w = -1.4e-42 m and saw the pads lift.
            let mut rounded = vec![0.0; n];
            rounded[theta] = -1e-40;
            if let Some(k) = id.states().iter().position(|s| *s == "X_w") {
                pressed[k] = 1e-15;
                lifted[k] = -1e-14;
                rounded[k] = -1.4e-42;
            }
            let new_discrete: NewDiscrete = fmu.sym("fmi2NewDiscreteStates");
            let mut info = fmi2EventInfo::default();
            // SAFETY: a valid event info.
            assert_eq!(unsafe { new_discrete(c, &mut info) }, OK);
            assert_eq!(fmu.one("fmi2EnterContinuousTimeMode", c), OK);
            let (rest, into, off) = (z(&vec![0.0; n]), z(&pressed), z(&lifted));
            let near = z(&rounded);
            assert!(rest <= 0.0 && into <= 0.0, "{name}: {rest}, {into}");
            assert!(
                near <= 0.0,
                "{name}: X_w rounded below 0 flips the domain ({near})"
            );
            if linear {
                assert_eq!((rest, into, off), (-1.0, -1.0, -1.0), "{name}");
            } else {
                assert!(off > 0.0, "{name}: lifted is the other domain");
            }
            fmu.free(c);
        }
    }
}
