//! `ewb`: the EWB models from the command line (clap: each subcommand has its own --help;
//! a malformed command line exits 2, a bad design or file 1).

use clap::{Args, Parser, Subcommand};
use ewb_analysis::comparison::{self, Experiment, InputKind};
use ewb_analysis::design_file::DesignFile;
use ewb_analysis::sweep::{Axis, Sweep};
use ewb_models::design::Design;
use ewb_models::{ModelId, OUTPUTS, Parameters, brake::INPUT};
use serde_json::json;
use std::process::ExitCode;

/// The EWB models from the command line: their matrices, their catalog, and which ROM suits
/// a design.
#[derive(Parser)]
#[command(name = "ewb", version)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Prints one model's continuous-time state-space matrices as JSON: {"model", "states",
    /// "inputs", "outputs", "A", "B", "C", "D"} (row-major).
    Matrices {
        /// EwbBenchmark, EwbRom1 ... EwbRom6.
        #[arg(long, value_name = "ID")]
        model: String,
        #[command(flatten)]
        design: DesignArgs,
    },
    /// Prints the model IDs, one a line; with --json each model's order, states, what it
    /// neglects and why, its equations, and facts of the paper design.
    Models {
        /// The catalog as JSON.
        #[arg(long)]
        json: bool,
    },
    /// Compares each ROM's clamping force with the benchmark's (RMSE over every sample,
    /// exact stepping with the design's contact law and supply limit) and their frequency
    /// responses up to the bandwidth, and recommends the lowest-order ROM that is accurate
    /// enough: the table of scripts/report.sh, or with --json the numbers in its
    /// report.json's schema. --design and --set take every FMU parameter (r_eff, n_faces,
    /// contact, x_gap, V_max, ...) too.
    Compare(CompareArgs),
    /// Runs compare over a grid: each --vary (one or two) from LO to HI in N points, on top of
    /// --design and --set, on every core; progress and an estimate on stderr; the table as
    /// JSON, or with --out DIR sweep.json and sweep.csv. Invalid designs are rows with status
    /// "invalid" and the reason; self-locking ones are compared and marked "self-locking".
    Sweep(SweepArgs),
    /// (A command of ewb-fmu, which knows the FMUs.)
    #[command(hide = true)]
    ModelDescription {
        #[arg(trailing_var_arg = true, allow_hyphen_values = true)]
        rest: Vec<String>,
    },
}

/// The design: the paper's, a file's, and overrides.
#[derive(Args)]
struct DesignArgs {
    /// A TOML design file: any of the parameters by name (SI units, alpha in rad, actuation =
    /// "tangential" | "optimised"); the others keep the paper design's values.
    #[arg(long, value_name = "FILE.toml")]
    design: Option<String>,
    /// Overrides one parameter (after --design); repeatable.
    #[arg(long = "set", value_name = "NAME=VALUE")]
    sets: Vec<String>,
}

/// The experiment of compare and sweep.
#[derive(Args)]
struct ExperimentArgs {
    /// step: V from t = 0; chirp: V sin, 0.1 to 20 Hz; random: levels in [-V, V] held 0.1 s
    /// each (SplitMix64, --seed).
    #[arg(long, value_name = "KIND", default_value = "step", value_parser = input_kind)]
    input: String,
    /// Input amplitude [V].
    #[arg(long, value_name = "V", default_value_t = 12.0, value_parser = number, allow_negative_numbers = true)]
    voltage: f64,
    /// Simulated time [s].
    #[arg(long, value_name = "T", default_value_t = 2.0, value_parser = number, allow_negative_numbers = true)]
    duration: f64,
    /// Communication step [s].
    #[arg(long, value_name = "H", default_value_t = 1e-3, value_parser = number, allow_negative_numbers = true)]
    step: f64,
    /// Seed of the random input.
    #[arg(long, value_name = "N", default_value_t = 1, value_parser = seed, allow_negative_numbers = true)]
    seed: u64,
    /// Largest acceptable F_c RMSE in % of the benchmark's peak.
    #[arg(long, value_name = "P", default_value_t = 1.0, value_parser = number, allow_negative_numbers = true)]
    tolerance_pct: f64,
    /// Frequency [rad/s] up to which the Bode magnitude must stay within 1 dB.
    #[arg(long, value_name = "W", default_value_t = 1e3, value_parser = number, allow_negative_numbers = true)]
    bandwidth: f64,
    /// The models compared, comma-separated (all); the benchmark is always included.
    #[arg(long, value_name = "A,B")]
    models: Option<String>,
    /// Frequencies from 1e-2 to 1e6 rad/s, log-spaced.
    #[arg(long, value_name = "N", default_value_t = comparison::FREQUENCIES, value_parser = frequencies)]
    frequencies: usize,
}

