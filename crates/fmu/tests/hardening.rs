//! Hardening through the raw C ABI: many instances on many threads, every kind of bad
//! parameter. The long runs are in `long_run.rs`.

use ewb::ModelId;
use ewb::brake::parameters::{REAL_PARAMETERS, Range};
use ewb_test_support::fmi2::*;

/// F_c of one instance with its own design (K_a differs by instance) over 2000 steps.
fn run_design(fmu: &Fmu, name: &str, k: usize) -> Vec<f64> {
    let c = fmu.instantiate(name);
    assert_eq!(fmu.set(c, &[vr("K_a")], &[5e8 + 1e7 * k as f64]), OK);
    fmu.initialize(c);
    let y = fmu.run(c, 2000);
    fmu.free(c);
    y
}

#[test]
fn eight_instances_on_eight_threads_equal_serial_runs() {
    for id in ModelId::ALL {
        let fmu = Fmu::load(id);
        let serial: Vec<Vec<f64>> = (0..8)
            .map(|k| run_design(&fmu, &format!("serial8-{id}-{k}"), k))
            .collect();
        let parallel: Vec<Vec<f64>> = std::thread::scope(|s| {
            let handles: Vec<_> = (0..8)
                .map(|k| {
                    let fmu = &fmu;
                    s.spawn(move || run_design(fmu, &format!("thread8-{id}-{k}"), k))
                })
                .collect();
            handles.into_iter().map(|h| h.join().unwrap()).collect()
        });
        assert_eq!(serial, parallel, "{id}");
        assert_ne!(serial[0], serial[1], "the designs differ");
    }
}

#[test]
fn every_bad_parameter_is_named_and_reset_recovers() {
    let fmu = Fmu::load(ModelId::Benchmark);
    let mut tried = 0;
    for (k, p) in REAL_PARAMETERS.iter().enumerate() {
        let vr = vr(ewb::brake::parameters::REAL_PARAMETERS[k].name);
        let mut bad = vec![f64::NAN, f64::INFINITY, f64::NEG_INFINITY, -1.0, -1e300];
        match p.range {
            Range::Positive => bad.push(0.0),
            Range::NonNegative => {}
            Range::Fraction => bad.extend([0.0, 1.5]),
            Range::AcuteAngle => bad.extend([0.0, std::f64::consts::FRAC_PI_2, 3.0]),
            Range::Within(min, max) => bad.extend([min - 1.0, max * 2.0]),
            Range::AtLeast(min) => bad.push(min / 2.0),
        }
        for v in bad {
            let name = format!("bad-{}-{v}", p.name);
            let c = fmu.instantiate(&name);
            assert_eq!(fmu.set(c, &[vr], &[v]), ERROR, "{} = {v}", p.name);
            assert!(
                logged(&name, &format!("{} = ", p.name)),
                "{}: {:?}",
                p.name,
                messages(&name)
            );
            // Usable again after fmi2Reset, with the start values.
            assert_eq!(fmu.one("fmi2Reset", c), OK);
            fmu.initialize(c);
            assert!(fmu.run(c, 10).iter().all(|y| y.is_finite()));
            fmu.free(c);
            tried += 1;
        }
    }
    for (vr, v, what) in [
        (vr("r_eff"), -0.1, "r_eff"),
        (vr("r_eff"), 0.0, "r_eff"),
        (vr("r_eff"), f64::NAN, "r_eff"),
    ] {
        let name = format!("bad-{what}-{v}");
        let c = fmu.instantiate(&name);
        assert_eq!(fmu.set(c, &[vr], &[v]), ERROR);
        assert!(logged(&name, what), "{:?}", messages(&name));
        fmu.free(c);
        tried += 1;
    }
    for (vr, v, what) in [
        (vr("n_faces"), 0, "n_faces"),
        (vr("n_faces"), -3, "n_faces"),
        (vr("n_faces"), 17, "n_faces"),
        (vr("actuation"), 0, "actuation"),
        (vr("actuation"), 3, "actuation"),
    ] {
        let name = format!("bad-{what}-{v}");
        let c = fmu.instantiate(&name);
        assert_eq!(fmu.set_int(c, &[vr], &[v]), ERROR);
        assert!(
            logged(&name, &format!("{what} = {v}")),
            "{:?}",
            messages(&name)
        );
        fmu.free(c);
        tried += 1;
    }
    // A self-locking wedge is a warning, and the instance runs (its force grows unbounded).
    let c = fmu.instantiate("self-locking");
    assert_eq!(fmu.set(c, &[vr("mu")], &[0.5]), WARNING);
    assert!(logged("self-locking", "mu = 0.5 >= tan(alpha)"));
    fmu.initialize(c);
    assert!(fmu.run(c, 10).iter().all(|y| y.is_finite()));
    fmu.free(c);
    println!("bad parameter values tried: {tried}, each refused with its name");
}
