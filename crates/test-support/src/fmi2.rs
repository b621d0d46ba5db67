//! Loading an FMU library through libloading, with its log captured (fmi-sys's C logger
//! formats the message, then calls the `log` crate, which this module records).
// The helpers pass the components and states the FMU made back to its functions: the tests'
// subject is what the FMU does with them, NULL and foreign pointers included.
#![allow(clippy::not_unsafe_ptr_arg_deref)]

use crate::Function;
use ewb::ModelId;
use ewb::brake_fmu::info;
use ewb::fmi::sys::*;
use libloading::Library;
use std::collections::BTreeMap;
use std::ffi::CString;
use std::sync::{Mutex, Once};

pub const OK: fmi2Status = fmi2Status_fmi2OK;
pub const WARNING: fmi2Status = fmi2Status_fmi2Warning;
pub const ERROR: fmi2Status = fmi2Status_fmi2Error;

// ---- capturing the FMU's log (fmi-sys's C logger formats, then calls the `log` crate) ----

/// The messages logged, by instance name.
static LOG: Mutex<BTreeMap<String, Vec<String>>> = Mutex::new(BTreeMap::new());
static INIT: Once = Once::new();

struct Capture;
impl log::Log for Capture {
    fn enabled(&self, _: &log::Metadata) -> bool {
        true
    }
    fn log(&self, r: &log::Record) {
        LOG.lock()
            .unwrap()
            .entry(r.target().to_string())
            .or_default()
            .push(r.args().to_string());
    }
    fn flush(&self) {}
}

/// The messages logged so far for one instance name.
pub fn messages(name: &str) -> Vec<String> {
    LOG.lock().unwrap().get(name).cloned().unwrap_or_default()
}

/// How many messages were logged so far for one instance name.
pub fn message_count(name: &str) -> usize {
    LOG.lock().unwrap().get(name).map_or(0, Vec::len)
}

/// Drops the messages of an instance name (long runs keep memory flat).
pub fn forget(name: &str) {
    LOG.lock().unwrap().remove(name);
}

pub fn callbacks() -> fmi2CallbackFunctions {
    INIT.call_once(|| {
        log::set_logger(&Capture).unwrap();
        log::set_max_level(log::LevelFilter::Trace);
    });
    fmi2CallbackFunctions {
        logger: Some(fmi_sys::fmi2::logger::callback_logger_handler),
        allocateMemory: None,
        freeMemory: None,
        stepFinished: None,
        componentEnvironment: std::ptr::null_mut(),
    }
}

// ---- the library ----

/// An FMU library as the FMU carries it in binaries/<platform>/: <ID>.so on Linux, <ID>.dll on
/// Windows.
pub fn shipped_library(dir: &std::path::Path, id: &str) -> std::path::PathBuf {
    dir.join(format!("{id}{}", std::env::consts::DLL_SUFFIX))
}

/// An FMU library as cargo builds it beside the test executable: examples/lib<ID>.so,
/// examples/<ID>.dll.
pub fn built_library(id: &str) -> std::path::PathBuf {
    let exe = std::env::current_exe().unwrap();
    let dir = exe.parent().unwrap().parent().unwrap().join("examples");
    let (prefix, suffix) = (std::env::consts::DLL_PREFIX, std::env::consts::DLL_SUFFIX);
    dir.join(format!("{prefix}{id}{suffix}"))
}

/// The library under test: the shipped one from the directory `EWB_FMU_LIBRARIES` names (as
/// scripts/test.sh sets it: target/binaries/linux64 or win64, the builds packed into the
/// FMUs), else the native build beside the test executable.
pub fn library(id: &str) -> std::path::PathBuf {
    match std::env::var_os("EWB_FMU_LIBRARIES") {
        Some(dir) => shipped_library(std::path::Path::new(&dir), id),
        None => built_library(id),
    }
}

pub struct Fmu {
    pub lib: Library,
    pub id: ModelId,
}

