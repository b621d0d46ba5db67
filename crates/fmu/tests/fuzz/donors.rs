//! FMU states from elsewhere: what the test knows of a state, and donor instances of the same
//! model, of the other interface and of another library.

use super::*;

/// What the test knows of an FMU state: where it is, and the instance it describes.
#[derive(Clone, Copy, Debug)]
pub(super) struct Saved {
    pub(super) st: St,
    pub(super) time: f64,
    /// stopTime and the startTime it was set with.
    pub(super) stop: Option<(f64, f64)>,
}

/// States and blobs from other instances, made once per sequence.
pub(super) struct Others {
    pub(super) sibling: (fmi2Component, fmi2FMUstate, Vec<u8>),
    pub(super) other_interface: (fmi2Component, fmi2FMUstate, Vec<u8>),
    pub(super) other_library: (fmi2Component, fmi2FMUstate, Vec<u8>),
}

/// An initialised instance of `fmu` of the given interface, with one state and its blob.
pub(super) fn donor(fmu: &Fmu, name: &str, me: bool) -> (fmi2Component, fmi2FMUstate, Vec<u8>) {
    let c = if me {
        fmu.instantiate_me(name)
    } else {
        fmu.instantiate(name)
    };
    fmu.initialize(c);
    let s = fmu.new_state(c);
    let blob = fmu.serialize(c, s).unwrap();
    (c, s, blob)
}
