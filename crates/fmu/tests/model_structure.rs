//! ModelStructure checked by perturbation through the C ABI: every output that changes when
//! an input changes at a communication point, and every initial unknown that changes when a
//! known of Initialization Mode changes, is listed among its dependencies. The listed
//! dependencies are read off the model's matrices (crates/fmu/src/brake_fmu/structure.rs);
//! here the FMU itself answers.

use ewb::ModelId;
use ewb::brake_fmu::described_info as info;
use ewb::fmi::variables::{Causality, FmuInfo, Kind, Value, ValueReference};
use ewb_test_support::fmi2::*;

type SetB = SetI;

fn real_outputs(info: &FmuInfo) -> Vec<u32> {
    info.with_causality(Causality::Output)
        .into_iter()
        .map(|v| v.0)
        .collect()
}

fn listed(deps: &[(ValueReference, Vec<ValueReference>)], unknown: u32, known: u32) -> bool {
    deps.iter()
        .any(|(u, d)| u.0 == unknown && d.iter().any(|k| k.0 == known))
}

/// V_drive is V_m clamped: it changes with V_m at once, and so it is listed (it listed X_w).
/// F_req changes no output until the ECU samples it in the next step.
#[test]
fn outputs_change_with_an_input_only_where_listed() {
    for id in ModelId::ALL {
        let info = info(id);
        let outputs = real_outputs(&info);
        let fmu = Fmu::load(id);
        for control in [1, 2] {
            let name = format!("structure-{id}-{control}");
            let c = fmu.instantiate(&name);
            assert_eq!(fmu.set_int(c, &[vr("control")], &[control]), OK);
            fmu.initialize(c);
            for k in 0..20 {
                assert_eq!(fmu.set(c, &vrs(&["V_m", "F_req"]), &[6.0, 2000.0]), OK);
                assert_eq!(fmu.step(c, f64::from(k) * 1e-3, 1e-3), OK);
            }
            let before = fmu.get(c, &outputs).1;
            for (input, value) in [("V_m", 3.0), ("F_req", 500.0)] {
                assert_eq!(fmu.set(c, &[vr(input)], &[value]), OK);
                let after = fmu.get(c, &outputs).1;
                for ((&o, b), a) in outputs.iter().zip(&before).zip(&after) {
                    if a != b {
                        assert!(
                            listed(&info.output_dependencies, o, vr(input)),
                            "{id}, control {control}: {} changed with {input} but does not list it",
                            info.variables[o as usize].name
                        );
                    }
                }
                if input == "V_m" && control == 1 {
                    let v_drive = outputs.iter().position(|&o| o == vr("V_drive")).unwrap();
                    assert_ne!(before[v_drive], after[v_drive], "{id}: V_drive follows V_m");
                }
                assert_eq!(fmu.set(c, &vrs(&["V_m", "F_req"]), &[6.0, 2000.0]), OK);
            }
            fmu.free(c);
        }
    }
}

/// A changed value for one known of Initialization Mode: a Real times 1.01 (or 1e-3 where
/// it is 0), another item of an Enumeration or Integer, the other Boolean.
fn perturbed(info: &FmuInfo, vr: u32, value: f64) -> Option<f64> {
    match &info.variables[vr as usize].kind {
        Kind::Real { .. } if value == 0.0 => Some(1e-3),
        Kind::Real { .. } => Some(value * 1.01),
        Kind::Integer { .. } => Some(3.0),
        Kind::Enumeration { .. } => Some(if value == 1.0 { 2.0 } else { 1.0 }),
        Kind::Boolean => Some(if value == 0.0 { 1.0 } else { 0.0 }),
        _ => None,
    }
}

