//! Allocation-free stepping (issue 26) of the shipped libraries, counted at the C heap: a
//! child run of this test executable has an interposed malloc (tests/real_time/count_malloc.c,
//! compiled here and loaded with LD_PRELOAD) that counts every call of the thread that asks,
//! the FMU libraries' included. No fmi2SetReal, fmi2DoStep or fmi2GetReal may make one after
//! the first step, in any scenario of `real_time/scenarios.rs`.
#![cfg(all(target_os = "linux", target_env = "gnu"))]

#[path = "real_time/scenarios.rs"]
mod scenarios;

use ewb::ModelId;
use ewb_test_support::fmi2::Fmu;
use scenarios::Calls;
use std::process::Command;

/// Set in the child run, which has the interposed heap.
const CHILD: &str = "EWB_MALLOC_CHILD";

/// The interposed heap's controls, found in the process (LD_PRELOAD put them there).
struct Counter {
    _this: libloading::os::unix::Library,
    start: unsafe extern "C" fn(),
    stop: unsafe extern "C" fn() -> u64,
}

impl Counter {
    fn find() -> Counter {
        let this = libloading::os::unix::Library::this();
        // SAFETY: the shim's functions, of these types.
        unsafe {
            let start = *this
                .get::<unsafe extern "C" fn()>(b"ewb_count_start")
                .expect("the interposed heap is loaded (LD_PRELOAD)");
            let stop = *this
                .get::<unsafe extern "C" fn() -> u64>(b"ewb_count_stop")
                .expect("the interposed heap is loaded (LD_PRELOAD)");
            Counter {
                _this: this,
                start,
                stop,
            }
        }
    }

    fn count(&self, on: bool) -> u64 {
        // SAFETY: the shim's functions take and touch nothing but its thread-local counter.
        unsafe {
            if on {
                (self.start)();
                0
            } else {
                (self.stop)()
            }
        }
    }
}

fn calls_of(libraries: &[Fmu]) -> impl Fn(ModelId) -> Calls + '_ {
    move |id| {
        let fmu = &libraries[ModelId::ALL.iter().position(|&m| m == id).unwrap()];
        Calls {
            instantiate: fmu.sym("fmi2Instantiate"),
            setup: fmu.sym("fmi2SetupExperiment"),
            enter_init: fmu.sym("fmi2EnterInitializationMode"),
            exit_init: fmu.sym("fmi2ExitInitializationMode"),
            set_real: fmu.sym("fmi2SetReal"),
            set_integer: fmu.sym("fmi2SetInteger"),
            get_real: fmu.sym("fmi2GetReal"),
            do_step: fmu.sym("fmi2DoStep"),
            free: fmu.sym("fmi2FreeInstance"),
        }
    }
}

/// The child's work: first that the count sees a library's heap calls (fmi2Instantiate
/// allocates the instance), then every scenario on every brake.
fn child() {
    let counter = Counter::find();
    let count = |on| counter.count(on);
    let libraries: Vec<Fmu> = ModelId::ALL.iter().map(|&id| Fmu::load(id)).collect();
    count(true);
    let c = libraries[0].instantiate("counted");
    let made = count(false);
    libraries[0].free(c);
    assert!(
        made > 0,
        "fmi2Instantiate made no counted heap call: the count is blind"
    );
    scenarios::assert_no_heap_calls(&calls_of(&libraries), 30.0, 100_000, &count);
    scenarios::assert_fleet_shares(calls_of(&libraries)(ModelId::Benchmark), &count);
}

/// Run by the test below in a child process with the interposed heap; on its own it
/// does nothing.
#[test]
fn child_run_with_the_interposed_heap() {
    if std::env::var_os(CHILD).is_some() {
        child();
    }
}

/// 7 brakes x 7 scenarios of 30 s each through the shipped libraries, in a child run with
/// the interposed heap: not one heap call after each run's first step.
#[test]
fn no_step_calls_malloc_after_the_first() {
    let dir = tempfile::tempdir().unwrap();
    let shim = dir.path().join("count_malloc.so");
    let source = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/real_time/count_malloc.c"
    );
    let cc = std::env::var("CC").unwrap_or_else(|_| "cc".into());
    let built = Command::new(&cc)
        .args(["-shared", "-fPIC", "-O2", "-o"])
        .arg(&shim)
        .arg(source)
        .status()
        .unwrap_or_else(|e| panic!("{cc}: {e}"));
    assert!(built.success(), "{cc} could not build the interposed heap");
    let out = Command::new(std::env::current_exe().unwrap())
        .args([
            "--exact",
            "child_run_with_the_interposed_heap",
            "--nocapture",
        ])
        .env(CHILD, "1")
        .env("LD_PRELOAD", &shim)
        .output()
        .unwrap();
    let text =
        String::from_utf8_lossy(&out.stdout).to_string() + &String::from_utf8_lossy(&out.stderr);
    println!("{text}");
    assert!(out.status.success(), "the child run failed:\n{text}");
    assert!(text.contains("1 passed"), "the child ran no test:\n{text}");
}
