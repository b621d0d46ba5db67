//! Co-simulation features through the raw C ABI: FMU state (rollback, serialisation), input
//! ramps (first-order hold), output derivatives, directional derivatives, tunable friction,
//! each against an independent reference.

use ewb::brake::OUTPUTS;
use ewb::fmi::sys::*;
use ewb::{ModelId, Parameters};
use ewb_test_support::fmi2::*;
use ewb_test_support::reference::{big, big_output, big_step, test_designs};

/// F_c and the model outputs after T_b, in the order of `OUTPUTS`.
fn model_outputs() -> Vec<u32> {
    vrs(&OUTPUTS)
}

type Derivs = SetInputDerivatives;
type OutDerivs = GetOutputDerivatives;
type DirDeriv = DirectionalDerivative;

/// F_c, T_b and the model outputs after each of `n` steps of 1 ms from time t0.
fn steps(fmu: &Fmu, c: fmi2Component, t0: f64, n: usize) -> Vec<Vec<f64>> {
    (0..n)
        .map(|k| {
            let t = t0 + k as f64 * 1e-3;
            assert_eq!(
                fmu.set(
                    c,
                    &[vr("V_m")],
                    &[if (t * 1e3) as usize % 400 < 200 {
                        12.0
                    } else {
                        -5.0
                    }]
                ),
                OK
            );
            assert_eq!(fmu.step(c, t, 1e-3), OK);
            fmu.get(
                c,
                &vrs(&["F_c", "T_b", "X_w", "V_w", "theta_m", "omega_m", "I_m"]),
            )
            .1
        })
        .collect()
}

fn serialize(fmu: &Fmu, c: fmi2Component, state: fmi2FMUstate) -> Vec<u8> {
    fmu.serialize(c, state).expect("a live state serialises")
}

#[test]
fn rollback_and_serialised_states_continue_bit_for_bit() {
    for (design, p) in test_designs().into_iter().take(2) {
        for id in ModelId::ALL {
            let fmu = Fmu::load(id);
            let (get, set, de): (GetState, SetState, Deserialize) = (
                fmu.sym("fmi2GetFMUstate"),
                fmu.sym("fmi2SetFMUstate"),
                fmu.sym("fmi2DeSerializeFMUstate"),
            );
            let name = format!("rollback-{design}-{id}");
            let c = fmu.instantiate(&name);
            fmu.set_design(c, &p);
            fmu.initialize(c);
            steps(&fmu, c, 0.0, 300);
            let mut state: fmi2FMUstate = std::ptr::null_mut();
            // SAFETY: valid pointers throughout; states are freed at the end.
            unsafe {
                assert_eq!(get(c, &mut state), OK);
                assert!(!state.is_null());
                let ahead = steps(&fmu, c, 0.3, 300);
                // Roll back and step again: bit-identical.
                assert_eq!(set(c, state), OK);
                assert_eq!(steps(&fmu, c, 0.3, 300), ahead, "{id} after rollback");
                // A non-NULL *FMUstate is reused.
                let before = state;
                assert_eq!(get(c, &mut state), OK);
                assert_eq!(state, before);
                // Serialised, into another instance of the same model.
                let bytes = serialize(&fmu, c, state);
                let other = fmu.instantiate(&format!("{name}-other"));
                fmu.set_design(other, &p);
                let mut restored: fmi2FMUstate = std::ptr::null_mut();
                assert_eq!(
                    de(
                        other,
                        bytes.as_ptr() as *const fmi2Byte,
                        bytes.len(),
                        &mut restored
                    ),
                    OK
                );
                assert_eq!(set(other, restored), OK);
                let continued = steps(&fmu, c, 0.6, 200);
                assert_eq!(
                    steps(&fmu, other, 0.6, 200),
                    continued,
                    "{id} in another instance"
                );
                // Corrupt, truncated and foreign blobs are refused and change nothing.
                let mut flipped = bytes.clone();
                flipped[bytes.len() / 2] ^= 0x10;
                let foreign = {
                    let f = Fmu::load(if id == ModelId::Rom1 {
                        ModelId::Rom2
                    } else {
                        ModelId::Rom1
                    });
                    let fc = f.instantiate(&format!("{name}-foreign"));
                    f.initialize(fc);
                    let fget: GetState = f.sym("fmi2GetFMUstate");
                    let mut fs: fmi2FMUstate = std::ptr::null_mut();
                    assert_eq!(fget(fc, &mut fs), OK);
                    let b = serialize(&f, fc, fs);
                    f.free(fc);
                    b
                };
                for (what, blob, message) in [
                    ("corrupt", &flipped[..], "checksum does not match"),
                    (
                        "truncated",
                        &bytes[..bytes.len() - 9],
                        "checksum does not match",
                    ),
                    ("foreign", &foreign[..], "is of EwbRom"),
                ] {
                    let victim = fmu.instantiate(&format!("{name}-{what}"));
                    fmu.initialize(victim);
                    let mut target = restored; // an existing state, which must stay as it is
                    assert_eq!(
                        de(
                            victim,
                            blob.as_ptr() as *const fmi2Byte,
                            blob.len(),
                            &mut target
                        ),
                        ERROR,
                        "{what}"
                    );
                    assert!(
                        logged(&format!("{name}-{what}"), message),
                        "{what}: {:?}",
                        messages(&format!("{name}-{what}"))
                    );
                    assert_eq!(target, restored);
                    // The refused blob changed neither the instance's values nor the state.
                    assert_eq!(fmu.get(victim, &[vr("F_c")]).1, [0.0]);
                    fmu.free(victim);
                }
                let free: FreeState = fmu.sym("fmi2FreeFMUstate");
                assert_eq!(free(c, &mut state), OK);
                assert_eq!(free(other, &mut restored), OK);
                assert!(state.is_null() && restored.is_null());
            }
            fmu.free(c);
        }
    }
}

