//! The `ewb` command line.
use ewb::{ModelId, Parameters};
use ewb_models as ewb;
use std::process::Command;

fn ewb(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_ewb"))
        .args(args)
        .output()
        .unwrap();
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8(out.stdout).unwrap(),
        String::from_utf8(out.stderr).unwrap(),
    )
}

fn matrix(v: &serde_json::Value) -> Vec<Vec<f64>> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|r| {
            r.as_array()
                .unwrap()
                .iter()
                .map(|x| x.as_f64().unwrap())
                .collect()
        })
        .collect()
}

fn check(json: &str, id: ModelId, p: &Parameters) {
    let v: serde_json::Value = serde_json::from_str(json).unwrap();
    let ss = id.state_space(p);
    assert_eq!(v["model"], id.name());
    assert_eq!(v["states"], serde_json::json!(id.states()));
    assert_eq!(v["inputs"], serde_json::json!(["V_m"]));
    assert_eq!(v["outputs"], serde_json::json!(ewb::OUTPUTS));
    let rows = |m: &nalgebra::DMatrix<f64>| -> Vec<Vec<f64>> {
        m.row_iter().map(|r| r.iter().copied().collect()).collect()
    };
    let column =
        |v: &nalgebra::DVector<f64>| -> Vec<Vec<f64>> { v.iter().map(|x| vec![*x]).collect() };
    assert_eq!(matrix(&v["A"]), rows(&ss.a));
    assert_eq!(matrix(&v["B"]), column(&ss.b));
    assert_eq!(matrix(&v["C"]), rows(&ss.c));
    assert_eq!(matrix(&v["D"]), column(&ss.d));
}

#[test]
fn matrices_for_all_seven_models() {
    for id in ModelId::ALL {
        let (code, out, err) = ewb(&["matrices", "--model", id.name()]);
        assert_eq!(code, 0, "{err}");
        check(&out, id, &Parameters::default());
    }
}

