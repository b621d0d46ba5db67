//! The hybrid stepper's own tests (the FMUs' are in crates/fmu/tests).
use super::*;

#[test]
fn the_clamped_input_is_cut_where_it_meets_the_limit() {
    let s = HybridStepper::new(
        ModelId::Rom6,
        &Parameters::default(),
        ContactLaw::Linear,
        12.0,
    )
    .unwrap();
    // 10 V rising at 4000 V/s meets 12 V at 0.5 ms.
    let (pieces, count) = s.pieces(10.0, 4000.0, 1e-3);
    assert_eq!(count, 2);
    assert!((pieces[0].0 - 5e-4).abs() < 1e-15);
    assert_eq!((pieces[0].1, pieces[0].2), (10.0, 4000.0));
    assert_eq!((pieces[1].1, pieces[1].2), (12.0, 0.0));
    let (held, count) = s.pieces(20.0, 0.0, 1e-3);
    assert_eq!(held[..count], [(1e-3, 12.0, 0.0)]);
    // From beyond one limit to beyond the other: three pieces.
    assert_eq!(s.pieces(-20.0, 40_000.0, 1e-3).1, 3);
}

/// ROM 3 with a stiff screw (a mode near -1e15 rad/s) from rest under 12 V: X_w rises
/// from 0 and never goes below it, so the unilateral law steps as the linear law does.
/// The modal form's slow modes drifted by about 1e-6 of their terms from the exact X_w,
/// and every step was refused as chatter.
#[test]
fn a_stiff_rom3_leaves_rest_as_the_linear_law_does() {
    let designs = [
        ("K_a", 7.5e10),
        ("K_a", 2.4e10),
        ("K_a", 5.62e11),
        ("D_a", 1e-6),
    ];
    for (name, value) in designs {
        let mut p = Parameters::default();
        match name {
            "K_a" => p.k_a = value,
            _ => p.d_a = value,
        }
        for h in [1e-3, 1e-5, 1e-8] {
            let new = |law| HybridStepper::new(ModelId::Rom3, &p, law, 12.0).unwrap();
            let (mut linear, mut unilateral) =
                (new(ContactLaw::Linear), new(ContactLaw::Unilateral));
            for k in 0..20 {
                linear.step(12.0, 0.0, h).unwrap();
                unilateral
                    .step(12.0, 0.0, h)
                    .unwrap_or_else(|e| panic!("{name} = {value}, h = {h}, step {k}: {e}"));
                let (x_l, x_u) = (linear.output(TRAVEL, 12.0), unilateral.output(TRAVEL, 12.0));
                assert!(x_l >= 0.0, "{name} = {value}: the linear X_w = {x_l} < 0");
                assert!(
                    (x_u - x_l).abs() <= 1e-12 * x_l.abs(),
                    "{name} = {value}, h = {h}, step {k}: X_w {x_u} against {x_l}"
                );
            }
            assert_eq!(unilateral.switches(), 0);
        }
    }
}

/// One huge 12 V step from rest: the pads never lift, so the unilateral law gives the
/// linear law's steady state. Its lifted mode, which this step never enters, overflows
/// over such a step (a free wedge's ramp); preparing it failed the step.
#[test]
fn a_huge_step_in_contact_reaches_the_steady_state_under_both_laws() {
    let p = Parameters::default();
    for id in ModelId::ALL {
        for h in [1e3, 1e18, 1e300] {
            let new = |law| HybridStepper::new(id, &p, law, 12.0).unwrap();
            let (mut linear, mut unilateral) =
                (new(ContactLaw::Linear), new(ContactLaw::Unilateral));
            let Ok(()) = linear.step(12.0, 0.0, h) else {
                continue;
            };
            unilateral
                .step(12.0, 0.0, h)
                .unwrap_or_else(|e| panic!("{id}, h = {h:e}: {e}"));
            assert_eq!(unilateral.pads(), Pads::Contact, "{id}, h = {h:e}");
            let (f_l, f_u) = (linear.output(0, 12.0), unilateral.output(0, 12.0));
            assert!(
                (f_u - f_l).abs() <= 1e-9 * f_l.abs() && f_l > 1e5,
                "{id}, h = {h:e}: F_c {f_u} against {f_l}"
            );
        }
    }
}

#[test]
fn chatter_advice_depends_on_what_a_shorter_step_does() {
    let real = HybridError::Chatter {
        h: 1e-3,
        switches: 60,
    }
    .to_string();
    assert!(real.contains("use a shorter step"), "{real}");
    let unresolved = HybridError::Chatter {
        h: 1e-3,
        switches: 0,
    }
    .to_string();
    assert!(unresolved.contains("does not help"), "{unresolved}");
}

#[test]
fn a_saved_mode_must_fit_its_state() {
    let mut s = HybridStepper::new(
        ModelId::Benchmark,
        &Parameters::default(),
        ContactLaw::Unilateral,
        12.0,
    )
    .unwrap();
    let mut saved = s.save();
    assert_eq!(saved[0], 0.0, "at rest the pads touch");
    saved[0] = 1.0;
    assert!(s.restore(&saved).unwrap_err().contains("does not fit"));
    saved[0] = 0.5;
    assert!(s.restore(&saved).unwrap_err().contains("neither 0"));
}
