//! Directional, adjoint and output derivatives: the model's matrices and the stepper's rates.

use crate::*;
use ewb::ModelId;
use ewb_test_support::fmi3::*;

/// Model Exchange at a state in contact: the directional derivatives of the state
/// derivatives with respect to the states are the columns of A (the model's own matrices, not
/// the FMU's), the adjoint ones with a unit seed its rows; the output F_c's are C's row;
/// with respect to V_m, B and D.
#[test]
fn directional_and_adjoint_derivatives_are_the_models_matrices() {
    let p = ewb::design::Design::default().parameters;
    for id in ModelId::ALL {
        let fmu = Fmu3::load(id);
        let ss = id.state_space_in(&p, ewb::Pads::Contact);
        let c = fmu.me(6000 + id.index());
        assert_eq!(fmu.set(c, "V_m", 12.0), OK);
        assert_eq!(fmu.enter_init(c, 0.0), OK);
        assert_eq!(fmu.one(c, "fmi3ExitInitializationMode"), OK);
        assert_eq!(fmu.update(c).0, OK);
        assert_eq!(fmu.one(c, "fmi3EnterContinuousTimeMode"), OK);
        let n = id.order();
        let states: Vec<u32> = id.states().iter().map(|s| fmu.vr(s)).collect();
        let derivatives: Vec<u32> = id
            .states()
            .iter()
            .map(|s| fmu.vr(&format!("der({s})")))
            .collect();
        // A state in contact: X_w > 0 (theta_m > 0 in ROMs 5 and 6).
        let x = vec![1e-4; n];
        // SAFETY: an array of the model's order.
        assert_eq!(
            unsafe { fmu.sym::<Vector>("fmi3SetContinuousStates")(c, x.as_ptr() as *mut f64, n) },
            OK
        );
        for j in 0..n {
            let mut seed = vec![0.0; n];
            seed[j] = 1.0;
            let column = fmu.derivative(c, false, &derivatives, &states, &seed);
            let row = fmu.derivative(c, true, &derivatives, &states, &seed);
            for i in 0..n {
                assert_eq!(column[i], ss.a[(i, j)], "{id} dA[{i},{j}]");
                assert_eq!(row[i], ss.a[(j, i)], "{id} adjoint A[{j},{i}]");
            }
        }
        let v_m = [fmu.vr("V_m")];
        let db = fmu.derivative(c, false, &derivatives, &v_m, &[1.0]);
        assert_eq!(db, ss.b.iter().copied().collect::<Vec<_>>(), "{id} B");
        let f_c = [fmu.vr("F_c")];
        let dc = fmu.derivative(c, true, &f_c, &states, &[1.0]);
        assert_eq!(
            dc,
            ss.c.row(0).iter().copied().collect::<Vec<_>>(),
            "{id} C of F_c"
        );
        fmu.free(c);
    }
}

/// Co-Simulation: fmi3GetOutputDerivatives equals C (A x + B u) of the library's hybrid
/// stepper after the same steps, and the directional derivative of F_c with respect to V_m
/// is D of F_c (0: F_c has no feed-through).
#[test]
fn output_derivatives_are_the_steppers() {
    let p = ewb::design::Design::default().parameters;
    for id in ModelId::ALL {
        let fmu = Fmu3::load(id);
        let c = fmu.cs(7000 + id.index(), false, None);
        assert_eq!(fmu.enter_init(c, 0.0), OK);
        assert_eq!(fmu.one(c, "fmi3ExitInitializationMode"), OK);
        let mut reference =
            ewb::HybridStepper::new(id, &p, ewb::ContactLaw::Unilateral, 12.0).unwrap();
        // As the FMU steps it: with its design's shared ladders.
        reference.share_ladders();
        let mut t = 0.0;
        for k in 0..50 {
            assert_eq!(fmu.set(c, "V_m", 12.0), OK);
            let end = f64::from(k + 1) * 1e-3;
            assert_eq!(fmu.do_step(c, t, end - t).status, OK);
            reference.step(12.0, 0.0, end - t).unwrap();
            t = end;
        }
        let vrs = [fmu.vr("F_c"), fmu.vr("theta_m")];
        let mut out = [f64::NAN; 2];
        // SAFETY: arrays of two.
        let s = unsafe {
            fmu.sym::<OutputDerivatives>("fmi3GetOutputDerivatives")(
                c,
                vrs.as_ptr(),
                2,
                [1, 1].as_ptr(),
                out.as_mut_ptr(),
                2,
            )
        };
        assert_eq!(s, OK);
        let want = [
            reference.output_derivative(0, 12.0, 0.0),
            reference.output_derivative(ewb::brake::THETA_M, 12.0, 0.0),
        ];
        assert_eq!(out, want, "{id}");
        let d = fmu.derivative(c, false, &[fmu.vr("F_c")], &[fmu.vr("V_m")], &[1.0]);
        assert_eq!(d, [reference.stepper().model().d[0]], "{id}");
        fmu.free(c);
    }
}