#[test]
fn an_input_ramp_is_an_exact_first_order_hold() {
    // V_m rises at 6 V/s from 0: each step gets the value at its start and the slope.
    let slope = 6.0;
    for (design, p) in test_designs().into_iter().take(2) {
        for id in ModelId::ALL {
            let fmu = Fmu::load(id);
            let derivs: Derivs = fmu.sym("fmi2SetRealInputDerivatives");
            let name = format!("ramp-{design}-{id}");
            let c = fmu.instantiate(&name);
            fmu.set_design(c, &p);
            fmu.initialize(c);
            // The 320-bit reference: x <- A_d x + B_hold u_k + B_ramp slope, paper coordinates.
            let ss = id.state_space(&p);
            let r = big_step(&ss, 1e-3);
            let n = ss.order();
            let mut x = vec![big(0.0); n];
            let mut worst = 0f64;
            let mut peak = 0f64;
            for k in 0..2000 {
                let u = slope * f64::from(k) * 1e-3;
                assert_eq!(fmu.set(c, &[vr("V_m")], &[u]), OK);
                // SAFETY: one-element arrays.
                unsafe { assert_eq!(derivs(c, &vr("V_m"), 1, &1, &slope), OK) };
                assert_eq!(fmu.step(c, f64::from(k) * 1e-3, 1e-3), OK);
                x = r.advance(&x, u, slope);
                let f_c = big_output(&ss, 0, &x);
                let got = fmu.get(c, &[vr("F_c"), vr("V_m")]).1;
                worst = worst.max((got[0] - f_c).abs());
                peak = peak.max(f_c.abs());
                // After the step the input is the ramp's end value.
                assert_eq!(got[1], u + slope * 1e-3);
            }
            assert!(worst <= 1e-13 * peak, "{design} {id}: {:e}", worst / peak);
            // Order 2 is refused.
            // SAFETY: one-element arrays.
            unsafe { assert_eq!(derivs(c, &vr("V_m"), 1, &2, &1.0), ERROR) };
            assert!(logged(&name, "derivative order 2 is not supported"));
            fmu.free(c);
        }
    }
}

