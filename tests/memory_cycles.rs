//! The workload that `scripts/memcheck.sh` runs under valgrind memcheck (ignored in the normal
//! test run, where it would prove nothing): 1,000 cycles per model of instantiate, set
//! parameters, initialise, step, the FMU-state calls (refused until they are supported),
//! reset, step again, terminate and free, with logging on so that every message path runs.
mod common;

use common::ffi::*;
use ewb::ModelId;
use ewb::brake_fmu::VR_PARAMETERS;
use ewb::fmi::sys::*;

#[test]
#[ignore = "run by scripts/memcheck.sh under valgrind"]
fn thousand_cycles_per_model() {
    let cycles: usize = std::env::var("EWB_CYCLES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(1000);
    for id in ModelId::ALL {
        let fmu = Fmu::load(id);
        let debug: unsafe extern "C" fn(
            fmi2Component,
            i32,
            usize,
            *const fmi2String,
        ) -> fmi2Status = fmu.sym("fmi2SetDebugLogging");
        let get_state: unsafe extern "C" fn(fmi2Component, *mut fmi2FMUstate) -> fmi2Status =
            fmu.sym("fmi2GetFMUstate");
        for k in 0..cycles {
            let name = format!("cycle-{id}");
            let c = fmu.instantiate(&name);
            // SAFETY: valid arguments.
            unsafe { assert_eq!(debug(c, 1, 0, std::ptr::null()), OK) };
            assert_eq!(
                fmu.set(c, &[(VR_PARAMETERS + 7) as u32], &[5e8 + k as f64]),
                OK
            );
            fmu.initialize(c);
            fmu.run(c, 20);
            let mut state: fmi2FMUstate = std::ptr::null_mut();
            // SAFETY: a valid pointer; the call is refused (canGetAndSetFMUstate = false).
            assert_eq!(unsafe { get_state(c, &mut state) }, ERROR);
            assert_eq!(fmu.one("fmi2Reset", c), OK);
            fmu.initialize(c);
            fmu.run(c, 20);
            assert_eq!(fmu.one("fmi2Terminate", c), OK);
            fmu.free(c);
            forget(&name);
        }
    }
    println!("memory cycles: {} per model, 7 models", cycles);
}
