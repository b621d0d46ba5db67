//! The speed of `ewb compare` and `ewb sweep` (crates/analysis/src/comparison.rs, sweep.rs),
//! beside the Python report's (scripts/compare_roms.py on the FMUs, with mpmath Bode curves).
//!
//! Writes the section "## Design comparison" at the end of BENCHMARKS.md (the step_cost
//! bench keeps it when it rewrites the rest). Times are wall clock, the best of the
//! repetitions.

use ewb_analysis::comparison::{Experiment, compare, responses};
use ewb_analysis::reduction::reduce;
use ewb_analysis::sweep::{Axis, Sweep};
use ewb_models::design::Design;
use std::fmt::Write as _;
use std::time::Instant;

/// The heading the section starts with.
const SECTION: &str = "## Design comparison";

/// Best wall time [s] of `runs` calls of `f`.
fn best(runs: usize, mut f: impl FnMut()) -> f64 {
    (0..runs)
        .map(|_| {
            let t = Instant::now();
            f();
            t.elapsed().as_secs_f64()
        })
        .fold(f64::INFINITY, f64::min)
}

/// The Python report on the paper design, timed once (None without the venv or the FMUs).
fn python_report(root: &std::path::Path) -> Option<f64> {
    let python = root.join(".venv/bin/python");
    if !python.exists() || !root.join("target/fmu/EwbBenchmark.fmu").exists() {
        return None;
    }
    let out = std::env::temp_dir().join("ewb-bench-report");
    let t = Instant::now();
    let status = std::process::Command::new(python)
        .arg(root.join("scripts/compare_roms.py"))
        .args(["--no-plots", "--out"])
        .arg(&out)
        .stdout(std::process::Stdio::null())
        .status()
        .ok()?;
    status.success().then(|| t.elapsed().as_secs_f64())
}

fn main() {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let design = Design::default();
    let report = Experiment::default();
    let goal = Experiment {
        frequencies: 200,
        ..Experiment::default()
    };
    let one = best(20, || {
        compare(&design, &goal).unwrap();
    });
    let full = best(20, || {
        compare(&design, &report).unwrap();
    });
    let curves = best(20, || {
        responses(&design, &report);
    });
    let (w, h) = responses(&design, &goal);
    let reduction = best(20, || {
        reduce(&design, &goal, (&w, &h)).unwrap();
    });
    println!("of it, the balanced reduction: {:.2} ms", 1e3 * reduction);
    println!("one design, 200 frequencies: {:.2} ms", 1e3 * one);
    println!(
        "one design, 641 frequencies: {:.2} ms ({:.2} ms of them the frequency responses)",
        1e3 * full,
        1e3 * curves
    );

    let cores = std::thread::available_parallelism().map_or(1, std::num::NonZero::get);
    let mut maps = String::new();
    for (x, y) in [
        ("L_m=1e-4:5e-2:log:50", "M_w=0.05:3:log:50"),
        ("J_m=7e-4:7e-2:log:50", "K_a=5e7:5e9:log:50"),
    ] {
        let sweep = Sweep::new(
            design,
            vec![Axis::parse(x).unwrap(), Axis::parse(y).unwrap()],
            report.clone(),
        )
        .unwrap();
        let t = Instant::now();
        let points = sweep.run(0..sweep.size(), cores, &|_, _, _| {});
        let secs = t.elapsed().as_secs_f64();
        assert_eq!(points.len(), 2500);
        println!("50 x 50 map {x} x {y}: {secs:.1} s on {cores} cores");
        writeln!(
            maps,
            "| `--vary {x} --vary {y}` | {cores} | {secs:.1} | {:.1} |",
            1e3 * secs * cores as f64 / 2500.0
        )
        .unwrap();
    }
    let python = python_report(&root);
    if let Some(s) = python {
        println!("Python report (compare_roms.py, paper design): {s:.2} s");
    }

    let mut section = format!(
        "{SECTION}\n\nMeasured by `cargo bench -p ewb-analysis --bench comparison` \
         (`crates/analysis/benches/comparison.rs`), which rewrites this section.\n\n\
         | what | time | goal |\n|---|---|---|\n"
    );
    writeln!(section, "| `ewb compare`'s work for one design: all seven models, the default 12 V step (2001 samples), 200 frequencies, the balanced reduction, one core | {:.1} ms | under 20 ms: **{}** |", 1e3 * one, if one < 0.02 { "met" } else { "not met" }).unwrap();
    writeln!(section, "| of it, the balanced reduction (crates/analysis/src/reduction: Gramians, HSVs, BT and SPA of orders 1 to 4 for F_c and for four outputs, their H-infinity errors and double-double steps, the ROMs' H-infinity errors) | {:.1} ms | |", 1e3 * reduction).unwrap();
    writeln!(section, "| the same with the report's 641 frequencies | {:.1} ms (frequency responses {:.1} ms of it) | |", 1e3 * full, 1e3 * curves).unwrap();
    match python {
        Some(s) => writeln!(section, "| scripts/compare_roms.py on the seven FMUs (fmpy, 30-digit mpmath Bode curves, 641 frequencies, no plots), the paper design, process start included | {s:.2} s | {:.0}x the Rust comparison with 641 frequencies |", s / full).unwrap(),
        None => writeln!(section, "| scripts/compare_roms.py | not measured (no .venv or no FMUs: run ./build_fmu.sh and scripts/test.sh first) | |").unwrap(),
    }
    writeln!(section, "\n50 x 50 maps (`Sweep::run`, 641 frequencies, default step input), all cores; goal: under a minute on 2 cores.\n\n| grid | cores | wall time [s] | per design and core [ms] |\n|---|---|---|---|\n{maps}").unwrap();

    let path = root.join("BENCHMARKS.md");
    let old = std::fs::read_to_string(&path).unwrap_or_default();
    let kept = old
        .find(&format!("\n{SECTION}"))
        .map_or(old.as_str(), |k| &old[..k]);
    std::fs::write(&path, format!("{}\n\n{section}", kept.trim_end())).unwrap();
    println!("wrote the section {SECTION:?} of BENCHMARKS.md");
}