// Every function as the standard's header declares it (fmi-sys's bindings).
pub type Get = Function<fmi2GetRealTYPE>;
pub type Set = Function<fmi2SetRealTYPE>;
pub type SetI = Function<fmi2SetIntegerTYPE>;
pub type GetI = Function<fmi2GetIntegerTYPE>;
pub type One = Function<fmi2EnterInitializationModeTYPE>;
pub type GetState = Function<fmi2GetFMUstateTYPE>;
pub type SetState = Function<fmi2SetFMUstateTYPE>;
pub type FreeState = Function<fmi2FreeFMUstateTYPE>;
pub type Size = Function<fmi2SerializedFMUstateSizeTYPE>;
pub type Serialize = Function<fmi2SerializeFMUstateTYPE>;
pub type Deserialize = Function<fmi2DeSerializeFMUstateTYPE>;
pub type Vector = Function<fmi2GetDerivativesTYPE>;
pub type SetVector = Function<fmi2SetContinuousStatesTYPE>;
pub type SetTime = Function<fmi2SetTimeTYPE>;
pub type Instantiate = Function<fmi2InstantiateTYPE>;
pub type Setup = Function<fmi2SetupExperimentTYPE>;
pub type DoStep = Function<fmi2DoStepTYPE>;
pub type Free = Function<fmi2FreeInstanceTYPE>;
pub type EventIndicators = Function<fmi2GetEventIndicatorsTYPE>;
pub type NewDiscrete = Function<fmi2NewDiscreteStatesTYPE>;
pub type RealStatus = Function<fmi2GetRealStatusTYPE>;
pub type Version = Function<fmi2GetVersionTYPE>;
pub type DebugLogging = Function<fmi2SetDebugLoggingTYPE>;
pub type CompletedIntegratorStep = Function<fmi2CompletedIntegratorStepTYPE>;
pub type DirectionalDerivative = Function<fmi2GetDirectionalDerivativeTYPE>;
pub type SetInputDerivatives = Function<fmi2SetRealInputDerivativesTYPE>;
pub type GetOutputDerivatives = Function<fmi2GetRealOutputDerivativesTYPE>;
pub type SetB = Function<fmi2SetBooleanTYPE>;
pub type GetB = Function<fmi2GetBooleanTYPE>;

impl Fmu {
    /// The FMU's library: the shipped one from the directory `EWB_FMU_LIBRARIES` names (as
    /// scripts/test.sh sets it: target/binaries/linux64, the portable build packed into the
    /// FMUs), else the native build of the examples beside the test executable.
    pub fn load(id: ModelId) -> Fmu {
        Fmu::load_from(id, &library(id.name()))
    }

    /// The native build of the FMU's library (target/release/examples).
    pub fn load_native(id: ModelId) -> Fmu {
        Fmu::load_from(id, &built_library(id.name()))
    }

    pub fn load_from(id: ModelId, path: &std::path::Path) -> Fmu {
        // SAFETY: our own FMU library; its initialisers do nothing.
        let lib =
            unsafe { Library::new(path) }.unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        Fmu { lib, id }
    }

    pub fn sym<T: Copy>(&self, name: &str) -> T {
        // SAFETY: the caller names the function with its FMI type.
        unsafe {
            *self
                .lib
                .get::<T>(name.as_bytes())
                .unwrap_or_else(|e| panic!("{name}: {e}"))
        }
    }

    pub fn instantiate_with(
        &self,
        name: Option<&str>,
        ty: fmi2Type,
        guid: &str,
        cb: Option<&fmi2CallbackFunctions>,
    ) -> fmi2Component {
        let f: Instantiate = self.sym("fmi2Instantiate");
        let name = name.map(|n| CString::new(n).unwrap());
        let guid = CString::new(guid).unwrap();
        // SAFETY: valid strings or NULL, callbacks valid or NULL.
        unsafe {
            f(
                name.as_ref().map_or(std::ptr::null(), |n| n.as_ptr()),
                ty,
                guid.as_ptr(),
                c"file:///nowhere".as_ptr(),
                cb.map_or(std::ptr::null(), |c| c as *const _),
                0,
                0,
            )
        }
    }

    pub fn instantiate(&self, name: &str) -> fmi2Component {
        let c = self.instantiate_with(
            Some(name),
            fmi2Type_fmi2CoSimulation,
            &info(self.id).guid,
            Some(&callbacks()),
        );
        assert!(!c.is_null(), "{:?}", messages(name));
        c
    }

    /// A Model Exchange instance.
    pub fn instantiate_me(&self, name: &str) -> fmi2Component {
        let c = self.instantiate_with(
            Some(name),
            fmi2Type_fmi2ModelExchange,
            &info(self.id).guid,
            Some(&callbacks()),
        );
        assert!(!c.is_null(), "{:?}", messages(name));
        c
    }

    pub fn one(&self, f: &str, c: fmi2Component) -> fmi2Status {
        // SAFETY: an FMI function of one component argument.
        unsafe { self.sym::<One>(f)(c) }
    }

    /// fmi2SetupExperiment from `start`, with a stop time if given.
    pub fn setup_with(&self, c: fmi2Component, start: f64, stop: Option<f64>) -> fmi2Status {
        let f: Setup = self.sym("fmi2SetupExperiment");
        // SAFETY: a live component, or one the test means to be refused.
        unsafe {
            f(
                c,
                0,
                0.0,
                start,
                i32::from(stop.is_some()),
                stop.unwrap_or(0.0),
            )
        }
    }

