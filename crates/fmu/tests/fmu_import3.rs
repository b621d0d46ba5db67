//! The FMI 3.0 FMUs (target/fmu3, from ./build_fmu.sh) imported with the Rust `fmi` crate, a
//! second importer besides fmpy: without Event Mode a step is the library's hybrid step, bit
//! for bit; with Event Mode and early return the crate's master stops at each lift-off and
//! re-contact, handles it in Event Mode, and meets the same values at the communication
//! points to 1e-12 of each output's peak.
//!
//! fmi-schema 0.8, which the crate parses descriptions with, refuses two things of the
//! standard that these descriptions have (fmpy's validation, against the standard's schema,
//! accepts them): a Float64 variable's `unit`, `displayUnit` and `nominal` (it knows only
//! `declaredType`), and BaseUnit's `A` and `K` (it reads `a` and `k`). The description is
//! handed to the crate without the three and with the two in lower case; the binaries, and
//! everything else of the FMU, are as shipped.

use ewb::ModelId;
use ewb::hybrid::{ContactLaw, HybridStepper};
use fmi::EventFlags;
use fmi::fmi3::import::Fmi3Import;
use fmi::fmi3::{CoSimulation, Common, Fmi3Model, GetSet};
use fmi::traits::FmiImport;
use std::path::PathBuf;

fn fmu_path(id: &str) -> PathBuf {
    let p = PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/../.."))
        .join(format!("target/fmu3/{id}.fmu"));
    assert!(
        p.exists(),
        "{} is missing: run ./build_fmu.sh first",
        p.display()
    );
    p
}

/// The FMU unpacked, its description with fmi-schema 0.8's spelling of `A` and `K`.
fn import(id: &str) -> Fmi3Import {
    let file = std::fs::File::open(fmu_path(id)).unwrap();
    let dir = tempfile::Builder::new()
        .prefix("ewb-fmi3")
        .tempdir()
        .unwrap();
    zip::ZipArchive::new(file).unwrap().extract(&dir).unwrap();
    let xml = std::fs::read_to_string(dir.path().join("modelDescription.xml")).unwrap();
    assert!(xml.contains("<BaseUnit"));
    let respelt: String = xml
        .lines()
        .map(|line| {
            let trimmed = line.trim_start();
            if trimmed.starts_with("<BaseUnit") {
                line.replace(" A=\"", " a=\"").replace(" K=\"", " k=\"")
            } else if trimmed.starts_with("<Float64") {
                without(line, &["unit", "displayUnit", "nominal"])
            } else {
                line.to_string()
            }
        })
        .collect::<Vec<_>>()
        .join("\n");
    Fmi3Import::new(dir, &respelt).unwrap()
}

/// An XML element's line without the named attributes.
fn without(line: &str, names: &[&str]) -> String {
    let mut out = line.to_string();
    for name in names {
        let key = format!(" {name}=\"");
        if let Some(at) = out.find(&key) {
            let end = out[at + key.len()..].find('"').unwrap() + at + key.len() + 1;
            out.replace_range(at..end, "");
        }
    }
    out
}

fn vr(id: ModelId, name: &str) -> u32 {
    ewb::brake_fmu::info(id).value_reference(name).unwrap().0
}

/// Apply, retract, apply again: lift-off and re-contact within 1 s.
fn voltage(t: f64) -> f64 {
    if !(0.1 - 1e-12..0.35 - 1e-12).contains(&t) {
        12.0
    } else {
        -12.0
    }
}

/// The F_c and X_w at the communication points of a 1 s run of 1 ms steps, and how many
/// steps returned early.
fn run(import: &Fmi3Import, id: ModelId, event_mode: bool) -> (Vec<[f64; 2]>, usize) {
    let mut cs = import
        .instantiate_cs("ewb-fmi3", false, true, event_mode, event_mode, &[])
        .unwrap();
    cs.enter_initialization_mode(None, 0.0, None).unwrap();
    cs.exit_initialization_mode().unwrap();
    let mut flags = EventFlags::default();
    if event_mode {
        cs.update_discrete_states(&mut flags).unwrap();
        cs.enter_step_mode().unwrap();
    }
    let (outputs, v_m) = ([vr(id, "F_c"), vr(id, "X_w")], vr(id, "V_m"));
    let (mut t, mut rows, mut early_returns) = (0.0, Vec::new(), 0);
    for k in 0..1000 {
        let end = f64::from(k + 1) * 1e-3;
        cs.set_float64(&[v_m], &[voltage(t)]).unwrap();
        loop {
            let (mut event, mut terminate, mut early, mut last) = (false, false, false, 0.0);
            cs.do_step(
                t,
                end - t,
                true,
                &mut event,
                &mut terminate,
                &mut early,
                &mut last,
            )
            .unwrap();
            assert!(!terminate, "{id}");
            if !early {
                t = end;
                break;
            }
            assert!(event && last > t && last < end, "{id}: {t} {last}");
            early_returns += 1;
            t = last;
            cs.enter_event_mode().unwrap();
            cs.update_discrete_states(&mut flags).unwrap();
            assert!(!flags.discrete_states_need_update, "{id}");
            cs.enter_step_mode().unwrap();
        }
        let mut y = [0.0; 2];
        cs.get_float64(&outputs, &mut y).unwrap();
        rows.push(y);
    }
    cs.terminate().unwrap();
    (rows, early_returns)
}