#[test]
fn design_files_and_overrides() {
    let dir = std::env::temp_dir().join(format!("ewb-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("design.toml");
    std::fs::write(&file, "K_a = 5e8\nactuation = \"tangential\"\nmu = 0.3\n").unwrap();
    let (code, out, err) = ewb(&[
        "matrices",
        "--model",
        "EwbRom3",
        "--design",
        file.to_str().unwrap(),
        "--set",
        "mu=0.25",
        "--set",
        "D_a=10",
    ]);
    assert_eq!(code, 0, "{err}");
    let p = Parameters {
        k_a: 5e8,
        actuation: ewb::Actuation::Tangential,
        mu: 0.25,
        d_a: 10.0,
        ..Parameters::default()
    };
    check(&out, ModelId::Rom3, &p);
    std::fs::write(&file, "K_q = 1\n").unwrap();
    let (code, _, err) = ewb(&[
        "matrices",
        "--model",
        "EwbRom3",
        "--design",
        file.to_str().unwrap(),
    ]);
    assert_eq!(code, 1);
    assert!(err.contains("K_q"), "{err}");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn bad_input_is_named_and_fails() {
    let cases: [(&[&str], i32, &str); 9] = [
        (&["matrices", "--model", "EwbRom7"], 1, "EwbRom7"),
        (
            &["matrices", "--model", "EwbRom1", "--set", "R_m=-1"],
            1,
            "R_m = -1.0",
        ),
        (
            &["matrices", "--model", "EwbRom1", "--set", "eta=1.5"],
            1,
            "eta",
        ),
        (
            &[
                "matrices",
                "--model",
                "EwbRom1",
                "--set",
                "actuation=diagonal",
            ],
            1,
            "diagonal",
        ),
        (
            &["matrices", "--model", "EwbRom1", "--set", "Q=1"],
            1,
            "unknown parameter \"Q\"",
        ),
        (
            &["matrices", "--model", "EwbRom3", "--set", "D_a=0"],
            1,
            "D_a",
        ),
        (
            &["matrices", "--model", "EwbRom1", "--set", "mu"],
            2,
            "NAME=VALUE",
        ),
        (&["matrices"], 2, "--model <ID>"),
        (&["simulate"], 2, "unrecognized subcommand 'simulate'"),
    ];
    for (args, code, text) in cases {
        let (c, out, err) = ewb(args);
        assert_eq!(c, code, "{args:?}: {err}");
        assert!(out.is_empty());
        assert!(err.contains(text), "{args:?}: {err}");
    }
    // Self-locking is a warning: the matrices are still printed.
    let (c, out, err) = ewb(&["matrices", "--model", "EwbRom6", "--set", "mu=0.5"]);
    assert_eq!(c, 0);
    assert!(err.contains("self-locking"), "{err}");
    let p = Parameters {
        mu: 0.5,
        ..Parameters::default()
    };
    check(&out, ModelId::Rom6, &p);
}

#[test]
fn models_lists_the_seven_and_their_facts() {
    let (code, out, _) = ewb(&["models"]);
    assert_eq!(code, 0);
    let names: Vec<&str> = ModelId::ALL.iter().map(|m| m.name()).collect();
    assert_eq!(out.lines().collect::<Vec<_>>(), names);

    let (code, out, _) = ewb(&["models", "--json"]);
    assert_eq!(code, 0);
    let catalog: serde_json::Value = serde_json::from_str(&out).unwrap();
    let p = Parameters::default();
    for (entry, id) in catalog.as_array().unwrap().iter().zip(ModelId::ALL) {
        assert_eq!(entry["model"], id.name());
        assert_eq!(entry["states"], serde_json::json!(id.states()));
        let neglected: Vec<&str> = id.neglects().iter().map(|n| n.parameter()).collect();
        let listed: Vec<&str> = entry["neglects"]
            .as_array()
            .unwrap()
            .iter()
            .map(|n| n["parameter"].as_str().unwrap())
            .collect();
        assert_eq!(listed, neglected);
        assert_eq!(
            entry["design"]["eigenvalues"].as_array().unwrap().len(),
            id.order()
        );
    }
    // ROM 6 is second order: its eigenvalues and explicit-Euler limit in closed form.
    // A = [[0, 1], [-k, -d]]: lambda = (-d +/- j sqrt(4k - d^2)) / 2, |lambda|^2 = k, so
    // explicit Euler is stable for h < -2 Re(lambda) / |lambda|^2 = d / k.
    let a = ModelId::Rom6.state_space(&p).a;
    let (k, d) = (-a[(1, 0)], -a[(1, 1)]);
    let rom6 = &catalog[6]["design"];
    let re = rom6["eigenvalues"][0][0].as_f64().unwrap();
    let im = rom6["eigenvalues"][0][1].as_f64().unwrap().abs();
    assert!((re + d / 2.0).abs() <= 1e-12 * d);
    assert!((im - (4.0 * k - d * d).sqrt() / 2.0).abs() <= 1e-12 * im);
    let euler = rom6["explicit_euler_max_step"].as_f64().unwrap();
    assert!((euler - d / k).abs() <= 1e-12 * euler);
    let (code, _, err) = ewb(&["models", "--yaml"]);
    assert_eq!(code, 2);
    assert!(err.contains("unexpected argument '--yaml'"), "{err}");
}

/// Rust's conventions (clap): help per subcommand and a version exit 0; a flag that does not
/// exist exits 2 and is named; `compare` prints the table, `compare --json` the JSON.
#[test]
fn the_command_line_follows_rusts_conventions() {
    for args in [
        &["--help"][..],
        &["compare", "--help"],
        &["sweep", "--help"],
        &["--version"],
    ] {
        let (code, out, err) = ewb(args);
        assert_eq!(code, 0, "{args:?}: {err}");
        assert!(!out.is_empty(), "{args:?}");
    }
    let (_, version, _) = ewb(&["--version"]);
    assert_eq!(version.trim(), format!("ewb {}", env!("CARGO_PKG_VERSION")));
    let (_, help, _) = ewb(&["compare", "--help"]);
    assert!(
        help.contains("--json") && help.contains("--tolerance-pct"),
        "{help}"
    );
    let (code, out, err) = ewb(&["compare", "--no-such-flag"]);
    assert_eq!(code, 2);
    assert!(out.is_empty() && err.contains("'--no-such-flag'"), "{err}");

    let args = ["compare", "--duration", "0.3", "--frequencies", "100"];
    let (code, table, err) = ewb(&args);
    assert_eq!(code, 0, "{err}");
    let (code, json, err) = ewb(&[&args[..], &["--json"]].concat());
    assert_eq!(code, 0, "{err}");
    let json: serde_json::Value = serde_json::from_str(&json).unwrap();
    let lines: Vec<&str> = table.lines().collect();
    assert!(
        lines[0].starts_with("model") && lines[0].contains("RMSE [N]"),
        "{table}"
    );
    for (model, line) in json["models"].as_array().unwrap().iter().zip(&lines[1..]) {
        assert!(line.starts_with(model["id"].as_str().unwrap()), "{line}");
    }
    let recommended = format!("recommended: {}", json["recommended"].as_str().unwrap());
    let reason = format!("  {}", json["reason"].as_str().unwrap());
    let at = lines
        .iter()
        .position(|l| l.starts_with("recommended: "))
        .unwrap();
    assert_eq!(&lines[at..at + 2], [recommended.as_str(), reason.as_str()]);
    // The balanced reduction below it, its least order as in the JSON.
    let least = json["reduction"]["least_order"].as_u64().unwrap();
    assert!(
        lines[lines.len() - 1].starts_with(&format!("least certified order: {least} ")),
        "{table}"
    );
}

/// Options that were accepted silently or broke the command: each is refused with exit 1
/// and a message naming the value and what is allowed (a huge --frequencies panicked or
/// aborted, --bandwidth beyond the grid was reported as met, --models "" gave an empty
/// report, non-integer n_faces were compared, LO > HI ran, an unwritable --out failed only
/// after the whole grid).
#[test]
fn bad_comparison_and_sweep_options_are_refused_before_any_work() {
    let file = env!("CARGO_MANIFEST_DIR").to_string() + "/Cargo.toml";
    for (args, message) in [
        (
            vec!["compare", "--frequencies", "18446744073709551615"],
            "--frequencies = 18446744073709551615 is not allowed: it must be an integer from 2 to 100000",
        ),
        (
            vec![
                "sweep",
                "--vary",
                "L_m=1e-3:1e-2:log:2",
                "--frequencies",
                "300000000",
            ],
            "it must be an integer from 2 to 100000",
        ),
        (
            vec!["compare", "--bandwidth", "1e300"],
            "--bandwidth = 1e300 rad/s is not allowed: it must lie within the frequency grid",
        ),
        (vec!["compare", "--models", ""], "--models names no model"),
        (
            vec!["sweep", "--vary", "n_faces=0.5:4:lin:3"],
            "n_faces takes whole numbers",
        ),
        (
            vec!["sweep", "--vary", "K_a=1e9:1e8:log:3"],
            "LO = 1000000000.0 is above HI = 100000000.0",
        ),
        (
            vec!["sweep", "--vary", "K_a=1e8:1e9:log:3", "--out", &file],
            "is a file, not a folder",
        ),
        (
            vec![
                "sweep",
                "--vary",
                "K_a=1e8:1e9:log:3",
                "--out",
                "/proc/ewb/out",
            ],
            "cannot be written",
        ),
    ] {
        let (code, out, err) = ewb(&args);
        // A value the command line's parser refuses exits 2, as clap's errors do; a design or
        // an experiment that cannot be run, 1.
        let want = if args.contains(&"--frequencies") {
            2
        } else {
            1
        };
        assert_eq!(code, want, "{args:?}: {out} {err}");
        assert!(err.contains(message), "{args:?}: {err}");
        assert!(!err.contains("panicked"), "{args:?}: {err}");
    }
}

/// A sweep says how large it is and what it will cost before it starts.
#[test]
fn a_sweep_estimates_its_cost_at_the_start() {
    let (code, _, err) = ewb(&["sweep", "--vary", "L_m=1e-3:1e-2:log:3", "--threads", "1"]);
    assert_eq!(code, 0, "{err}");
    let first = err.lines().next().unwrap();
    assert!(
        first.contains("3 of 3 designs")
            && first.contains("about")
            && first.contains("ms per design"),
        "{first}"
    );
}
