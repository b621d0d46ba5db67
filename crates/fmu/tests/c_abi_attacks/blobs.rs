//! Edited state blobs: a restored blob passes every check fmi2Set* makes.

use super::*;

/// The serialised FMU state, parsed by its documented layout (format 3,
/// crates/fmi-export/src/snapshot.rs): magic (8), version (4), model identifier and GUID (u32
/// length + bytes each), interface (1), state (1), time (8), stop flag (1) [+ stop and start
/// time (8 + 8)], the values by type: Real (u32 n + n f64), Integer (u32 n + n i32), Boolean
/// (u32 n + n bytes), String (u32 n + n texts); the Real inputs' rates (u32 n + n f64), model
/// flag (1) [+ u32 m + m f64], FNV-1a 64 checksum (8).
struct Blob {
    bytes: Vec<u8>,
    interface_at: usize,
    time_at: usize,
    reals_at: usize,
    integers_at: usize,
    rates_at: usize,
    model_at: usize,
}

/// A variable's position among the variables of its base type: where its value is in the
/// blob's array of that type.
fn slot(id: ModelId, name: &str) -> usize {
    let info = info(id);
    let vr = info.value_reference(name).unwrap().index();
    let base = info.variables[vr].kind.base_type();
    info.variables[..vr]
        .iter()
        .filter(|v| v.kind.base_type() == base)
        .count()
}

impl Blob {
    fn parse(bytes: &[u8]) -> Blob {
        let u32_at = |at: usize| u32::from_le_bytes(bytes[at..at + 4].try_into().unwrap()) as usize;
        let mut at = 12;
        for _ in 0..2 {
            at += 4 + u32_at(at);
        }
        let interface_at = at;
        let time_at = at + 2;
        at += 10;
        at += if bytes[at] == 1 { 17 } else { 1 };
        let reals_at = at + 4;
        at += 4 + 8 * u32_at(at);
        let integers_at = at + 4;
        at += 4 + 4 * u32_at(at);
        at += 4 + u32_at(at);
        assert_eq!(u32_at(at), 0, "no String variables");
        at += 4;
        let rates_at = at + 4;
        at += 4 + 8 * u32_at(at);
        assert_eq!(bytes[at], 1, "a state with a model");
        let model_at = at + 5;
        Blob {
            bytes: bytes.to_vec(),
            interface_at,
            time_at,
            reals_at,
            integers_at,
            rates_at,
            model_at,
        }
    }

    /// The bytes with one f64 replaced and the checksum recomputed.
    fn with_f64(&self, at: usize, value: f64) -> Vec<u8> {
        let mut b = self.bytes.clone();
        b[at..at + 8].copy_from_slice(&value.to_le_bytes());
        reseal(b)
    }

    /// The bytes with one i32 replaced and the checksum recomputed.
    fn with_i32(&self, at: usize, value: i32) -> Vec<u8> {
        let mut b = self.bytes.clone();
        b[at..at + 4].copy_from_slice(&value.to_le_bytes());
        reseal(b)
    }

    fn with_byte(&self, at: usize, value: u8) -> Vec<u8> {
        let mut b = self.bytes.clone();
        b[at] = value;
        reseal(b)
    }
}