    pub fn setup(&self, c: fmi2Component) -> fmi2Status {
        let f: Setup = self.sym("fmi2SetupExperiment");
        // SAFETY: a live component.
        unsafe { f(c, 0, 0.0, 0.0, 0, 0.0) }
    }

    /// Sets a whole design (the 15 parameters and the actuation) before initialization.
    pub fn set_design(&self, c: fmi2Component, p: &ewb::Parameters) {
        let values: Vec<f64> = ewb::brake::parameters::REAL_PARAMETERS
            .iter()
            .map(|r| (r.get)(p))
            .collect();
        let vrs: Vec<u32> = (0..values.len())
            .map(|k| vr(ewb::brake::parameters::REAL_PARAMETERS[k].name))
            .collect();
        assert!(self.set(c, &vrs, &values) <= WARNING);
        let actuation = if p.actuation == ewb::Actuation::Tangential {
            1
        } else {
            2
        };
        assert_eq!(self.set_int(c, &[vr("actuation")], &[actuation]), OK);
    }

    pub fn initialize(&self, c: fmi2Component) {
        assert_eq!(self.setup(c), OK);
        assert_eq!(self.one("fmi2EnterInitializationMode", c), OK);
        assert_eq!(self.one("fmi2ExitInitializationMode", c), OK);
    }

    pub fn get(&self, c: fmi2Component, vrs: &[u32]) -> (fmi2Status, Vec<f64>) {
        let mut v = vec![f64::NAN; vrs.len()];
        // SAFETY: arrays of the given length.
        let s =
            unsafe { self.sym::<Get>("fmi2GetReal")(c, vrs.as_ptr(), vrs.len(), v.as_mut_ptr()) };
        (s, v)
    }

    pub fn set(&self, c: fmi2Component, vrs: &[u32], v: &[f64]) -> fmi2Status {
        // SAFETY: arrays of the given length.
        unsafe { self.sym::<Set>("fmi2SetReal")(c, vrs.as_ptr(), vrs.len(), v.as_ptr()) }
    }

    pub fn set_int(&self, c: fmi2Component, vrs: &[u32], v: &[i32]) -> fmi2Status {
        // SAFETY: arrays of the given length.
        unsafe { self.sym::<SetI>("fmi2SetInteger")(c, vrs.as_ptr(), vrs.len(), v.as_ptr()) }
    }

    pub fn step(&self, c: fmi2Component, t: f64, h: f64) -> fmi2Status {
        let f: DoStep = self.sym("fmi2DoStep");
        // SAFETY: a live component.
        unsafe { f(c, t, h, 1) }
    }

    // ---- FMU states ----

    /// fmi2GetFMUstate into `*state` (NULL: a new one).
    pub fn get_state(&self, c: fmi2Component, state: &mut fmi2FMUstate) -> fmi2Status {
        // SAFETY: a valid pointer to the state variable.
        unsafe { self.sym::<GetState>("fmi2GetFMUstate")(c, state) }
    }

    /// A new FMU state, which must succeed.
    pub fn new_state(&self, c: fmi2Component) -> fmi2FMUstate {
        let mut s = std::ptr::null_mut();
        assert_eq!(self.get_state(c, &mut s), OK);
        assert!(!s.is_null());
        s
    }

    pub fn set_state(&self, c: fmi2Component, state: fmi2FMUstate) -> fmi2Status {
        // SAFETY: the state is one of the FMU's, or one the test means to be refused.
        unsafe { self.sym::<SetState>("fmi2SetFMUstate")(c, state) }
    }

    pub fn free_state(&self, c: fmi2Component, state: &mut fmi2FMUstate) -> fmi2Status {
        // SAFETY: a valid pointer to the state variable.
        unsafe { self.sym::<FreeState>("fmi2FreeFMUstate")(c, state) }
    }

    /// fmi2SerializedFMUstateSize and fmi2SerializeFMUstate; the status of the first that
    /// fails.
    pub fn serialize(&self, c: fmi2Component, state: fmi2FMUstate) -> Result<Vec<u8>, fmi2Status> {
        let mut n = 0;
        // SAFETY: valid pointers; the buffer has the size the FMU asked for.
        unsafe {
            let s = self.sym::<Size>("fmi2SerializedFMUstateSize")(c, state, &mut n);
            if s != OK {
                return Err(s);
            }
            let mut bytes = vec![0u8; n];
            let s = self.sym::<Serialize>("fmi2SerializeFMUstate")(
                c,
                state,
                bytes.as_mut_ptr() as *mut fmi2Byte,
                n,
            );
            if s != OK {
                return Err(s);
            }
            Ok(bytes)
        }
    }

