//! `ewb-fmu`: what only the FMU side knows. `ewb-fmu model-description` writes the FMUs'
//! modelDescription.xml files from the one table of variables (build_fmu.sh checks the
//! committed ones against it).

use ewb::fmu_files::{self, FmiVersion};
use std::process::ExitCode;

const USAGE: &str = "\
usage: ewb-fmu model-description [--fmi-version 2|3] [--model ID] [--out DIR]
       ewb-fmu terminals --model ID

model-description prints one FMU's modelDescription.xml (FMI 2.0 unless --fmi-version 3),
or with --out writes DIR/ID.xml for the given model or, without --model, for all eight FMUs.
terminals prints the FMI 3.0 FMU's terminalsAndIcons.xml. ID: EwbBenchmark, EwbRom1 ...
EwbRom6, or QuarterVehicle (the vehicle to brake with them).";

/// One FMU's modelDescription.xml by identifier, of FMI `version` (2 or 3).
fn description_of(id: &str, version: u32) -> Result<String, String> {
    let version = if version == 3 {
        FmiVersion::V3
    } else {
        FmiVersion::V2
    };
    fmu_files::model_description(id, version)
}

fn terminals(args: &[String]) -> Result<String, String> {
    match args {
        [flag, id] if flag == "--model" => {
            Ok(fmu_files::terminals_and_icons(id)?.trim_end().to_string())
        }
        _ => Err("terminals takes --model ID".into()),
    }
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let result = match args.split_first() {
        Some((command, rest)) if command == "model-description" => model_description(rest),
        Some((command, rest)) if command == "terminals" => terminals(rest),
        Some((help, _)) if matches!(help.as_str(), "-h" | "--help" | "help") => {
            Ok(USAGE.to_string())
        }
        Some((other, _)) => Err(format!(
            "unknown command {other:?}: the commands are model-description and terminals"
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
    let (mut model, mut out, mut version) = (None, None, 2);
    let mut it = args.iter();
    while let Some(arg) = it.next() {
        let value = it.next().cloned().ok_or(format!("{arg} needs a value"));
        match arg.as_str() {
            "--model" => model = Some(value?),
            "--out" => out = Some(value?),
            "--fmi-version" => {
                version = match value?.as_str() {
                    "2" => 2,
                    "3" => 3,
                    other => {
                        return Err(format!(
                            "--fmi-version {other:?} is not allowed: it is 2 or 3"
                        ));
                    }
                }
            }
            other => return Err(format!("unknown option {other:?}")),
        }
    }
    match (model, out) {
        (Some(id), None) => Ok(description_of(&id, version)?.trim_end().to_string()),
        (None, None) => Err("give --model, --out or both".into()),
        (model, Some(dir)) => {
            let ids = model.map(|m| vec![m]).unwrap_or_else(|| {
                fmu_files::identifiers()
                    .into_iter()
                    .map(String::from)
                    .collect()
            });
            std::fs::create_dir_all(&dir).map_err(|e| format!("cannot create {dir}: {e}"))?;
            let mut written = Vec::new();
            for id in ids {
                let xml = description_of(&id, version)?;
                let path = format!("{dir}/{id}.xml");
                std::fs::write(&path, xml).map_err(|e| format!("cannot write {path}: {e}"))?;
                written.push(path);
            }
            Ok(format!("wrote {}", written.join(", ")))
        }
    }
}
