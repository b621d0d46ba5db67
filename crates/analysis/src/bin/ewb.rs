//! `ewb`: the EWB models from the command line.

use ewb_analysis::comparison::{self, Experiment, InputKind};
use ewb_analysis::design_file::DesignFile;
use ewb_analysis::sweep::{Axis, Sweep};
use ewb_models::brake::parameters::Actuation;
use ewb_models::design::Design;
use ewb_models::{ModelId, OUTPUTS, Parameters, brake::INPUT};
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
       ewb compare [--design FILE.toml] [--set NAME=VALUE]... [OPTIONS]
       ewb sweep --vary NAME=LO:HI:log|lin:N [--vary ...] [--design FILE.toml]
                 [--set NAME=VALUE]... [OPTIONS] [--out DIR] [--rows FROM:TO] [--threads N]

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

compare compares each ROM's clamping force with the benchmark's (RMSE over every sample,
exact stepping with the design's contact law and supply limit), their frequency responses
up to the bandwidth, and recommends the lowest-order ROM that is accurate enough: the
numbers of scripts/compare_roms.py, as JSON in its report.json's schema. Here --design and
--set take every FMU parameter (r_eff, n_faces, contact, x_gap, V_max, ...) too. OPTIONS:

  --input step|chirp|random  step: V from t = 0; chirp: V sin, 0.1 to 20 Hz; random: levels
                     in [-V, V] held 0.1 s each (SplitMix64, --seed) (step)
  --voltage V        input amplitude [V] (12)
  --duration T       simulated time [s] (2)
  --step H           communication step [s] (1e-3)
  --seed N           seed of the random input (1)
  --tolerance-pct P  largest acceptable F_c RMSE in % of the benchmark's peak (1)
  --bandwidth W      frequency [rad/s] up to which the Bode magnitude must stay within 1 dB (1e3)
  --models A,B       the models compared (all); the benchmark is always included
  --frequencies N    frequencies from 1e-2 to 1e6 rad/s, log-spaced ({frequencies})
  --out DIR          (compare) writes DIR/report.json instead of printing it (--no-plots is
                     accepted, as compare_roms.py takes it; ewb draws no plots)
  --responses        (compare) adds each model's F_c/V_m at those frequencies to the JSON:
                     \"frequency_response\": {{\"w_rad_s\": [...], ID: {{\"re\": [...], \"im\": [...]}}}}

sweep runs compare over a grid: each --vary (one or two; any numeric parameter) from LO to
HI in N points, log- or lin-spaced, on top of --design and --set. It uses every core
(--threads N), reports progress on stderr and prints the table as JSON, or with --out DIR
writes DIR/sweep.json and DIR/sweep.csv. --rows FROM:TO computes only those grid points (in
row-major order, the first --vary slowest): a chunk, as scripts/design_map.py --dask
distributes them. Invalid designs are rows with status \"invalid\" and the reason;
self-locking ones are compared and marked \"self-locking\".
",
        models = models.join(", "),
        actuations = actuations.join(" | "),
        frequencies = comparison::FREQUENCIES,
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
        "compare" => compare(rest),
        "sweep" => sweep(rest),
        "-h" | "--help" | "help" => Ok(usage().trim_end().to_string()),
        other => Err(Failure::Usage(format!(
            "unknown command {other:?}: the commands are matrices, models, compare and sweep"
        ))),
    }
}

