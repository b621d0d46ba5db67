//! `ewb`: the EWB models from the command line.

use ewb_models::parameters::Actuation;
use ewb_models::{ModelId, OUTPUTS, Parameters, models::INPUT};
use serde_json::json;
use std::process::ExitCode;

/// The usage text, with the model IDs and actuation names from the models' own tables.
fn usage() -> String {
    let models: Vec<&str> = ModelId::ALL.iter().map(|m| m.name()).collect();
    let actuations: Vec<String> = Actuation::NAMES.iter().map(|n| format!("{n:?}")).collect();
    format!(
        "\
usage: ewb matrices --model ID [--design FILE.toml] [--set NAME=VALUE]...
       ewb models [--json]

Prints the continuous-time state-space matrices of one model as JSON:
{{\"model\", \"states\", \"inputs\", \"outputs\", \"A\", \"B\", \"C\", \"D\"}} (row-major).

  --model ID         {models}
  --design FILE      a TOML design file: any of the parameters by name (SI units, alpha
                     in rad, actuation = {actuations});
                     the others keep the paper design's values
  --set NAME=VALUE   overrides one parameter (after --design); repeatable

(The FMUs' modelDescription.xml files come from `ewb-fmu model-description`.)

models prints the model IDs, one a line; with --json, each model's order, states, what it
neglects and why, its equations, and facts of the paper design (eigenvalues, stiffness,
the longest stable explicit-Euler step, F_c of a 12 V step).
",
        models = models.join(", "),
        actuations = actuations.join(" | ")
    )
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    match run(&args) {
        Ok(out) => {
            println!("{out}");
            ExitCode::SUCCESS
        }
        Err(Failure::Usage(msg)) => {
            eprintln!("ewb: {msg}\n\n{}", usage());
            ExitCode::from(2)
        }
        Err(Failure::Input(msg)) => {
            eprintln!("ewb: {msg}");
            ExitCode::from(1)
        }
    }
}

enum Failure {
    /// The command line is malformed.
    Usage(String),
    /// The command line is well-formed but names a bad value, file or design.
    Input(String),
}

fn run(args: &[String]) -> Result<String, Failure> {
    let (command, rest) = args
        .split_first()
        .ok_or_else(|| Failure::Usage("no command given".into()))?;
    match command.as_str() {
        "matrices" => matrices(rest),
        "model-description" => Err(Failure::Usage(
            "model-description is a command of ewb-fmu, which knows the FMUs: \
             cargo run --release --bin ewb-fmu -- model-description --out modelDescription"
                .into(),
        )),
        "models" => models(rest),
        "-h" | "--help" | "help" => Ok(usage().trim_end().to_string()),
        other => Err(Failure::Usage(format!(
            "unknown command {other:?}: the commands are matrices and models"
        ))),
    }
}

fn models(args: &[String]) -> Result<String, Failure> {
    match args {
        [] => Ok(ModelId::ALL.map(|m| m.name()).join("\n")),
        [flag] if flag == "--json" => {
            let catalog =
                ewb_models::catalog::catalog(&Parameters::default()).map_err(Failure::Input)?;
            serde_json::to_string_pretty(&catalog).map_err(|e| Failure::Input(e.to_string()))
        }
        other => Err(Failure::Usage(format!(
            "models takes --json or nothing, not {other:?}"
        ))),
    }
}

fn matrices(args: &[String]) -> Result<String, Failure> {
    let mut model = None;
    let mut design = None;
    let mut sets = Vec::new();
    let mut it = args.iter();
    while let Some(arg) = it.next() {
        let mut value = |flag: &str| {
            it.next()
                .cloned()
                .ok_or_else(|| Failure::Usage(format!("{flag} needs a value")))
        };
        match arg.as_str() {
            "--model" => model = Some(value("--model")?),
            "--design" => design = Some(value("--design")?),
            "--set" => sets.push(value("--set")?),
            other => return Err(Failure::Usage(format!("unknown option {other:?}"))),
        }
    }
    let name = model.ok_or_else(|| Failure::Usage("--model is required".into()))?;
    let id = ModelId::parse(&name).map_err(Failure::Input)?;
    let mut p = match design {
        None => Parameters::default(),
        Some(path) => {
            let text = std::fs::read_to_string(&path)
                .map_err(|e| Failure::Input(format!("cannot read design file {path}: {e}")))?;
            Parameters::from_toml(&text)
                .map_err(|e| Failure::Input(format!("design file {path}: {e}")))?
        }
    };
    for s in &sets {
        let (k, v) = s
            .split_once('=')
            .ok_or_else(|| Failure::Usage(format!("--set takes NAME=VALUE, got {s:?}")))?;
        p.set_by_name(k.trim(), v.trim()).map_err(Failure::Input)?;
    }
    let warnings = id.validate(&p).map_err(|e| Failure::Input(e.to_string()))?;
    for w in warnings {
        eprintln!("ewb: warning: {w}");
    }
    let ss = id.state_space(&p);
    let rows = |m: &nalgebra::DMatrix<f64>| -> Vec<Vec<f64>> {
        m.row_iter().map(|r| r.iter().copied().collect()).collect()
    };
    let column =
        |v: &nalgebra::DVector<f64>| -> Vec<Vec<f64>> { v.iter().map(|x| vec![*x]).collect() };
    let out = json!({
        "model": id.name(),
        "states": id.states(),
        "inputs": [INPUT],
        "outputs": OUTPUTS,
        "A": rows(&ss.a),
        "B": column(&ss.b),
        "C": rows(&ss.c),
        "D": column(&ss.d),
    });
    Ok(serde_json::to_string_pretty(&out).expect("JSON of numbers and strings"))
}
