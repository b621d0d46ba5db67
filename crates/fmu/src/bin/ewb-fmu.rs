//! `ewb-fmu`: what only the FMU side knows. `ewb-fmu model-description` writes the FMUs'
//! modelDescription.xml files from the one table of variables (build_fmu.sh checks the
//! committed ones against it).

use ewb::ModelId;
use std::process::ExitCode;

const USAGE: &str = "\
usage: ewb-fmu model-description [--model ID] [--out DIR]

Prints one FMU's modelDescription.xml, or with --out writes DIR/ID.xml for the given model
or, without --model, for all eight FMUs. ID: EwbBenchmark, EwbRom1 ... EwbRom6, or
QuarterVehicle (the vehicle to brake with them).";

/// The vehicle FMU's identifier.
const VEHICLE: &str = "QuarterVehicle";

/// One FMU's modelDescription.xml by identifier.
fn description_of(id: &str) -> Result<String, String> {
    if id == VEHICLE {
        return Ok(ewb::vehicle_fmu::model_description());
    }
    ModelId::parse(id)
        .map(ewb::brake_fmu::model_description)
        .map_err(|e| format!("{e}, or {VEHICLE}"))
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let result = match args.split_first() {
        Some((command, rest)) if command == "model-description" => model_description(rest),
        Some((help, _)) if matches!(help.as_str(), "-h" | "--help" | "help") => {
            Ok(USAGE.to_string())
        }
        Some((other, _)) => Err(format!(
            "unknown command {other:?}: the command is model-description"
        )),
        None => Err("no command given".into()),
    };
    match result {
        Ok(out) => {
            println!("{out}");
            ExitCode::SUCCESS
        }
        Err(msg) => {
            eprintln!("ewb-fmu: {msg}\n\n{USAGE}");
            ExitCode::from(2)
        }
    }
}

fn model_description(args: &[String]) -> Result<String, String> {
    let (mut model, mut out) = (None, None);
    let mut it = args.iter();
    while let Some(arg) = it.next() {
        let value = it.next().cloned().ok_or(format!("{arg} needs a value"));
        match arg.as_str() {
            "--model" => model = Some(value?),
            "--out" => out = Some(value?),
            other => return Err(format!("unknown option {other:?}")),
        }
    }
    match (model, out) {
        (Some(id), None) => Ok(description_of(&id)?.trim_end().to_string()),
        (None, None) => Err("give --model, --out or both".into()),
        (model, Some(dir)) => {
            let ids = model.map(|m| vec![m]).unwrap_or_else(|| {
                let mut all: Vec<String> =
                    ModelId::ALL.iter().map(|m| m.name().to_string()).collect();
                all.push(VEHICLE.to_string());
                all
            });
            std::fs::create_dir_all(&dir).map_err(|e| format!("cannot create {dir}: {e}"))?;
            let mut written = Vec::new();
            for id in ids {
                let xml = description_of(&id)?;
                let path = format!("{dir}/{id}.xml");
                std::fs::write(&path, xml).map_err(|e| format!("cannot write {path}: {e}"))?;
                written.push(path);
            }
            Ok(format!("wrote {}", written.join(", ")))
        }
    }
}
