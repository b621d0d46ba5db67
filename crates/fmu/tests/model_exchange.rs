//! Model Exchange through the raw C ABI: the ME state machine, derivatives against the
//! library's matrices, and A, B, C, D read back from the FMU by directional derivatives.
// Matrix entries read best by index.
#![allow(clippy::needless_range_loop)]

use ewb::brake::OUTPUTS;
use ewb::brake_fmu::info;
use ewb::fmi::sys::*;
use ewb::{ModelId, Parameters, Stepper};
use ewb_test_support::fmi2::*;

type DirDeriv = DirectionalDerivative;

#[test]
fn derivatives_and_matrices_come_from_the_fmu() {
    let p = Parameters::default();
    for id in ModelId::ALL {
        let fmu = Fmu::load(id);
        let name = format!("me-{id}");
        let c = fmu.instantiate_me(&name);
        let info = info(id);
        let n = info.states.len();
        assert_eq!(n, id.order());
        fmu.initialize(c); // -> EventMode
        assert_eq!(
            fmu.step(c, 0.0, 1e-3),
            ERROR,
            "DoStep is Co-Simulation only"
        );
        assert!(logged(&name, "fmi2DoStep: illegal call in state EventMode"));
        assert_eq!(fmu.one("fmi2Reset", c), OK);
        fmu.initialize(c);
        let mut event = fmi2EventInfo::default();
        let nds: NewDiscrete = fmu.sym("fmi2NewDiscreteStates");
        // SAFETY: a valid pointer.
        unsafe { assert_eq!(nds(c, &mut event), OK) };
        assert_eq!(
            (event.newDiscreteStatesNeeded, event.nextEventTimeDefined),
            (0, 0)
        );
        assert_eq!(fmu.one("fmi2EnterContinuousTimeMode", c), OK);
        // Some state and input: the derivatives are A x + B u with the library's matrices.
        let x: Vec<f64> = (0..n)
            .map(|k| 1e-3 * (k as f64 + 1.0) * if k % 2 == 0 { 1.0 } else { -2.0 })
            .collect();
        let (set_x, get_x, get_dx): (SetVector, Vector, Vector) = (
            fmu.sym("fmi2SetContinuousStates"),
            fmu.sym("fmi2GetContinuousStates"),
            fmu.sym("fmi2GetDerivatives"),
        );
        let mut dx = vec![0.0; n];
        let mut back = vec![0.0; n];
        // SAFETY: arrays of n.
        unsafe {
            assert_eq!(set_x(c, x.as_ptr(), n), OK);
            assert_eq!(get_x(c, back.as_mut_ptr(), n), OK);
            assert_eq!(fmu.set(c, &[vr("V_m")], &[7.0]), OK);
            assert_eq!(get_dx(c, dx.as_mut_ptr(), n), OK);
            assert_eq!(set_x(c, x.as_ptr(), n + 1), ERROR, "a wrong nx");
        }
        assert_eq!(back, x);
        let ss = id.state_space(&p);
        let xv = nalgebra::DVector::from_vec(x.clone());
        let expected = &ss.a * &xv + &ss.b * 7.0;
        for k in 0..n {
            assert!(
                (dx[k] - expected[k]).abs() <= 1e-12 * expected[k].abs().max(1e-300),
                "{id} der {k}"
            );
        }
        assert_eq!(fmu.one("fmi2Reset", c), OK);
        fmu.initialize(c);
        // A, B, C, D read from the FMU itself, column by column.
        let dir: DirDeriv = fmu.sym("fmi2GetDirectionalDerivative");
        let derivatives = info.derivatives();
        let outputs = vrs(&OUTPUTS);
        let knowns: Vec<u32> = info.states.iter().map(|s| s.0).chain([vr("V_m")]).collect();
        for (j, &known) in knowns.iter().enumerate() {
            let unknowns: Vec<u32> = derivatives
                .iter()
                .map(|d| d.0)
                .chain(outputs.iter().copied())
                .collect();
            let mut col = vec![f64::NAN; unknowns.len()];
            // SAFETY: arrays of the given lengths.
            unsafe {
                assert_eq!(
                    dir(
                        c,
                        unknowns.as_ptr(),
                        unknowns.len(),
                        &known,
                        1,
                        &1.0,
                        col.as_mut_ptr()
                    ),
                    OK
                );
            }
            for k in 0..n {
                let want = if j < n { ss.a[(k, j)] } else { ss.b[k] };
                assert_eq!(col[k], want, "{id} A/B ({k}, {j})");
            }
            for (i, _) in OUTPUTS.iter().enumerate() {
                let want = if j < n { ss.c[(i, j)] } else { ss.d[i] };
                assert_eq!(col[n + i], want, "{id} C/D ({i}, {j})");
            }
        }
        assert_eq!(fmu.one("fmi2EnterEventMode", c), OK);
        assert_eq!(fmu.one("fmi2Terminate", c), OK);
        fmu.free(c);
    }
}