/// An instance at a base point (voltage or force mode, with or without clearance, generic
/// start values and inputs) with one known changed, after initialization: the initial
/// unknowns, or None if the FMU refuses the change (contact = linear with a clearance).
fn initial_values(
    fmu: &Fmu,
    info: &FmuInfo,
    base: (i32, f64),
    change: Option<(u32, f64)>,
    unknowns: &[u32],
) -> Option<Vec<f64>> {
    let set_b: SetB = fmu.sym("fmi2SetBoolean");
    let name = format!("initial-{}-{base:?}-{change:?}", info.model_identifier);
    let c = fmu.instantiate(&name);
    let (control, x_gap) = base;
    let mut ok = fmu.set_int(c, &[vr("control")], &[control]) == OK;
    ok &= fmu.set(c, &vrs(&["V_m", "F_req", "x_gap"]), &[5.0, 100.0, x_gap]) == OK;
    if x_gap == 0.0 {
        for (k, &s) in info.states.iter().enumerate() {
            ok &= fmu.set(c, &[s.0], &[1e-4 * (k as f64 + 1.0)]) == OK;
        }
    }
    assert!(ok, "{name}: {:?}", messages(&name));
    let mut accepted = true;
    if let Some((known, value)) = change {
        accepted = match &info.variables[known as usize].kind {
            Kind::Real { .. } => fmu.set(c, &[known], &[value]) <= WARNING,
            Kind::Boolean => {
                // SAFETY: one-element arrays.
                unsafe { set_b(c, &known, 1, &(value as i32)) <= WARNING }
            }
            _ => fmu.set_int(c, &[known], &[value as i32]) <= WARNING,
        };
    }
    accepted = accepted
        && fmu.setup(c) == OK
        && fmu.one("fmi2EnterInitializationMode", c) == OK
        && fmu.one("fmi2ExitInitializationMode", c) == OK;
    let values = accepted.then(|| fmu.get(c, unknowns).1);
    fmu.free(c);
    values
}

/// Each known of Initialization Mode (inputs, parameters, the states' start values)
/// perturbed at four base points: what changes beyond rounding is listed. T_b depends on no input, so a
/// master sees no algebraic loop through the vehicle at initialization (with no
/// dependencies listed, T_b depended on everything, F_req included).
#[test]
fn initial_unknowns_change_only_with_listed_knowns() {
    for id in ModelId::ALL {
        let info = info(id);
        let fmu = Fmu::load(id);
        let initial: Vec<(ValueReference, Vec<ValueReference>)> = info
            .initial_dependencies
            .iter()
            .map(|(u, d)| (*u, d.clone().expect("dependencies listed")))
            .collect();
        let unknowns: Vec<u32> = initial.iter().map(|(u, _)| u.0).collect();
        let t_b = initial.iter().find(|(u, _)| u.0 == vr("T_b")).unwrap();
        assert!(
            !t_b.1.iter().any(|k| k.0 == vr("F_req") || k.0 == vr("V_m")),
            "{id}: T_b lists an input"
        );
        let knowns: Vec<u32> = (0..info.variables.len() as u32)
            .filter(|&k| {
                let v = &info.variables[k as usize];
                matches!(v.causality, Causality::Input | Causality::Parameter)
                    || info.states.iter().any(|s| s.0 == k)
            })
            .collect();
        let mut changes = 0;
        for base in [(1, 0.0), (2, 0.0), (1, 1e-4), (2, 1e-4)] {
            let reference = initial_values(&fmu, &info, base, None, &unknowns).unwrap();
            for &known in &knowns {
                let is_state = info.states.iter().any(|s| s.0 == known);
                if is_state && base.1 > 0.0 {
                    continue;
                }
                let start = if is_state {
                    let k = info.states.iter().position(|s| s.0 == known).unwrap();
                    1e-4 * (k as f64 + 1.0)
                } else {
                    match known {
                        k if k == vr("V_m") => 5.0,
                        k if k == vr("F_req") => 100.0,
                        k if k == vr("x_gap") => base.1,
                        k if k == vr("control") => f64::from(base.0),
                        _ => match &info.variables[known as usize].start {
                            Some(Value::Real(x)) => *x,
                            Some(Value::Integer(i)) => f64::from(*i),
                            Some(Value::Boolean(b)) => f64::from(u8::from(*b)),
                            _ => continue,
                        },
                    }
                };
                let Some(value) = perturbed(&info, known, start) else {
                    continue;
                };
                let Some(changed) =
                    initial_values(&fmu, &info, base, Some((known, value)), &unknowns)
                else {
                    continue;
                };
                for ((&u, a), b) in unknowns.iter().zip(&changed).zip(&reference) {
                    // Beyond rounding: ROM 3 steps in coordinates of its own, so a start
                    // value of theta_m moves F_c by an ulp through X_w = e + X_q.
                    if (a - b).abs() > 1e-9 * a.abs().max(b.abs()) {
                        changes += 1;
                        assert!(
                            listed(&initial, u, known),
                            "{id} at {base:?}: {} changed with {} but does not list it",
                            info.variables[u as usize].name,
                            info.variables[known as usize].name
                        );
                    }
                }
            }
        }
        // The perturbations reach the unknowns (the test is not vacuous).
        assert!(changes > 50, "{id}: {changes} changes");
    }
}