#[test]
fn every_fmu_steps_like_the_library_with_and_without_event_mode() {
    let p = ewb::design::Design::default().parameters;
    for id in ModelId::ALL {
        let import = import(id.name());
        assert_eq!(import.model_description().fmi_version, "3.0");
        let (plain, none) = run(&import, id, false);
        assert_eq!(none, 0, "{id}: no early return without Event Mode");
        // The library: the same exact hybrid step, F_c and X_w (rows 0 and 1 of OUTPUTS).
        let mut reference = HybridStepper::new(id, &p, ContactLaw::Unilateral, 12.0).unwrap();
        // As the FMU steps it: with its design's shared ladders.
        reference.share_ladders();
        for (k, row) in plain.iter().enumerate() {
            // The master's steps: from one point to the next, as `run` takes them.
            let (t, end) = (k as f64 * 1e-3, (k + 1) as f64 * 1e-3);
            let t = if k == 0 { 0.0 } else { t };
            reference.step(voltage(t), 0.0, end - t).unwrap();
            let u = voltage(t);
            assert_eq!(
                *row,
                [reference.output(0, u), reference.output(1, u)],
                "{id} step {k}"
            );
        }
        let (events, early_returns) = run(&import, id, true);
        assert!(
            early_returns >= 2,
            "{id}: lift-off and re-contact, {early_returns}"
        );
        for c in 0..2 {
            let peak = plain.iter().map(|r| r[c].abs()).fold(0.0, f64::max);
            let worst = plain
                .iter()
                .zip(&events)
                .map(|(a, b)| (a[c] - b[c]).abs())
                .fold(0.0, f64::max);
            assert!(
                worst <= 1e-12 * peak,
                "{id} output {c}: {worst:e} of {peak:e}"
            );
        }
    }
}

/// QuarterVehicle through the crate, FMI 3.0 against FMI 2.0: a held brake torque, the speed
/// and distance equal bit for bit after every step.
#[test]
fn the_vehicle_steps_as_its_fmi2_fmu() {
    use fmi::fmi2::import::Fmi2Import;
    use fmi::fmi2::instance::{CoSimulation as Cs2, Common as Common2};
    let import3 = import("QuarterVehicle");
    let path2 = fmu_path("QuarterVehicle")
        .to_string_lossy()
        .replace("target/fmu3/", "target/fmu/");
    let import2: Fmi2Import = fmi::import::from_path(path2).unwrap();
    let md = ewb::vehicle_fmu::model_description();
    let vr = |name: &str| -> u32 {
        let at = md
            .find(&format!("name=\"{name}\" valueReference=\""))
            .unwrap();
        let rest = &md[at + name.len() + 24..];
        rest[..rest.find('"').unwrap()].parse().unwrap()
    };
    let (t_b, v, distance) = (vr("T_b"), vr("v"), vr("distance"));
    let mut cs3 = import3
        .instantiate_cs("vehicle3", false, true, false, false, &[])
        .unwrap();
    cs3.enter_initialization_mode(None, 0.0, None).unwrap();
    cs3.exit_initialization_mode().unwrap();
    let mut cs2 = import2.instantiate_cs("vehicle2", false, true).unwrap();
    cs2.setup_experiment(None, 0.0, None).ok().unwrap();
    cs2.enter_initialization_mode().ok().unwrap();
    cs2.exit_initialization_mode().ok().unwrap();
    let mut t = 0.0;
    for k in 0..2000 {
        let end = f64::from(k + 1) * 1e-3;
        cs3.set_float64(&[t_b], &[600.0]).unwrap();
        cs2.set_real(&[t_b], &[600.0]).ok().unwrap();
        let (mut event, mut terminate, mut early, mut last) = (false, false, false, 0.0);
        cs3.do_step(
            t,
            end - t,
            true,
            &mut event,
            &mut terminate,
            &mut early,
            &mut last,
        )
        .unwrap();
        cs2.do_step(t, end - t, true).ok().unwrap();
        let (mut y3, mut y2) = ([0.0; 2], [0.0; 2]);
        cs3.get_float64(&[v, distance], &mut y3).unwrap();
        cs2.get_real(&[v, distance], &mut y2).ok().unwrap();
        assert_eq!(y3, y2, "step {k}");
        t = end;
    }
}
