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
        let set_state: unsafe extern "C" fn(fmi2Component, fmi2FMUstate) -> fmi2Status =
            fmu.sym("fmi2SetFMUstate");
        let free_state: unsafe extern "C" fn(fmi2Component, *mut fmi2FMUstate) -> fmi2Status =
            fmu.sym("fmi2FreeFMUstate");
        let size: unsafe extern "C" fn(fmi2Component, fmi2FMUstate, *mut usize) -> fmi2Status =
            fmu.sym("fmi2SerializedFMUstateSize");
        let serialize: unsafe extern "C" fn(
            fmi2Component,
            fmi2FMUstate,
            *mut fmi2Byte,
            usize,
        ) -> fmi2Status = fmu.sym("fmi2SerializeFMUstate");
        let deserialize: unsafe extern "C" fn(
            fmi2Component,
            *const fmi2Byte,
            usize,
            *mut fmi2FMUstate,
        ) -> fmi2Status = fmu.sym("fmi2DeSerializeFMUstate");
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
            let mut copy: fmi2FMUstate = std::ptr::null_mut();
            // SAFETY: valid pointers; both states are freed here.
            unsafe {
                assert_eq!(get_state(c, &mut state), OK);
                let mut n = 0;
                assert_eq!(size(c, state, &mut n), OK);
                let mut bytes = vec![0u8; n];
                assert_eq!(
                    serialize(c, state, bytes.as_mut_ptr() as *mut fmi2Byte, n),
                    OK
                );
                assert_eq!(
                    deserialize(c, bytes.as_ptr() as *const fmi2Byte, n, &mut copy),
                    OK
                );
                assert_eq!(set_state(c, copy), OK);
                bytes[n / 2] ^= 1;
                assert_eq!(
                    deserialize(c, bytes.as_ptr() as *const fmi2Byte, n, &mut copy),
                    ERROR
                );
                assert_eq!(free_state(c, &mut state), OK);
                assert_eq!(free_state(c, &mut copy), OK);
            }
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
