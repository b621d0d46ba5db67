//! An FMI 3.0 library loaded through libloading: its calls with FMI 3.0's C types, and its
//! log by instance (the environment pointer is the key), for the C-ABI tests of both FMI
//! versions. The library is the one the directory `EWB_FMU3_LIBRARIES` names (the shipped
//! builds: target/binaries3/<platform>), else the native build beside the test executable.

// The helpers pass the instances the FMU made back to its functions.
#![allow(clippy::not_unsafe_ptr_arg_deref)]

use crate::Function;
use ewb::ModelId;
use ewb::brake_fmu::info;
use fmi_sys::fmi3::*;
use libloading::Library;
use std::collections::BTreeMap;
use std::ffi::{CStr, CString, c_char, c_void};
use std::sync::Mutex;

pub type Instance = *mut c_void;
pub type Status = u32;
pub const OK: Status = 0;
pub const ERROR: Status = 3;

// ---- the log ----

/// The messages logged, by the instance environment's key (one per instance).
static LOG: Mutex<BTreeMap<usize, Vec<String>>> = Mutex::new(BTreeMap::new());

/// The logger the instances get: records each message under its instance's environment.
///
/// # Safety
/// `category` and `message` are NUL-terminated strings that live during the call, as the
/// FMU passes them.
pub unsafe extern "C" fn log_message(
    environment: *mut c_void,
    status: Status,
    category: *const c_char,
    message: *const c_char,
) {
    // SAFETY: the FMU passes NUL-terminated strings that live during the call.
    let (category, message) = unsafe {
        (
            CStr::from_ptr(category).to_string_lossy().into_owned(),
            CStr::from_ptr(message).to_string_lossy().into_owned(),
        )
    };
    LOG.lock()
        .unwrap()
        .entry(environment as usize)
        .or_default()
        .push(format!("[{status} {category}] {message}"));
}

pub fn messages(key: usize) -> Vec<String> {
    LOG.lock().unwrap().get(&key).cloned().unwrap_or_default()
}

// ---- the library ----

pub struct Fmu3 {
    pub lib: Library,
    /// The brake whose table the library answers by (for fmi-export's examples, which are no
    /// brake, only a name in messages: their table is `vrs`).
    pub id: ModelId,
    /// The value references by name, read off the table once.
    vrs: std::collections::HashMap<&'static str, u32>,
    /// The instantiationToken the library accepts.
    pub token: String,
    /// The number of continuous states (Model Exchange).
    pub states: usize,
}

pub fn library(id: &str) -> std::path::PathBuf {
    match std::env::var_os("EWB_FMU3_LIBRARIES") {
        Some(dir) => {
            std::path::Path::new(&dir).join(format!("{id}{}", std::env::consts::DLL_SUFFIX))
        }
        None => built_library(id),
    }
}

/// The FMI 3.0 library `fmi3_<name>` as cargo builds it beside the test executable.
fn built_library(name: &str) -> std::path::PathBuf {
    let exe = std::env::current_exe().unwrap();
    let dir = exe.parent().unwrap().parent().unwrap().join("examples");
    let (prefix, suffix) = (std::env::consts::DLL_PREFIX, std::env::consts::DLL_SUFFIX);
    dir.join(format!("{prefix}fmi3_{name}{suffix}"))
}