#[derive(Args)]
struct CompareArgs {
    #[command(flatten)]
    design: DesignArgs,
    #[command(flatten)]
    experiment: ExperimentArgs,
    /// Prints the numbers as JSON (report.json's schema) instead of the table.
    #[arg(long)]
    json: bool,
    /// Writes DIR/report.json instead of printing.
    #[arg(long, value_name = "DIR")]
    out: Option<String>,
    /// Adds each model's F_c/V_m at the frequencies to the JSON: "frequency_response":
    /// {"w_rad_s": [...], ID: {"re": [...], "im": [...]}}.
    #[arg(long)]
    responses: bool,
    /// Accepted as compare_roms.py takes it; ewb draws no plots.
    #[arg(long, hide = true)]
    no_plots: bool,
}

#[derive(Args)]
struct SweepArgs {
    #[command(flatten)]
    design: DesignArgs,
    #[command(flatten)]
    experiment: ExperimentArgs,
    /// A parameter and its grid: NAME=LO:HI:log|lin:N (any numeric parameter); one or two.
    #[arg(long, value_name = "NAME=LO:HI:log|lin:N")]
    vary: Vec<String>,
    /// Writes DIR/sweep.json and DIR/sweep.csv instead of printing the JSON.
    #[arg(long, value_name = "DIR")]
    out: Option<String>,
    /// Computes only these grid points (row-major, the first --vary slowest): a chunk, as
    /// scripts/design_map.py --dask distributes them.
    #[arg(long, value_name = "FROM:TO")]
    rows: Option<String>,
    /// Worker threads (every core).
    #[arg(long, value_name = "N", value_parser = threads)]
    threads: Option<usize>,
}

fn number(text: &str) -> Result<f64, String> {
    text.trim()
        .parse::<f64>()
        .map_err(|_| format!("{text:?} is not a number"))
}

fn seed(text: &str) -> Result<u64, String> {
    text.parse().map_err(|_| {
        format!(
            "--seed = {text:?} is not allowed: it must be an integer from 0 to {}",
            u64::MAX
        )
    })
}

fn frequencies(text: &str) -> Result<usize, String> {
    text.parse::<usize>()
        .ok()
        .filter(|n| (2..=comparison::MAX_FREQUENCIES).contains(n))
        .ok_or_else(|| {
            format!(
                "--frequencies = {text} is not allowed: it must be an integer from 2 to {}",
                comparison::MAX_FREQUENCIES
            )
        })
}

fn input_kind(text: &str) -> Result<String, String> {
    match text {
        "step" | "chirp" | "random" => Ok(text.to_string()),
        _ => Err(format!(
            "--input = {text:?} is not allowed: it must be step, chirp or random"
        )),
    }
}

/// The most threads `ewb sweep --threads` starts.
const MAX_THREADS: usize = 1024;