#[test]
fn output_derivatives_are_exact() {
    let p = Parameters::default();
    for id in ModelId::ALL {
        let fmu = Fmu::load(id);
        let out_derivs: OutDerivs = fmu.sym("fmi2GetRealOutputDerivatives");
        let c = fmu.instantiate(&format!("dydt-{id}"));
        fmu.initialize(c);
        steps(&fmu, c, 0.0, 250);
        let u = fmu.get(c, &[vr("V_m")]).1[0];
        let model_outputs = model_outputs();
        let mut dy = [0.0; 6];
        // SAFETY: arrays of six.
        unsafe {
            assert_eq!(
                out_derivs(
                    c,
                    model_outputs.as_ptr(),
                    6,
                    [1; 6].as_ptr(),
                    dy.as_mut_ptr()
                ),
                OK
            );
        };
        // The library's matrices at the model's own state: dy/dt = C (A x + B u).
        let ss = id.state_space(&p);
        let y = fmu.get(c, &model_outputs).1;
        let x: Vec<f64> = id
            .states()
            .iter()
            .map(|s| y[OUTPUTS.iter().position(|o| o == s).unwrap()])
            .collect();
        let xv = nalgebra::DVector::from_vec(x);
        let expected = &ss.c * (&ss.a * &xv + &ss.b * u);
        for (i, name) in OUTPUTS.iter().enumerate() {
            // In ROM 3's paper coordinates dX_w/dt is 8e12 times a difference of nearly equal
            // numbers, so its expected F_c, X_w and V_w rates lose digits in f64: F_c and X_w
            // are checked against dX_w/dt = V_w (exact by eq. 20) instead, V_w by the finite
            // difference below.
            if id == ModelId::Rom3 && matches!(*name, "F_c" | "X_w" | "V_w") {
                continue;
            }
            let scale = expected[i].abs().max(1e-30);
            assert!(
                (dy[i] - expected[i]).abs() <= 1e-9 * scale,
                "{id} d{name}/dt: {} vs {}",
                dy[i],
                expected[i]
            );
        }
        if id == ModelId::Rom3 {
            let v_w = y[2];
            let k = p.coefficients().force_per_travel;
            assert!(
                (dy[1] - v_w).abs() <= 1e-12 * v_w.abs(),
                "ROM 3 dX_w/dt {} vs V_w {v_w}",
                dy[1]
            );
            assert!(
                (dy[0] - k * v_w).abs() <= 1e-12 * (k * v_w).abs(),
                "ROM 3 dF_c/dt"
            );
        }
        // And a finite difference of the FMU itself over 1 us (rolled back after).
        let (get, set): (GetState, SetState) =
            (fmu.sym("fmi2GetFMUstate"), fmu.sym("fmi2SetFMUstate"));
        let mut s: fmi2FMUstate = std::ptr::null_mut();
        // SAFETY: valid pointers.
        unsafe { assert_eq!(get(c, &mut s), OK) };
        let before = fmu.get(c, &[vr("F_c")]).1[0];
        assert_eq!(fmu.step(c, 0.25, 1e-6), OK);
        let after = fmu.get(c, &[vr("F_c")]).1[0];
        let fd = (after - before) / 1e-6;
        assert!(
            (fd - dy[0]).abs() <= 1e-3 * dy[0].abs(),
            "{id}: {fd} vs {}",
            dy[0]
        );
        // SAFETY: a state of this instance.
        unsafe { assert_eq!(set(c, s), OK) };
        fmu.free(c);
    }
}

#[test]
fn directional_derivatives_are_the_feed_through() {
    let p = Parameters::default();
    for id in ModelId::ALL {
        let fmu = Fmu::load(id);
        let dir: DirDeriv = fmu.sym("fmi2GetDirectionalDerivative");
        let c = fmu.instantiate(&format!("dir-{id}"));
        fmu.initialize(c);
        steps(&fmu, c, 0.0, 10);
        let unknowns = vrs(&["F_c", "T_b", "X_w", "V_w", "theta_m", "omega_m", "I_m"]);
        let mut d = [f64::NAN; 7];
        // SAFETY: arrays of the given lengths.
        unsafe {
            assert_eq!(
                dir(c, unknowns.as_ptr(), 7, &vr("V_m"), 1, &2.0, d.as_mut_ptr()),
                OK
            );
        };
        let dm = id.state_space(&p).d;
        let expected = [dm[0], 0.0, dm[1], dm[2], dm[3], dm[4], dm[5]].map(|v| 2.0 * v);
        assert_eq!(d, expected, "{id}");
        // The same by a difference of the outputs for two inputs at the same state (exact:
        // the outputs are affine in V_m).
        let base = fmu.get(c, &unknowns).1;
        // 2 V less (12 V is the supply limit, beyond which nothing moves).
        assert_eq!(
            fmu.set(c, &[vr("V_m")], &[fmu.get(c, &[vr("V_m")]).1[0] - 2.0]),
            OK
        );
        let moved = fmu.get(c, &unknowns).1;
        for k in 0..7 {
            assert!(
                (base[k] - moved[k] - d[k]).abs() <= 1e-12 * base[k].abs().max(1.0),
                "{id} {k}"
            );
        }
        // Unknowns must be outputs, knowns inputs.
        // SAFETY: as above.
        unsafe { assert_eq!(dir(c, &vr("V_m"), 1, &1, 1, &1.0, d.as_mut_ptr()), ERROR) };
        fmu.free(c);
    }
}

