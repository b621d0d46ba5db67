//! `ewb-pack`'s refusals: each names the value and what is allowed, before anything is
//! written.
use std::process::Command;

fn pack(args: &[&str]) -> (i32, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_ewb-pack"))
        .args(args)
        .output()
        .unwrap();
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8(out.stderr).unwrap(),
    )
}

#[test]
fn bad_requests_are_refused_and_named() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path().to_str().unwrap();
    let (b, p, o) = (format!("{d}/b"), format!("{d}/p"), format!("{d}/o"));
    let common = ["--binaries", &b, "--pages", &p, "--out", &o];
    let cases: [(Vec<&str>, i32, &str); 5] = [
        (
            vec!["--fmi", "4", "--build", "x86_64-linux=x"],
            2,
            "\"4\" is not allowed: it must be 2 or 3",
        ),
        (
            vec!["--fmi", "2", "--build", "riscv64-linux=x"],
            2,
            "\"riscv64-linux\" is not a platform",
        ),
        (
            vec!["--fmi", "2", "--build", "x86_64-linux"],
            2,
            "is not PLATFORM=DIR",
        ),
        (
            vec![
                "--fmi",
                "2",
                "--build",
                "x86_64-linux=x",
                "--build",
                "aarch64-linux=y",
            ],
            1,
            "FMI 2.0 is not built for aarch64-linux",
        ),
        (
            vec!["--fmi", "3", "--build", "x86_64-windows=x"],
            1,
            "no --build x86_64-linux=DIR",
        ),
    ];
    for (args, code, says) in cases {
        let (c, err) = pack(&[&args[..], &common].concat());
        assert_eq!(c, code, "{args:?}: {err}");
        assert!(err.contains(says), "{args:?}: {err}");
        assert!(!std::path::Path::new(&o).exists(), "{args:?} wrote {o}");
    }
    let (c, err) = pack(
        &[
            &["--fmi", "2", "--build", &format!("x86_64-linux={d}/none")][..],
            &common,
        ]
        .concat(),
    );
    assert_eq!(c, 1);
    assert!(
        err.contains("none/libEwbBenchmark.so") && err.contains("was it built?"),
        "{err}"
    );
}