#[test]
fn a_restored_blob_passes_the_checks_of_fmi2_set() {
    // Before: n_faces = 2.5 and actuation = 7 were restored; fmi2GetInteger then said 2.
    // Since format 3 an Integer is an i32 in the blob: 2.5 cannot be written at all.
    for id in [ModelId::Benchmark, ModelId::Rom3, ModelId::Rom6] {
        let fmu = Fmu::load(id);
        let name = format!("blob-{id}");
        let c = fmu.instantiate(&name);
        fmu.initialize(c);
        assert_eq!(fmu.set(c, &[vr("V_m")], &[12.0]), OK);
        assert_eq!(fmu.step(c, 0.0, 0.1), OK);
        let state = fmu.new_state(c);
        let blob = Blob::parse(&fmu.serialize(c, state).unwrap());
        let value_at = |name: &str| blob.reals_at + 8 * slot(id, name);
        let integer_at = |name: &str| blob.integers_at + 4 * slot(id, name);
        let mut edits: Vec<(String, Vec<u8>, String)> = Vec::new();
        for v in [1000, -5, 0, i32::MAX] {
            edits.push((
                format!("n_faces {v}"),
                blob.with_i32(integer_at("n_faces"), v),
                format!("n_faces = {v} is not allowed"),
            ));
        }
        for v in [0, 7, i32::MIN] {
            edits.push((
                format!("actuation {v}"),
                blob.with_i32(integer_at("actuation"), v),
                format!("actuation = {v} is not allowed"),
            ));
        }
        edits.push((
            "K_a".into(),
            blob.with_f64(value_at("K_a"), -1.0),
            "K_a = -1.0 is not allowed".into(),
        ));
        edits.push((
            "time".into(),
            blob.with_f64(blob.time_at, f64::NAN),
            "time NaN is not finite".into(),
        ));
        edits.push((
            "interface".into(),
            blob.with_byte(blob.interface_at, 5),
            "interface code 5".into(),
        ));
        edits.push((
            "state".into(),
            blob.with_byte(blob.interface_at + 1, 9),
            "state code 9 names no FMI state".into(),
        ));
        edits.push((
            "ME state in CS".into(),
            blob.with_byte(blob.interface_at + 1, 7),
            "in state EventMode, which a Co-Simulation instance".into(),
        ));
        let ramp_of_output = blob.rates_at + 8 * slot(id, "F_c");
        edits.push((
            "derivative".into(),
            blob.with_f64(ramp_of_output, 1.0),
            "derivative of F_c = 1.0 is not allowed".into(),
        ));
        // The model's numbers: the Model Exchange mode, the controller's four (zeros in
        // voltage mode), the stepper's mode, then the stepper's state (n high parts, n low
        // parts).
        let stepper_at = blob.model_at + 8 * 5;
        edits.push((
            "ME mode".into(),
            blob.with_f64(blob.model_at, 7.0),
            "the saved Model Exchange mode 7.0 is neither 0".into(),
        ));
        edits.push((
            "controller in voltage mode".into(),
            blob.with_f64(blob.model_at + 16, 3.0),
            "is not allowed in voltage mode".into(),
        ));
        edits.push((
            "mode".into(),
            blob.with_f64(stepper_at, 0.5),
            "the saved mode 0.5 is neither 0".into(),
        ));
        edits.push((
            "lifted at rest".into(),
            blob.with_f64(stepper_at, 1.0),
            "the saved mode (lifted) does not fit the saved state".into(),
        ));
        edits.push((
            "model inf".into(),
            blob.with_f64(stepper_at + 8 + 8, f64::INFINITY),
            "number 1 of the saved state is inf: it must be finite".into(),
        ));
        let n = id.order();
        edits.push((
            "model lo".into(),
            blob.with_f64(stepper_at + 8 + 8 * n, 1.0),
            "state 0 of the saved state".into(),
        ));
        for (what, bytes, message) in &edits {
            let victim_name = format!("{name}-{what}");
            let victim = fmu.instantiate(&victim_name);
            fmu.initialize(victim);
            let mut out = std::ptr::null_mut();
            assert_eq!(
                fmu.deserialize(victim, bytes, &mut out),
                ERROR,
                "{id}: {what}"
            );
            assert!(out.is_null());
            assert!(
                logged(&victim_name, message),
                "{id}: {what}: {:?}",
                messages(&victim_name)
            );
            fmu.free(victim);
        }
        // The editing itself is sound: the unedited blob, resealed, is accepted.
        let mut out = std::ptr::null_mut();
        assert_eq!(
            fmu.deserialize(c, &reseal(blob.bytes.clone()), &mut out),
            OK
        );
        fmu.free(c);
    }
}