fn threads(text: &str) -> Result<usize, String> {
    text.parse::<usize>()
        .ok()
        .filter(|n| (1..=MAX_THREADS).contains(n))
        .ok_or_else(|| {
            format!(
                "--threads = {text:?} is not allowed: it must be an integer from 1 to {MAX_THREADS}"
            )
        })
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Matrices { model, design } => matrices(&model, design),
        Command::Models { json } => models(json),
        Command::Compare(args) => compare(args),
        Command::Sweep(args) => sweep(args),
        Command::ModelDescription { .. } => Err(Failure::Usage(
            "model-description is a command of ewb-fmu, which knows the FMUs: \
             cargo run --release --bin ewb-fmu -- model-description --out modelDescription"
                .into(),
        )),
    };
    match result {
        Ok(out) => {
            println!("{out}");
            ExitCode::SUCCESS
        }
        Err(Failure::Usage(msg)) => {
            eprintln!("error: {msg}\n\nFor more information, try '--help'.");
            ExitCode::from(2)
        }
        Err(Failure::Input(msg)) => {
            eprintln!("ewb: {msg}");
            ExitCode::from(1)
        }
    }
}

enum Failure {
    /// The command line is malformed (clap's own errors exit 2 before this).
    Usage(String),
    /// The command line is well-formed but names a bad value, file or design.
    Input(String),
}

fn models(as_json: bool) -> Result<String, Failure> {
    if !as_json {
        return Ok(ModelId::ALL.map(ewb_models::ModelId::name).join("\n"));
    }
    let catalog = ewb_analysis::catalog::catalog(&Parameters::default()).map_err(Failure::Input)?;
    serde_json::to_string_pretty(&catalog).map_err(|e| Failure::Input(e.to_string()))
}

fn matrices(name: &str, design: DesignArgs) -> Result<String, Failure> {
    let id = ModelId::parse(name).map_err(Failure::Input)?;
    let p = read_design(
        design.design,
        &design.sets,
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

/// The design (--design, then each --set) and the experiment of compare and sweep.
fn options(design: DesignArgs, e: ExperimentArgs) -> Result<(Design, Experiment), Failure> {
    let mut experiment = Experiment {
        voltage: e.voltage,
        duration: e.duration,
        step: e.step,
        tolerance_pct: e.tolerance_pct,
        bandwidth: e.bandwidth,
        frequencies: e.frequencies,
        ..Experiment::default()
    };
    if let Some(list) = e.models {
        let chosen = list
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
    experiment.input = match e.input.as_str() {
        "chirp" => InputKind::Chirp,
        "random" => InputKind::Random { seed: e.seed },
        _ => InputKind::Step,
    };
    experiment.check().map_err(Failure::Input)?;
    let design = read_design(
        design.design,
        &design.sets,
        Design::from_toml,
        Design::set_text,
    )?;
    Ok((design, experiment))
}

fn compare(args: CompareArgs) -> Result<String, Failure> {
    let (design, mut experiment) = options(args.design, args.experiment)?;
    experiment.keep_responses = args.responses;
    let c = comparison::compare(&design, &experiment).map_err(|e| Failure::Input(e.to_string()))?;
    for w in &c.warnings {
        eprintln!("ewb: warning: {w}");
    }
    let json =
        || serde_json::to_string_pretty(&c.to_json()).map_err(|e| Failure::Input(e.to_string()));
    match args.out {
        None if args.json || args.responses => json(),
        None => Ok(c.table()),
        Some(dir) => {
            let path = std::path::Path::new(&dir).join("report.json");
            let text = json()?;
            std::fs::create_dir_all(&dir)
                .and_then(|()| std::fs::write(&path, text))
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

fn sweep(args: SweepArgs) -> Result<String, Failure> {
    let (design, experiment) = options(args.design, args.experiment)?;
    let axes = args
        .vary
        .iter()
        .map(|v| Axis::parse(v))
        .collect::<Result<Vec<_>, _>>()
        .map_err(Failure::Input)?;
    let (out, rows, threads) = (args.out, args.rows, args.threads);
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
    let sweep = Sweep::new(design, axes, experiment).map_err(Failure::Input)?;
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