    /// fmi2DeSerializeFMUstate into `*state`.
    pub fn deserialize(
        &self,
        c: fmi2Component,
        bytes: &[u8],
        state: &mut fmi2FMUstate,
    ) -> fmi2Status {
        // SAFETY: a buffer of bytes.len() bytes and a valid pointer to the state variable.
        unsafe {
            self.sym::<Deserialize>("fmi2DeSerializeFMUstate")(
                c,
                bytes.as_ptr() as *const fmi2Byte,
                bytes.len(),
                state,
            )
        }
    }

    /// fmi2DeSerializeFMUstate and fmi2SetFMUstate (as `fmi3::Fmu3::restore`); the status of
    /// the first that fails.
    pub fn restore(&self, c: fmi2Component, bytes: &[u8]) -> fmi2Status {
        let mut state = std::ptr::null_mut();
        match self.deserialize(c, bytes, &mut state) {
            OK => self.set_state(c, state),
            failed => failed,
        }
    }

    // ---- Model Exchange ----

    pub fn set_time(&self, c: fmi2Component, t: f64) -> fmi2Status {
        // SAFETY: a live component.
        unsafe { self.sym::<SetTime>("fmi2SetTime")(c, t) }
    }

    pub fn set_states(&self, c: fmi2Component, x: &[f64]) -> fmi2Status {
        // SAFETY: an array of x.len().
        unsafe { self.sym::<SetVector>("fmi2SetContinuousStates")(c, x.as_ptr(), x.len()) }
    }

    /// fmi2GetDerivatives for the model's n states.
    pub fn derivatives(&self, c: fmi2Component) -> (fmi2Status, Vec<f64>) {
        let mut dx = vec![f64::NAN; self.id.order()];
        // SAFETY: an array of n.
        let s = unsafe { self.sym::<Vector>("fmi2GetDerivatives")(c, dx.as_mut_ptr(), dx.len()) };
        (s, dx)
    }

    pub fn free(&self, c: fmi2Component) {
        let f: Free = self.sym("fmi2FreeInstance");
        // SAFETY: a component from fmi2Instantiate, or NULL.
        unsafe { f(c) }
    }

    /// F_c after n steps of 1 ms at 12 V, then -4 V.
    pub fn run(&self, c: fmi2Component, n: usize) -> Vec<f64> {
        (0..n)
            .map(|k| {
                let u = if k < n / 2 { 12.0 } else { -4.0 };
                assert_eq!(self.set(c, &[vr("V_m")], &[u]), OK);
                assert_eq!(self.step(c, k as f64 * 1e-3, 1e-3), OK);
                self.get(c, &[vr("F_c")]).1[0]
            })
            .collect()
    }
}

/// The value reference of a variable of the table all seven FMUs share, by its name in the
/// modelDescription: tests name variables, they never count them.
pub fn vr(name: &str) -> u32 {
    // Read off the table once: tests call this at every step.
    static SHARED: std::sync::OnceLock<BTreeMap<&'static str, u32>> = std::sync::OnceLock::new();
    let table = SHARED.get_or_init(|| {
        info(ModelId::Benchmark)
            .variables
            .iter()
            .enumerate()
            .map(|(k, v)| (v.name, k as u32))
            .collect()
    });
    *table
        .get(name)
        .unwrap_or_else(|| panic!("{} has no variable {name}", ModelId::Benchmark))
}

/// The value reference of a variable of one model's FMU (its state derivatives differ).
pub fn vr_of(id: ModelId, name: &str) -> u32 {
    info(id)
        .value_reference(name)
        .unwrap_or_else(|| panic!("{id} has no variable {name}"))
        .0
}

/// The value references of several variables of the shared table, by name.
pub fn vrs(names: &[&str]) -> Vec<u32> {
    names.iter().map(|n| vr(n)).collect()
}

pub fn logged(name: &str, text: &str) -> bool {
    messages(name).iter().any(|m| m.contains(text))
}

/// A serialised FMU state with its FNV-1a checksum recomputed after an edit (the checksum
/// guards against accidents, not edits).
pub fn reseal(mut b: Vec<u8>) -> Vec<u8> {
    let n = b.len() - 8;
    let sum = b[..n].iter().fold(0xcbf29ce484222325u64, |h, &x| {
        (h ^ u64::from(x)).wrapping_mul(0x100000001b3)
    });
    b[n..].copy_from_slice(&sum.to_le_bytes());
    b
}