#[test]
fn the_initial_state_can_be_set_in_co_simulation_too() {
    // theta_m starts at 100 rad (the pads already applied): the FMU starts from there.
    let p = Parameters::default();
    for id in [ModelId::Benchmark, ModelId::Rom3, ModelId::Rom6] {
        let fmu = Fmu::load(id);
        let c = fmu.instantiate(&format!("x0-{id}"));
        assert_eq!(fmu.set(c, &[vr("theta_m")], &[100.0]), OK);
        // The paper's equations for every X_w, as the library's linear stepper.
        assert_eq!(fmu.set_int(c, &[vr("contact")], &[1]), OK);
        fmu.initialize(c);
        let mut reference = Stepper::new(id.realization(&p));
        let mut x0 = vec![0.0; id.order()];
        x0[id.states().iter().position(|s| *s == "theta_m").unwrap()] = 100.0;
        reference.set_state(&x0);
        assert_eq!(fmu.get(c, &[vr("F_c")]).1[0], reference.outputs(0.0)[0]);
        for k in 0..100 {
            assert_eq!(fmu.set(c, &[vr("V_m")], &[3.0]), OK);
            assert_eq!(fmu.step(c, f64::from(k) * 1e-3, 1e-3), OK);
            reference.step(3.0, 0.0, 1e-3).unwrap();
            assert_eq!(
                fmu.get(c, &[vr("F_c")]).1[0],
                reference.outputs(3.0)[0],
                "{id} step {k}"
            );
        }
        // In Co-Simulation der(theta_m) is the rate of theta_m: omega_m, exactly.
        let got = fmu.get(c, &[vr_of(id, "der(theta_m)"), vr("omega_m")]).1;
        assert_eq!(got[0], got[1], "{id}");
        // After initialization a state is an output like the others.
        assert_eq!(fmu.set(c, &[vr("theta_m")], &[1.0]), ERROR);
        fmu.free(c);
    }
}

/// FMI 2.0 section 3.2.3: in Continuous-Time Mode only fmi2SetReal of continuous inputs;
/// fmi2SetInteger (and Boolean, String) and tunable parameters change at events. They were
/// accepted there.
#[test]
fn continuous_time_mode_takes_continuous_inputs_only() {
    let fmu = Fmu::load(ModelId::Rom6);
    let nds: NewDiscrete = fmu.sym("fmi2NewDiscreteStates");
    // Each refusal in an instance of its own (a refused call ends in the Error state).
    for (name, refused, message) in [
        ("ct-mode-n_faces", "n_faces", "fmi2SetInteger"),
        ("ct-mode-mu", "mu", "changes only in Event Mode"),
    ] {
        let c = fmu.instantiate_me(name);
        fmu.initialize(c);
        let mut event = fmi2EventInfo::default();
        // SAFETY: a valid pointer.
        unsafe { assert_eq!(nds(c, &mut event), OK) };
        assert_eq!(fmu.one("fmi2EnterContinuousTimeMode", c), OK);
        assert_eq!(fmu.set(c, &[vr("V_m")], &[6.0]), OK, "a continuous input");
        let status = match refused {
            "n_faces" => fmu.set_int(c, &[vr(refused)], &[2]),
            _ => fmu.set(c, &[vr(refused)], &[0.3]),
        };
        assert_eq!(status, ERROR, "{name}");
        assert!(logged(name, message), "{:?}", messages(name));
        fmu.free(c);
    }
    // In Event Mode mu is tunable.
    let c = fmu.instantiate_me("event-mode-mu");
    fmu.initialize(c);
    assert_eq!(fmu.set(c, &[vr("mu")], &[0.3]), OK);
    fmu.free(c);
}