fn models(args: &[String]) -> Result<String, Failure> {
    match args {
        [] => Ok(ModelId::ALL.map(ewb_models::ModelId::name).join("\n")),
        [flag] if flag == "--json" => {
            let catalog =
                ewb_analysis::catalog::catalog(&Parameters::default()).map_err(Failure::Input)?;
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
    let p = read_design(
        design,
        &sets,
        ewb_analysis::design_file::parameters_from_toml,
        Parameters::set_by_name,
    )?;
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

/// A design (the paper's `Parameters`, or a whole `Design`) from `--design FILE`, then each
/// `--set NAME=VALUE` in turn.
fn read_design<T: Default>(
    file: Option<String>,
    sets: &[String],
    from_toml: fn(&str) -> Result<T, String>,
    set: fn(&mut T, &str, &str) -> Result<(), String>,
) -> Result<T, Failure> {
    let mut design = match file {
        None => T::default(),
        Some(path) => {
            let text = std::fs::read_to_string(&path)
                .map_err(|e| Failure::Input(format!("cannot read design file {path}: {e}")))?;
            from_toml(&text).map_err(|e| Failure::Input(format!("design file {path}: {e}")))?
        }
    };
    for s in sets {
        let (k, v) = s
            .split_once('=')
            .ok_or_else(|| Failure::Usage(format!("--set takes NAME=VALUE, got {s:?}")))?;
        set(&mut design, k.trim(), v.trim()).map_err(Failure::Input)?;
    }
    Ok(design)
}

/// The most threads `ewb sweep --threads` starts.
const MAX_THREADS: usize = 1024;

/// The options of `compare` and `sweep`: the design and the experiment, and what remains.
struct Options {
    design: Design,
    experiment: Experiment,
    rest: Vec<(String, String)>,
}

/// Parses the design (--design, then each --set) and the experiment's options; other
/// options (with their values) are returned for the command to read.
fn options(args: &[String], extra: &[&str]) -> Result<Options, Failure> {
    let mut design_file = None;
    let mut sets = Vec::new();
    let mut experiment = Experiment::default();
    let (mut kind, mut seed) = ("step".to_string(), 1_u64);
    let mut rest = Vec::new();
    let mut it = args.iter();
    while let Some(flag) = it.next() {
        let value = it
            .next()
            .cloned()
            .ok_or_else(|| Failure::Usage(format!("{flag} needs a value")))?;
        let number = |v: &str| -> Result<f64, Failure> {
            v.parse::<f64>()
                .map_err(|_| Failure::Input(format!("{flag} = {v:?} is not a number")))
        };
        match flag.as_str() {
            "--design" => design_file = Some(value),
            "--set" => sets.push(value),
            "--input" => kind = value,
            "--voltage" => experiment.voltage = number(&value)?,
            "--duration" => experiment.duration = number(&value)?,
            "--step" => experiment.step = number(&value)?,
            "--tolerance-pct" => experiment.tolerance_pct = number(&value)?,
            "--bandwidth" => experiment.bandwidth = number(&value)?,
            "--seed" => {
                seed = value.parse().map_err(|_| {
                    Failure::Input(format!(
                        "--seed = {value:?} is not allowed: it must be an integer from 0 to {}",
                        u64::MAX
                    ))
                })?;
            }
            "--frequencies" => {
                experiment.frequencies = value.parse().map_err(|_| {
                    Failure::Input(format!(
                        "--frequencies = {value:?} is not allowed: it must be an integer from \
                         2 to {}",
                        comparison::MAX_FREQUENCIES
                    ))
                })?;
            }
            "--models" => {
                let chosen = value
                    .split(',')
                    .map(str::trim)
                    .filter(|m| !m.is_empty())
                    .map(ModelId::parse)
                    .collect::<Result<Vec<_>, _>>()
                    .map_err(Failure::Input)?;
                // The catalog's order, the benchmark first: the reference of every comparison.
                experiment.models = ModelId::ALL
                    .into_iter()
                    .filter(|m| *m == ModelId::Benchmark || chosen.contains(m))
                    .collect();
            }
            other if extra.contains(&other) => rest.push((other.to_string(), value)),
            other => return Err(Failure::Usage(format!("unknown option {other:?}"))),
        }
    }
    experiment.input = match kind.as_str() {
        "step" => InputKind::Step,
        "chirp" => InputKind::Chirp,
        "random" => InputKind::Random { seed },
        other => {
            return Err(Failure::Input(format!(
                "--input = {other:?} is not allowed: it must be step, chirp or random"
            )));
        }
    };
    experiment.check().map_err(Failure::Input)?;
    let design = read_design(design_file, &sets, Design::from_toml, Design::set_text)?;
    Ok(Options {
        design,
        experiment,
        rest,
    })
}

fn compare(args: &[String]) -> Result<String, Failure> {
    // The flags: --responses, and compare_roms.py's --no-plots (ewb draws none).
    let with_responses = args.iter().any(|a| a == "--responses");
    let args: Vec<String> = args
        .iter()
        .filter(|a| !matches!(a.as_str(), "--responses" | "--no-plots"))
        .cloned()
        .collect();
    let mut o = options(&args, &["--out"])?;
    o.experiment.keep_responses = with_responses;
    let c =
        comparison::compare(&o.design, &o.experiment).map_err(|e| Failure::Input(e.to_string()))?;
    for w in &c.warnings {
        eprintln!("ewb: warning: {w}");
    }
    let json =
        serde_json::to_string_pretty(&c.to_json()).map_err(|e| Failure::Input(e.to_string()))?;
    match o.rest.last() {
        None => Ok(json),
        Some((_, dir)) => {
            let path = std::path::Path::new(dir).join("report.json");
            std::fs::create_dir_all(dir)
                .and_then(|()| std::fs::write(&path, json))
                .map_err(|e| Failure::Input(format!("cannot write {}: {e}", path.display())))?;
            Ok(format!("ewb compare: wrote {}", path.display()))
        }
    }
}

/// Refuses an output folder that cannot be written: an existing file, or a place where no
/// folder can be made or written to (checked by writing and removing a probe file).
fn writable(dir: &str) -> Result<(), Failure> {
    let path = std::path::Path::new(dir);
    if path.exists() && !path.is_dir() {
        return Err(Failure::Input(format!(
            "--out = {dir:?} is a file, not a folder: name a folder to write sweep.json and \
             sweep.csv into"
        )));
    }
    let probe = path.join(".ewb-sweep-probe");
    std::fs::create_dir_all(path)
        .and_then(|()| std::fs::write(&probe, b""))
        .and_then(|()| std::fs::remove_file(&probe))
        .map_err(|e| {
            Failure::Input(format!(
                "--out = {dir:?} cannot be written ({e}): name a folder you can write to"
            ))
        })
}

fn sweep(args: &[String]) -> Result<String, Failure> {
    let o = options(args, &["--vary", "--out", "--rows", "--threads"])?;
    let (mut axes, mut out, mut rows, mut threads) = (Vec::new(), None, None, None);
    for (flag, value) in o.rest {
        match flag.as_str() {
            "--vary" => axes.push(Axis::parse(&value).map_err(Failure::Input)?),
            "--out" => out = Some(value),
            "--rows" => rows = Some(value),
            _ => {
                threads = Some(
                    value
                        .parse::<usize>()
                        .ok()
                        .filter(|n| (1..=MAX_THREADS).contains(n))
                        .ok_or_else(|| {
                            Failure::Input(format!(
                                "--threads = {value:?} is not allowed: it must be an integer \
                                 from 1 to {MAX_THREADS}"
                            ))
                        })?,
                );
            }
        }
    }
    for axis in &axes {
        if !Design::affects_comparison(&axis.name) {
            eprintln!(
                "ewb sweep: warning: {} changes neither F_c nor its frequency response (it \
                 belongs to T_b or to force-request mode): the map will be uniform",
                axis.name
            );
        }
    }
    // The output first: a grid computed for an unwritable place would be lost.
    if let Some(dir) = &out {
        writable(dir)?;
    }
    let sweep = Sweep::new(o.design, axes, o.experiment).map_err(Failure::Input)?;
    let size = sweep.size();
    let range = match rows {
        None => 0..size,
        Some(text) => {
            let bad = || {
                Failure::Input(format!(
                    "--rows = {text:?} is not allowed: it must be FROM:TO with 0 <= FROM <= TO <= {size} (the grid's points)"
                ))
            };
            let (a, b) = text.split_once(':').ok_or_else(bad)?;
            let (a, b) = (
                a.trim().parse::<usize>().map_err(|_| bad())?,
                b.trim().parse::<usize>().map_err(|_| bad())?,
            );
            if a > b || b > size {
                return Err(bad());
            }
            a..b
        }
    };
    let threads = threads.unwrap_or_else(|| {
        std::thread::available_parallelism().map_or(1, std::num::NonZeroUsize::get)
    });
    // An estimate before a long run: the range's first design, timed, times the designs
    // per thread. It is the sweep's own first point, not a comparison more.
    let total = range.len();
    let mut rest = range;
    let started = std::time::Instant::now();
    let mut points: Vec<_> = rest
        .next()
        .map(|first| sweep.point(first))
        .into_iter()
        .collect();
    let each = started.elapsed().as_secs_f64();
    eprintln!(
        "ewb sweep: {total} of {size} designs, {} models, on {threads} threads: about {:.1} s \
         ({:.1} ms per design)",
        sweep.experiment.models.len(),
        each * total as f64 / threads.min(total.max(1)) as f64,
        1e3 * each
    );
    // Progress over the whole range, the first design included.
    points.extend(sweep.run(rest, threads, &|done, _, secs| {
        let (done, secs) = (done + 1, secs + each);
        let left = secs * (total - done) as f64 / done as f64;
        eprintln!(
            "ewb sweep: {done}/{total} designs ({:.0} %), {secs:.1} s, about {left:.0} s left",
            100.0 * done as f64 / total as f64
        );
    }));
    let table = sweep.to_json(&points);
    let json = serde_json::to_string_pretty(&table).map_err(|e| Failure::Input(e.to_string()))?;
    let Some(dir) = out else {
        return Ok(json);
    };
    let write = |name: &str, text: &str| {
        let path = std::path::Path::new(&dir).join(name);
        std::fs::write(&path, text)
            .map_err(|e| Failure::Input(format!("cannot write {}: {e}", path.display())))
    };
    std::fs::create_dir_all(&dir)
        .map_err(|e| Failure::Input(format!("cannot create {dir}: {e}")))?;
    write("sweep.json", &json)?;
    write("sweep.csv", &sweep.to_csv(&points))?;
    Ok(format!(
        "ewb sweep: wrote sweep.json and sweep.csv in {dir}"
    ))
}
