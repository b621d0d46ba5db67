//! Balanced reduction of the paper design against the figures computed independently in
//! 60-digit arithmetic (issue 36's table: a 12 V step from rest, 0 to 2 s at 1 ms).
use ewb_analysis::comparison::{Experiment, responses};
use ewb_analysis::reduction::balanced::Method;
use ewb_analysis::reduction::{Outputs, reduce};
use ewb_models::design::Design;

#[test]
fn the_paper_design_reduces_as_the_60_digit_reference_does() {
    let design = Design::default();
    let experiment = Experiment::default();
    let (w, h) = responses(&design, &experiment);
    let r = reduce(&design, &experiment, (&w, &h)).unwrap();
    let want = [31_140.0, 25_773.0, 1.963, 0.02264, 0.02264];
    for (got, want) in r.hankel_singular_values.iter().zip(want) {
        assert!(
            (got - want).abs() <= 1e-3 * want,
            "HSV {got} against {want}"
        );
    }
    let row = |method, order| {
        r.models
            .iter()
            .find(|m| m.method == method && m.order == order && m.outputs == Outputs::ClampingForce)
            .unwrap()
    };
    // (method, order, RMSE [N], H-infinity error [N/V], bound [N/V]).
    for (method, order, rmse, hinf, bound) in [
        (Method::Truncation, 2, 34.9, 3.93, 4.02),
        (Method::Residualisation, 2, 5.18, 3.93, 4.02),
        (Method::Truncation, 3, 2.4e-9, 0.0453, 0.0906),
        (Method::Residualisation, 3, 2.4e-9, 0.0453, 0.0906),
    ] {
        let m = row(method, order);
        for (name, got, want) in [
            ("RMSE", m.rmse, rmse),
            ("H-infinity", m.hinf_error, hinf),
            ("bound", m.bound, bound),
        ] {
            assert!(
                (got - want).abs() <= 0.02 * want,
                "{method:?} {order} {name}: {got} against {want}"
            );
        }
    }
    // BT of order 2 dips below zero after the step (-23.2 N for 95 ms).
    let bt2 = row(Method::Truncation, 2);
    assert!((bt2.min_f_c + 23.2).abs() < 0.5, "{}", bt2.min_f_c);
    // The bound certifies order 2 within 1 % of the 35.3 kN peak (4.02 N/V x 12 V = 48 N).
    assert_eq!(r.least_order, Some(2));
    // ROM 6's H-infinity error: 548 N/V.
    let rom6 = r
        .rom_hinf_errors
        .iter()
        .find(|(id, _)| *id == ewb_models::ModelId::Rom6)
        .unwrap()
        .1
        .unwrap();
    assert!((rom6 - 548.0).abs() < 0.02 * 548.0, "{rom6}");
    // SPA's feed-through: 3.93 N/V.
    assert!((row(Method::Residualisation, 2).feedthrough - 3.93).abs() < 0.02);
}
