//! The built FMUs (target/fmu, from ./build_fmu.sh) imported with the `fmi` crate, a second
//! importer besides fmpy: instantiate, set parameters, step, compare with the library.

use ewb::{ModelId, Parameters, Stepper};
use ewb_test_support::fmi2::vr;
use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::instance::{CoSimulation, Common};
use fmi::traits::FmiImport;
use std::path::PathBuf;

fn fmu_path(id: ModelId) -> PathBuf {
    let p = PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/../.."))
        .join(format!("target/fmu/{}.fmu", id.name()));
    assert!(
        p.exists(),
        "{} is missing: run ./build_fmu.sh first",
        p.display()
    );
    p
}

#[test]
fn every_fmu_steps_like_the_library() {
    // A design away from the defaults: K_a and mu changed through fmi2SetReal.
    let p = Parameters {
        k_a: 5e8,
        mu: 0.3,
        ..Parameters::default()
    };
    let k_a_vr = vr("K_a");
    let mu_vr = vr("mu");
    for id in ModelId::ALL {
        let import: Fmi2Import = fmi::import::from_path(fmu_path(id)).unwrap();
        assert_eq!(import.model_description().fmi_version, "2.0");
        let mut cs = import.instantiate_cs("ewb-test", false, true).unwrap();
        cs.setup_experiment(None, 0.0, None).ok().unwrap();
        cs.set_real(&[k_a_vr, mu_vr], &[p.k_a, p.mu]).ok().unwrap();
        // The paper's equations for every X_w, as the library's linear stepper.
        cs.set_integer(&[vr("contact")], &[1]).ok().unwrap();
        cs.enter_initialization_mode().ok().unwrap();
        cs.exit_initialization_mode().ok().unwrap();
        let mut reference = Stepper::new(id.realization(&p));
        let (mut t, h) = (0.0, 1e-3);
        for k in 0..500 {
            let u = if k < 250 { 12.0 } else { -3.0 };
            cs.set_real(&[vr("V_m")], &[u]).ok().unwrap();
            cs.do_step(t, h, true).ok().unwrap();
            t += h;
            reference.step(u, 0.0, h).unwrap();
            let mut y = [0.0; 2];
            cs.get_real(&[vr("F_c"), vr("T_b")], &mut y).ok().unwrap();
            let f_c = reference.outputs(u)[0];
            assert_eq!(y[0], f_c, "{id} step {k}");
            assert_eq!(
                y[1],
                2.0 * p.mu * ewb::brake_fmu::DEFAULT_R_EFF * f_c,
                "{id} T_b"
            );
        }
        let mut n = [0];
        cs.get_integer(&[vr("n_faces")], &mut n).ok().unwrap();
        assert_eq!(n, [2]);
        let mut r = [0.0];
        cs.get_real(&[vr("r_eff")], &mut r).ok().unwrap();
        assert_eq!(r, [ewb::brake_fmu::DEFAULT_R_EFF]);
        cs.terminate().ok().unwrap();
    }
}
