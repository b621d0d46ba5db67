//! What the tests, the fuzzer and the benchmarks of the workspace share (dev only):
//!
//! - [`reference`]: the 320-bit reference the numerics are tested against (no FMI);
//! - [`fmi2`] (feature `ffi`): an FMI 2.0 FMU library loaded through libloading, its calls
//!   typed by fmi-sys's bindings of the standard's header, and its log; [`fmi3`] the same for
//!   FMI 3.0;
//! - [`heap`] (feature `ffi`, glibc): the process's heap in use.

pub mod reference;

#[cfg(feature = "ffi")]
pub mod fmi2;

#[cfg(feature = "ffi")]
pub mod fmi3;

#[cfg(all(feature = "ffi", target_os = "linux"))]
pub mod heap;

/// The function type inside one of fmi-sys's bindings of the standard's headers
/// (`fmi2DoStepTYPE` is `Option<unsafe extern "C" fn ...>`): what the loaders type every
/// function by, so that a test calls the FMU with the header's C signature and no other.
#[cfg(feature = "ffi")]
pub trait Binding {
    /// The `unsafe extern "C" fn` of the binding.
    type Function: Copy;
}

#[cfg(feature = "ffi")]
impl<F: Copy> Binding for Option<F> {
    type Function = F;
}

/// The C function of binding `B`: `Function<fmi2DoStepTYPE>`.
#[cfg(feature = "ffi")]
pub type Function<B> = <B as Binding>::Function;