/// Opens an FMU library of this workspace.
fn open(path: &std::path::Path) -> Library {
    // SAFETY: one of the workspace's FMU libraries; their initialisers do nothing.
    unsafe { Library::new(path) }.unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// A byte as an fmi3Boolean output argument (C's bool is a byte): the tests fill the byte
/// with a value that is neither false nor true first, to see that the FMU writes it.
pub fn flag(byte: &mut u8) -> *mut bool {
    (byte as *mut u8).cast::<bool>()
}

// Every function as the standard's header declares it (fmi-sys's bindings).

pub type InstantiateCs = Function<fmi3InstantiateCoSimulationTYPE>;
pub type InstantiateMe = Function<fmi3InstantiateModelExchangeTYPE>;
pub type One = Function<fmi3EnterEventModeTYPE>;
pub type EnterInit = Function<fmi3EnterInitializationModeTYPE>;
pub type GetF64 = Function<fmi3GetFloat64TYPE>;
pub type SetF64 = Function<fmi3SetFloat64TYPE>;
pub type GetI32 = Function<fmi3GetInt32TYPE>;
pub type SetI64 = Function<fmi3SetInt64TYPE>;
pub type GetI64 = Function<fmi3GetInt64TYPE>;
pub type DoStep = Function<fmi3DoStepTYPE>;
pub type Update = Function<fmi3UpdateDiscreteStatesTYPE>;
pub type Completed = Function<fmi3CompletedIntegratorStepTYPE>;
pub type SetTime = Function<fmi3SetTimeTYPE>;
pub type Vector = Function<fmi3GetContinuousStatesTYPE>;
pub type SetVector = Function<fmi3SetContinuousStatesTYPE>;
pub type GetState = Function<fmi3GetFMUStateTYPE>;
pub type SetState = Function<fmi3SetFMUStateTYPE>;
pub type Size = Function<fmi3SerializedFMUStateSizeTYPE>;
pub type Serialize = Function<fmi3SerializeFMUStateTYPE>;
pub type Deserialize = Function<fmi3DeserializeFMUStateTYPE>;
pub type Free = Function<fmi3FreeInstanceTYPE>;

/// What `do_step` answered: status, eventHandlingNeeded, earlyReturn, lastSuccessfulTime.
#[derive(Debug)]
pub struct Stepped {
    pub status: Status,
    pub event: bool,
    pub early: bool,
    pub time: f64,
}

impl Fmu3 {
    pub fn load(id: ModelId) -> Fmu3 {
        Fmu3::load_named(id.name(), id)
    }

    /// The library of the FMU `name` (the vehicle's too), with the brake table of `id` for
    /// its value references.
    pub fn load_named(name: &str, id: ModelId) -> Fmu3 {
        Fmu3::with_table(open(&library(name)), id, &info(id))
    }

    /// An example of fmi-export (`fmi_export::examples`) from cargo's build beside the test
    /// executable, with its own table; `None` (said on stderr) where it was not built, as in
    /// a cross build of this crate's tests alone (`cargo test` of the workspace builds it).
    pub fn load_example(name: &str, table: &ewb::fmi::variables::FmuInfo) -> Option<Fmu3> {
        let path = built_library(name);
        if !path.exists() {
            eprintln!(
                "{} is not built (cargo build -p fmi-export --examples): its tests are skipped",
                path.display()
            );
            return None;
        }
        Some(Fmu3::with_table(open(&path), ModelId::Benchmark, table))
    }

    fn with_table(lib: Library, id: ModelId, table: &ewb::fmi::variables::FmuInfo) -> Fmu3 {
        let vrs = table
            .variables
            .iter()
            .enumerate()
            .map(|(k, v)| (v.name, k as u32))
            .collect();
        Fmu3 {
            lib,
            id,
            vrs,
            token: table.guid.clone(),
            states: table.states.len(),
        }
    }

    pub fn sym<T: Copy>(&self, name: &str) -> T {
        // SAFETY: the caller names the function with its FMI 3.0 type.
        unsafe {
            *self
                .lib
                .get::<T>(name.as_bytes())
                .unwrap_or_else(|e| panic!("{name}: {e}"))
        }
    }

    pub fn vr(&self, name: &str) -> u32 {
        *self
            .vrs
            .get(name)
            .unwrap_or_else(|| panic!("{} has no variable {name}", self.id))
    }

    /// A Co-Simulation instance; `key` tells its messages apart.
    pub fn cs(&self, key: usize, event_mode: bool, token: Option<&str>) -> Instance {
        let f: InstantiateCs = self.sym("fmi3InstantiateCoSimulation");
        let token = CString::new(token.unwrap_or(&self.token)).unwrap();
        let name = CString::new(format!("fmi3-{key}")).unwrap();
        // SAFETY: valid strings, a valid logger, no intermediate update.
        unsafe {
            f(
                name.as_ptr(),
                token.as_ptr(),
                std::ptr::null(),
                false,
                false,
                event_mode,
                event_mode,
                std::ptr::null(),
                0,
                key as *mut c_void,
                Some(log_message),
                None,
            )
        }
    }

    pub fn me(&self, key: usize) -> Instance {
        let f: InstantiateMe = self.sym("fmi3InstantiateModelExchange");
        let token = CString::new(self.token.as_str()).unwrap();
        let name = CString::new(format!("fmi3-{key}")).unwrap();
        // SAFETY: valid strings and logger.
        unsafe {
            f(
                name.as_ptr(),
                token.as_ptr(),
                std::ptr::null(),
                false,
                false,
                key as *mut c_void,
                Some(log_message),
            )
        }
    }

    pub fn one(&self, c: Instance, name: &str) -> Status {
        // SAFETY: an instance of this library (or NULL, which it refuses).
        unsafe { self.sym::<One>(name)(c) }
    }

    pub fn enter_init(&self, c: Instance, start: f64) -> Status {
        // SAFETY: as for `one`.
        unsafe {
            self.sym::<EnterInit>("fmi3EnterInitializationMode")(c, false, 0.0, start, false, 0.0)
        }
    }

    pub fn get(&self, c: Instance, names: &[&str]) -> (Status, Vec<f64>) {
        let vrs: Vec<u32> = names.iter().map(|n| self.vr(n)).collect();
        let mut out = vec![0.0; vrs.len()];
        // SAFETY: arrays of the lengths passed.
        let s = unsafe {
            self.sym::<GetF64>("fmi3GetFloat64")(
                c,
                vrs.as_ptr(),
                vrs.len(),
                out.as_mut_ptr(),
                out.len(),
            )
        };
        (s, out)
    }

    pub fn set(&self, c: Instance, name: &str, value: f64) -> Status {
        let vr = self.vr(name);
        // SAFETY: arrays of one.
        unsafe { self.sym::<SetF64>("fmi3SetFloat64")(c, &vr, 1, &value, 1) }
    }

    pub fn do_step(&self, c: Instance, t: f64, h: f64) -> Stepped {
        // Bytes that are neither false nor true, so that a flag the FMU does not write shows.
        let (mut event, mut terminate, mut early, mut time) = (7u8, 7u8, 7u8, f64::NAN);
        // SAFETY: four valid output pointers; the FMU only writes the flags (a bool is a byte).
        let status = unsafe {
            self.sym::<DoStep>("fmi3DoStep")(
                c,
                t,
                h,
                false,
                flag(&mut event),
                flag(&mut terminate),
                flag(&mut early),
                &mut time,
            )
        };
        assert!(
            terminate == 0 || status != OK,
            "{}: never terminates",
            self.id
        );
        Stepped {
            status,
            event: event == 1,
            early: early == 1,
            time,
        }
    }

    /// fmi3UpdateDiscreteStates: (status, nextEventTime if defined).
    pub fn update(&self, c: Instance) -> (Status, Option<f64>) {
        let (mut a, mut b, mut n, mut v, mut d, mut t) = (7u8, 7u8, 7u8, 7u8, 7u8, f64::NAN);
        // SAFETY: six valid output pointers; the FMU only writes the flags.
        let s = unsafe {
            self.sym::<Update>("fmi3UpdateDiscreteStates")(
                c,
                flag(&mut a),
                flag(&mut b),
                flag(&mut n),
                flag(&mut v),
                flag(&mut d),
                &mut t,
            )
        };
        if s == OK {
            assert_eq!(
                (a, b, n, v),
                (0, 0, 0, 0),
                "{}: no iteration, no change",
                self.id
            );
        }
        (s, (d == 1).then_some(t))
    }

    /// Enters Event Mode, updates, returns to Step Mode.
    pub fn handle_event(&self, c: Instance) {
        assert_eq!(self.one(c, "fmi3EnterEventMode"), OK);
        assert_eq!(self.update(c).0, OK);
        assert_eq!(self.one(c, "fmi3EnterStepMode"), OK);
    }

    pub fn serialize(&self, c: Instance) -> Vec<u8> {
        let mut state = std::ptr::null_mut();
        // SAFETY: valid output pointers and buffers of the sizes passed.
        unsafe {
            assert_eq!(self.sym::<GetState>("fmi3GetFMUState")(c, &mut state), OK);
            let mut size = 0;
            assert_eq!(
                self.sym::<Size>("fmi3SerializedFMUStateSize")(c, state, &mut size),
                OK
            );
            let mut blob = vec![0u8; size];
            assert_eq!(
                self.sym::<Serialize>("fmi3SerializeFMUState")(c, state, blob.as_mut_ptr(), size),
                OK
            );
            blob
        }
    }

    pub fn restore(&self, c: Instance, blob: &[u8]) -> Status {
        let mut state = std::ptr::null_mut();
        // SAFETY: a valid buffer and output pointer.
        unsafe {
            let s = self.sym::<Deserialize>("fmi3DeserializeFMUState")(
                c,
                blob.as_ptr(),
                blob.len(),
                &mut state,
            );
            if s != OK {
                return s;
            }
            self.sym::<SetState>("fmi3SetFMUState")(c, state)
        }
    }

    pub fn free(&self, c: Instance) {
        // SAFETY: an instance of this library, freed once.
        unsafe { self.sym::<Free>("fmi3FreeInstance")(c) }
    }
}

impl Fmu3 {
    /// After fmi3ExitInitializationMode with Event Mode: the update, then Step Mode.
    pub fn handle_event_after_init(&self, c: Instance) {
        assert_eq!(self.update(c).0, OK);
        assert_eq!(self.one(c, "fmi3EnterStepMode"), OK);
    }
}

pub type Derivative = Function<fmi3GetDirectionalDerivativeTYPE>;
pub type OutputDerivatives = Function<fmi3GetOutputDerivativesTYPE>;

impl Fmu3 {
    /// fmi3GetDirectionalDerivative (`adjoint` false) or fmi3GetAdjointDerivative.
    pub fn derivative(
        &self,
        c: Instance,
        adjoint: bool,
        unknowns: &[u32],
        knowns: &[u32],
        seed: &[f64],
    ) -> Vec<f64> {
        let name = if adjoint {
            "fmi3GetAdjointDerivative"
        } else {
            "fmi3GetDirectionalDerivative"
        };
        let mut out = vec![
            f64::NAN;
            if adjoint {
                knowns.len()
            } else {
                unknowns.len()
            }
        ];
        // SAFETY: arrays of the lengths passed.
        let s = unsafe {
            self.sym::<Derivative>(name)(
                c,
                unknowns.as_ptr(),
                unknowns.len(),
                knowns.as_ptr(),
                knowns.len(),
                seed.as_ptr(),
                seed.len(),
                out.as_mut_ptr(),
                out.len(),
            )
        };
        assert_eq!(s, OK, "{name}");
        out
    }
}
