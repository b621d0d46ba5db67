//! One trace of bits that every platform's library must give alike.

use crate::*;
use ewb::ModelId;
use ewb_test_support::fmi3::*;

/// Every output as bits after each step: voltage mode with and without Event Mode (lift-off
/// and re-contact), force-request mode with Event Mode at steps of 4 T_ctrl, Model Exchange's
/// derivatives, indicator and nominals, and a serialised state.
fn trace(id: ModelId, lines: &mut Vec<String>) {
    let fmu = Fmu3::load(id);
    for event_mode in [false, true] {
        let c = fmu.cs(5000 + id.index(), event_mode, None);
        assert_eq!(fmu.enter_init(c, 0.0), OK);
        assert_eq!(fmu.one(c, "fmi3ExitInitializationMode"), OK);
        if event_mode {
            fmu.handle_event_after_init(c);
        }
        let mut t = 0.0;
        for k in 0..500 {
            let v = if t < 0.1 {
                12.0
            } else if t < 0.35 {
                -12.0
            } else {
                12.0
            };
            assert_eq!(fmu.set(c, "V_m", v), OK);
            let end = f64::from(k + 1) * 1e-3;
            loop {
                let s = fmu.do_step(c, t, end - t);
                assert_eq!(s.status, OK);
                t = s.time;
                lines.push(format!(
                    "{id} voltage {event_mode} {k} {}: {}",
                    bits(&[t]),
                    bits(&fmu.get(c, &OUTPUTS).1)
                ));
                if s.event {
                    fmu.handle_event(c);
                }
                if !s.early {
                    break;
                }
            }
        }
        lines.push(format!("{id} blob {event_mode}: {:?}", fmu.serialize(c)));
        fmu.free(c);
    }
    // Force-request mode, 4 ms steps, early returns at every instant.
    let c = fmu.cs(5100 + id.index(), true, None);
    let control = fmu.vr("control");
    // SAFETY: arrays of one.
    assert_eq!(
        unsafe { fmu.sym::<SetI64>("fmi3SetInt64")(c, &control, 1, &2, 1) },
        OK
    );
    assert_eq!(fmu.enter_init(c, 0.0), OK);
    assert_eq!(fmu.one(c, "fmi3ExitInitializationMode"), OK);
    fmu.handle_event_after_init(c);
    let mut t = 0.0;
    for k in 0..100 {
        let end = f64::from(k + 1) * 4e-3;
        loop {
            assert_eq!(fmu.set(c, "F_req", if t < 0.2 { 4000.0 } else { 0.0 }), OK);
            let s = fmu.do_step(c, t, end - t);
            assert_eq!(s.status, OK);
            t = s.time;
            lines.push(format!(
                "{id} force {k} {}: {}",
                bits(&[t]),
                bits(&fmu.get(c, &OUTPUTS).1)
            ));
            if s.event {
                fmu.handle_event(c);
            }
            if !s.early {
                break;
            }
        }
    }
    fmu.free(c);
    // Model Exchange at two states: derivatives, indicator, nominals.
    let c = fmu.me(5200 + id.index());
    assert_eq!(fmu.set(c, "V_m", 12.0), OK);
    assert_eq!(fmu.enter_init(c, 0.0), OK);
    assert_eq!(fmu.one(c, "fmi3ExitInitializationMode"), OK);
    assert_eq!(fmu.update(c).0, OK);
    assert_eq!(fmu.one(c, "fmi3EnterContinuousTimeMode"), OK);
    let n = id.order();
    for scale in [1e-6, -1e-6] {
        let x: Vec<f64> = (0..n).map(|k| scale * (k as f64 + 1.0)).collect();
        let (mut dx, mut z, mut nominal) = (vec![0.0; n], vec![0.0; 1], vec![0.0; n]);
        // SAFETY: arrays of the lengths passed.
        unsafe {
            assert_eq!(
                fmu.sym::<Vector>("fmi3SetContinuousStates")(c, x.as_ptr() as *mut f64, n),
                OK
            );
            assert_eq!(
                fmu.sym::<Vector>("fmi3GetContinuousStateDerivatives")(c, dx.as_mut_ptr(), n),
                OK
            );
            assert_eq!(
                fmu.sym::<Vector>("fmi3GetEventIndicators")(c, z.as_mut_ptr(), 1),
                OK
            );
            assert_eq!(
                fmu.sym::<Vector>("fmi3GetNominalsOfContinuousStates")(c, nominal.as_mut_ptr(), n),
                OK
            );
        }
        lines.push(format!(
            "{id} me {scale}: {} | {} | {}",
            bits(&dx),
            bits(&z),
            bits(&nominal)
        ));
    }
    fmu.free(c);
}

#[test]
fn every_platform_gives_the_same_bits() {
    let mut lines = Vec::new();
    for id in ModelId::ALL {
        trace(id, &mut lines);
    }
    assert!(lines.len() > 7 * 1100, "{}", lines.len());
    if let Some(path) = std::env::var_os("EWB_TRACE3_WRITE") {
        std::fs::write(&path, lines.join("\n") + "\n").unwrap();
        return;
    }
    match std::env::var_os("EWB_TRACE3_COMPARE") {
        Some(paths) => {
            for path in std::env::split_paths(&paths) {
                let theirs = std::fs::read_to_string(&path)
                    .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
                let theirs: Vec<&str> = theirs.lines().collect();
                assert_eq!(theirs.len(), lines.len(), "{}", path.display());
                for (k, (a, b)) in lines.iter().zip(&theirs).enumerate() {
                    assert_eq!(a, b, "line {k} differs from {}", path.display());
                }
            }
        }
        None => {
            let mut again = Vec::new();
            for id in ModelId::ALL {
                trace(id, &mut again);
            }
            assert_eq!(again, lines, "one process, two traces");
        }
    }
}