#[test]
fn pad_friction_can_change_between_steps() {
    // mu from 0.35 to 0.25 at t = 0.5 s: the force follows the new design from there on.
    for (design, p1) in test_designs().into_iter().take(2) {
        for id in ModelId::ALL {
            let fmu = Fmu::load(id);
            let name = format!("mu-{design}-{id}");
            let c = fmu.instantiate(&name);
            fmu.set_design(c, &p1);
            let f: DebugLogging = fmu.sym("fmi2SetDebugLogging");
            // SAFETY: valid arguments.
            unsafe { assert_eq!(f(c, 1, 1, [c"logAll".as_ptr()].as_ptr()), OK) };
            fmu.initialize(c);
            let p2 = Parameters { mu: 0.25, ..p1 };
            // 320-bit reference in the paper's coordinates: the state carries over.
            let (s1, s2) = (id.state_space(&p1), id.state_space(&p2));
            let (r1, r2) = (big_step(&s1, 1e-3), big_step(&s2, 1e-3));
            let n = s1.order();
            let mut x = vec![big(0.0); n];
            let (mut worst, mut peak) = (0f64, 0f64);
            for k in 0..1000 {
                if k == 500 {
                    assert_eq!(fmu.set(c, &[vr("mu")], &[0.25]), OK);
                }
                let (r, s) = if k < 500 { (&r1, &s1) } else { (&r2, &s2) };
                assert_eq!(fmu.set(c, &[vr("V_m")], &[12.0]), OK);
                assert_eq!(fmu.step(c, f64::from(k) * 1e-3, 1e-3), OK);
                x = r.advance(&x, 12.0, 0.0);
                let f_c = big_output(s, 0, &x);
                let got = fmu.get(c, &[vr("F_c"), vr("T_b")]).1;
                worst = worst.max((got[0] - f_c).abs());
                peak = peak.max(f_c.abs());
                let mu = if k < 500 { 0.35 } else { 0.25 };
                assert_eq!(got[1], 2.0 * mu * ewb::brake_fmu::DEFAULT_R_EFF * got[0]);
            }
            assert!(worst <= 1e-13 * peak, "{id}: {:e}", worst / peak);
            assert!(
                logged(&name, "mu changed from 0.35 to 0.25 at t = 0.5"),
                "{:?}",
                messages(&name)
            );
            // logAll names the C function first, as every message does.
            for text in [
                "fmi2SetReal: mu changed from 0.35 to 0.25 at t = 0.5",
                "fmi2DoStep: 0.5 + 0.001 s",
            ] {
                assert!(
                    messages(&name).iter().any(|m| m.ends_with(text)),
                    "{text}: {:?}",
                    messages(&name)
                );
            }
            fmu.free(c);
        }
    }
}

/// A ramp whose end value overflows (1e308 V rising at 1e308 V/s over 1 s) is refused before
/// the step, naming the input, and nothing changes: V_m reads back, the instance's own state
/// serialises and is accepted back, and the state from before goes on (the step returned
/// fmi2OK with V_m = inf, after which GetReal failed and the blob was refused).
#[test]
fn a_ramp_that_overflows_is_refused() {
    let fmu = Fmu::load(ModelId::Rom6);
    let derivs: Derivs = fmu.sym("fmi2SetRealInputDerivatives");
    let c = fmu.instantiate("ramp-overflow");
    fmu.initialize(c);
    assert_eq!(fmu.set(c, &[vr("V_m")], &[1e308]), OK);
    let before = fmu.new_state(c);
    // SAFETY: arrays of one element.
    let s = unsafe { derivs(c, [vr("V_m")].as_ptr(), 1, [1].as_ptr(), [1e308].as_ptr()) };
    assert_eq!(s, OK);
    assert_eq!(fmu.step(c, 0.0, 1.0), ERROR);
    assert!(
        logged(
            "ramp-overflow",
            "V_m = 1e308 ramping at 1e308 per second over 1.0 s would end at inf"
        ),
        "{:?}",
        messages("ramp-overflow")
    );
    let (status, v) = fmu.get(c, &vrs(&["V_m", "F_c"]));
    assert_eq!((status, v[0]), (OK, 1e308));
    let after = fmu.new_state(c);
    let blob = fmu.serialize(c, after).unwrap();
    let mut back = std::ptr::null_mut();
    assert_eq!(fmu.deserialize(c, &blob, &mut back), OK);
    assert_eq!(fmu.set_state(c, before), OK);
    assert_eq!(fmu.step(c, 0.0, 1e-3), OK);
    fmu.free(c);
}
