//! What the tests, the fuzzer and the benchmarks of the workspace share (dev only):
//!
//! - [`reference`]: the 320-bit reference the numerics are tested against (no FMI);
//! - [`ffi`] (feature `ffi`): an FMI 2.0 FMU library loaded through libloading, its calls and
//!   its log; [`ffi3`] the same for FMI 3.0;
//! - [`heap`] (feature `ffi`, glibc): the process's heap in use.

pub mod reference;

#[cfg(feature = "ffi")]
pub mod ffi;

#[cfg(feature = "ffi")]
pub mod ffi3;

#[cfg(all(feature = "ffi", target_os = "linux"))]
pub mod heap;
