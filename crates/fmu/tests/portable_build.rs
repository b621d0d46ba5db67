//! The shipped libraries (target/binaries/linux64, built by ./build_fmu.sh against glibc 2.17
//! with cargo-zigbuild) behave bit for bit like the native build of the same code: the same
//! Co-Simulation run, Model Exchange derivatives and serialised FMU state.

use ewb::ModelId;
use ewb_test_support::fmi2::*;

/// Outputs of a 12 V / -4 V run, ME derivatives at a few states, and a state blob.
fn behaviour(fmu: &Fmu) -> (Vec<u64>, Vec<u64>, Vec<u8>) {
    let c = fmu.instantiate(&format!("portable-{}", fmu.id));
    fmu.initialize(c);
    let run: Vec<u64> = fmu.run(c, 2000).iter().map(|v| v.to_bits()).collect();
    let blob = {
        let s = fmu.new_state(c);
        fmu.serialize(c, s).unwrap()
    };
    fmu.free(c);
    let me = fmu.instantiate_me(&format!("portable-me-{}", fmu.id));
    fmu.initialize(me);
    assert_eq!(fmu.one("fmi2EnterContinuousTimeMode", me), OK);
    let mut derivatives = Vec::new();
    for k in 0..5 {
        let x: Vec<f64> = (0..fmu.id.order())
            .map(|j| 1e-4 * (k * 7 + j) as f64)
            .collect();
        assert_eq!(fmu.set_states(me, &x), OK);
        assert_eq!(fmu.set(me, &[vr("V_m")], &[k as f64 - 1.5]), OK);
        let (status, dx) = fmu.derivatives(me);
        assert_eq!(status, OK);
        derivatives.extend(dx.iter().map(|v| v.to_bits()));
        derivatives.push(fmu.get(me, &[vr("F_c")]).1[0].to_bits());
    }
    fmu.free(me);
    (run, derivatives, blob)
}

#[test]
fn the_shipped_libraries_behave_bit_for_bit_like_the_native_build() {
    let shipped_dir = std::path::Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../.."))
        .join("target/binaries/linux64");
    for id in ModelId::ALL {
        let path = shipped_library(&shipped_dir, id.name());
        assert!(
            path.exists(),
            "{} is missing: run ./build_fmu.sh first",
            path.display()
        );
        let (native, shipped) = (Fmu::load_native(id), Fmu::load_from(id, &path));
        let version = |f: &Fmu| f.sym::<Version>("fmi2GetVersion") as usize;
        assert_ne!(
            version(&native),
            version(&shipped),
            "{id}: two libraries, not one loaded twice"
        );
        assert_eq!(behaviour(&native), behaviour(&shipped), "{id}");
    }
}
