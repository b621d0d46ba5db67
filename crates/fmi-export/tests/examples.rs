//! The example FMUs' libraries (`cargo test` builds the cdylib examples beside the test),
//! loaded as an importer loads them, each function typed by fmi-sys's bindings of the
//! standard's headers, against the exact solutions: Dahlquist's e^(-t), BouncingBall's first
//! impact at sqrt(2 h_0 / |g|) and its rebound, in both versions and both interfaces.

use fmi_export::examples::{BouncingBall, Dahlquist};
use fmi_export::model::{Model, info_of};
use fmi_sys::{fmi2, fmi3};
use libloading::Library;
use std::ffi::CString;
use std::ptr::{null, null_mut};

const G: f64 = 9.81;

/// The library of example `name` (FMI 3.0's carry the prefix fmi3_).
fn library(name: &str) -> Library {
    let exe = std::env::current_exe().expect("the test knows its path");
    let dir = exe
        .parent()
        .and_then(|d| d.parent())
        .expect("target/<profile>/deps");
    let path = dir.join("examples").join(format!("lib{name}.so"));
    // SAFETY: the example's library, built by cargo for this test; its initialisers are Rust's.
    unsafe { Library::new(&path) }.unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// The function `name` of `lib`, typed by fmi-sys (`Option<unsafe extern "C" fn ...>`).
fn function<T: Copy>(lib: &Library, name: &str) -> T {
    // SAFETY: T is the binding of the function's C type; the symbol is the FMU's export.
    unsafe {
        *lib.get::<T>(name.as_bytes())
            .unwrap_or_else(|e| panic!("{name}: {e}"))
    }
}

/// An instance of model `M`'s FMI 2.0 library.
fn fmi2_instance<M: Model>(lib: &Library, kind: fmi2::fmi2Type) -> fmi2::fmi2Component {
    let callbacks = fmi2::fmi2CallbackFunctions {
        logger: None,
        allocateMemory: None,
        freeMemory: None,
        stepFinished: None,
        componentEnvironment: null_mut(),
    };
    let instantiate: fmi2::fmi2InstantiateTYPE = function(lib, "fmi2Instantiate");
    let (name, guid) = (
        CString::new("example").unwrap(),
        CString::new(info_of::<M>().guid).unwrap(),
    );
    // SAFETY: valid strings and callbacks that live during the call.
    let c = unsafe {
        instantiate.unwrap()(name.as_ptr(), kind, guid.as_ptr(), null(), &callbacks, 0, 0)
    };
    assert!(!c.is_null(), "the library accepts its own GUID");
    c
}

fn fmi2_start(lib: &Library, c: fmi2::fmi2Component) {
    let setup: fmi2::fmi2SetupExperimentTYPE = function(lib, "fmi2SetupExperiment");
    let enter: fmi2::fmi2EnterInitializationModeTYPE = function(lib, "fmi2EnterInitializationMode");
    let exit: fmi2::fmi2ExitInitializationModeTYPE = function(lib, "fmi2ExitInitializationMode");
    // SAFETY: c is the library's own instance.
    unsafe {
        assert_eq!(
            setup.unwrap()(c, 0, 0.0, 0.0, 0, 0.0),
            fmi2::fmi2Status_fmi2OK
        );
        assert_eq!(enter.unwrap()(c), fmi2::fmi2Status_fmi2OK);
        assert_eq!(exit.unwrap()(c), fmi2::fmi2Status_fmi2OK);
    }
}

fn fmi2_real(lib: &Library, c: fmi2::fmi2Component, vr: u32) -> f64 {
    let get: fmi2::fmi2GetRealTYPE = function(lib, "fmi2GetReal");
    let mut v = f64::NAN;
    // SAFETY: one value reference, one value.
    assert_eq!(
        unsafe { get.unwrap()(c, &vr, 1, &mut v) },
        fmi2::fmi2Status_fmi2OK
    );
    v
}

#[test]
fn fmi2_dahlquist_co_simulation_is_the_exponential_and_refuses_misuse() {
    let lib = library("Dahlquist");
    let c = fmi2_instance::<Dahlquist>(&lib, fmi2::fmi2Type_fmi2CoSimulation);
    let step: fmi2::fmi2DoStepTYPE = function(&lib, "fmi2DoStep");
    // SAFETY: c is the library's own instance; NULL is refused, not read.
    unsafe {
        assert_eq!(
            step.unwrap()(c, 0.0, 0.1, 1),
            fmi2::fmi2Status_fmi2Error,
            "before init"
        );
        assert_eq!(
            step.unwrap()(null_mut(), 0.0, 0.1, 1),
            fmi2::fmi2Status_fmi2Error
        );
    }
    let free: fmi2::fmi2FreeInstanceTYPE = function(&lib, "fmi2FreeInstance");
    // SAFETY: the library's own instance, freed once.
    unsafe { free.unwrap()(c) };
    let c = fmi2_instance::<Dahlquist>(&lib, fmi2::fmi2Type_fmi2CoSimulation);
    fmi2_start(&lib, c);
    let mut t = 0.0;
    for _ in 0..100 {
        // SAFETY: as above.
        assert_eq!(
            unsafe { step.unwrap()(c, t, 0.1, 1) },
            fmi2::fmi2Status_fmi2OK
        );
        t += 0.1;
        let x = fmi2_real(&lib, c, 1);
        assert!((x / (-t).exp() - 1.0).abs() < 1e-13, "x({t}) = {x}");
    }
    // SAFETY: the library's own instance, freed once.
    unsafe { free.unwrap()(c) };
}

#[test]
fn fmi2_bouncing_ball_model_exchange_rebounds_in_event_mode() {
    let lib = library("BouncingBall");
    let c = fmi2_instance::<BouncingBall>(&lib, fmi2::fmi2Type_fmi2ModelExchange);
    fmi2_start(&lib, c);
    let set: fmi2::fmi2SetContinuousStatesTYPE = function(&lib, "fmi2SetContinuousStates");
    let der: fmi2::fmi2GetDerivativesTYPE = function(&lib, "fmi2GetDerivatives");
    let indicators: fmi2::fmi2GetEventIndicatorsTYPE = function(&lib, "fmi2GetEventIndicators");
    let event: fmi2::fmi2EnterEventModeTYPE = function(&lib, "fmi2EnterEventMode");
    let update: fmi2::fmi2NewDiscreteStatesTYPE = function(&lib, "fmi2NewDiscreteStates");
    let get: fmi2::fmi2GetContinuousStatesTYPE = function(&lib, "fmi2GetContinuousStates");
    let ctm: fmi2::fmi2EnterContinuousTimeModeTYPE = function(&lib, "fmi2EnterContinuousTimeMode");
    let (mut dx, mut z, mut x) = ([0.0; 2], [0.0], [0.0; 2]);
    let mut info = fmi2::fmi2EventInfo::default();
    // SAFETY: c is the library's own instance; the arrays have the lengths passed.
    unsafe {
        assert_eq!(ctm.unwrap()(c), fmi2::fmi2Status_fmi2OK);
        assert_eq!(der.unwrap()(c, dx.as_mut_ptr(), 2), fmi2::fmi2Status_fmi2OK);
        assert_eq!(dx, [0.0, -G], "h' = v = 0, v' = g at the start");
        assert_eq!(
            set.unwrap()(c, [-1e-3, -4.0].as_ptr(), 2),
            fmi2::fmi2Status_fmi2OK
        );
        assert_eq!(
            indicators.unwrap()(c, z.as_mut_ptr(), 1),
            fmi2::fmi2Status_fmi2OK
        );
        assert_eq!(z, [-1e-3], "below the floor, falling");
        assert_eq!(event.unwrap()(c), fmi2::fmi2Status_fmi2OK);
        assert_eq!(update.unwrap()(c, &mut info), fmi2::fmi2Status_fmi2OK);
        assert_eq!(info.valuesOfContinuousStatesChanged, 1);
        assert_eq!(get.unwrap()(c, x.as_mut_ptr(), 2), fmi2::fmi2Status_fmi2OK);
    }
    assert_eq!(x, [f64::MIN_POSITIVE, 0.7 * 4.0], "v = -e v on the floor");
    let free: fmi2::fmi2FreeInstanceTYPE = function(&lib, "fmi2FreeInstance");
    // SAFETY: the library's own instance, freed once.
    unsafe { free.unwrap()(c) };
}

#[test]
fn fmi3_bouncing_ball_returns_early_at_the_exact_impact_and_rebounds_in_event_mode() {
    let lib = library("fmi3_BouncingBall");
    let token = CString::new(info_of::<BouncingBall>().guid).unwrap();
    let name = CString::new("ball").unwrap();
    let instantiate: fmi3::fmi3InstantiateCoSimulationTYPE =
        function(&lib, "fmi3InstantiateCoSimulation");
    let enter: fmi3::fmi3EnterInitializationModeTYPE =
        function(&lib, "fmi3EnterInitializationMode");
    let exit: fmi3::fmi3ExitInitializationModeTYPE = function(&lib, "fmi3ExitInitializationMode");
    let step: fmi3::fmi3DoStepTYPE = function(&lib, "fmi3DoStep");
    let event: fmi3::fmi3EnterEventModeTYPE = function(&lib, "fmi3EnterEventMode");
    let update: fmi3::fmi3UpdateDiscreteStatesTYPE = function(&lib, "fmi3UpdateDiscreteStates");
    let step_mode: fmi3::fmi3EnterStepModeTYPE = function(&lib, "fmi3EnterStepMode");
    let get: fmi3::fmi3GetFloat64TYPE = function(&lib, "fmi3GetFloat64");
    let t_1 = (2.0 / G).sqrt();
    // SAFETY: valid strings; the instance is the library's own; every out-pointer is valid.
    unsafe {
        let c = instantiate.unwrap()(
            name.as_ptr(),
            token.as_ptr(),
            null(),
            false,
            false,
            true,
            true,
            null(),
            0,
            null_mut(),
            None,
            None,
        );
        assert!(!c.is_null());
        assert_eq!(
            enter.unwrap()(c, false, 0.0, 0.0, false, 0.0),
            fmi3::fmi3Status_fmi3OK
        );
        assert_eq!(exit.unwrap()(c), fmi3::fmi3Status_fmi3OK);
        // With Event Mode used, initialization ends in Event Mode.
        let mut flags = [false; 5];
        let mut next = 0.0;
        let [a, b, d, e, f] = &mut flags;
        assert_eq!(
            update.unwrap()(c, a, b, d, e, f, &mut next),
            fmi3::fmi3Status_fmi3OK
        );
        assert_eq!(step_mode.unwrap()(c), fmi3::fmi3Status_fmi3OK);
        let (mut needed, mut terminate, mut early, mut last) = (false, false, false, 0.0);
        let ok = step.unwrap()(
            c,
            0.0,
            1.0,
            true,
            &mut needed,
            &mut terminate,
            &mut early,
            &mut last,
        );
        assert_eq!(ok, fmi3::fmi3Status_fmi3OK);
        assert!(needed && early && !terminate);
        assert!(
            (last - t_1).abs() < 1e-12,
            "impact at {last}, closed form {t_1}"
        );
        assert_eq!(event.unwrap()(c), fmi3::fmi3Status_fmi3OK);
        let [a, b, d, e, f] = &mut flags;
        assert_eq!(
            update.unwrap()(c, a, b, d, e, f, &mut next),
            fmi3::fmi3Status_fmi3OK
        );
        assert_eq!(step_mode.unwrap()(c), fmi3::fmi3Status_fmi3OK);
        let (vrs, mut hv) = ([1u32, 3], [f64::NAN; 2]);
        assert_eq!(
            get.unwrap()(c, vrs.as_ptr(), 2, hv.as_mut_ptr(), 2),
            fmi3::fmi3Status_fmi3OK
        );
        let v_1 = (2.0 * G).sqrt();
        assert_eq!(hv[0], 0.0);
        assert!((hv[1] - 0.7 * v_1).abs() < 1e-13, "rebound {} m/s", hv[1]);
        let free: fmi3::fmi3FreeInstanceTYPE = function(&lib, "fmi3FreeInstance");
        free.unwrap()(c);
    }
}

/// A master that adds up its time (t += h), a step of any length, a state that continues bit
/// for bit: what ordinary importers do to BouncingBall in FMI 2.0 Co-Simulation.
#[test]
fn fmi2_bouncing_ball_under_an_ordinary_master() {
    let lib = library("BouncingBall");
    let step: fmi2::fmi2DoStepTYPE = function(&lib, "fmi2DoStep");
    let set: fmi2::fmi2SetRealTYPE = function(&lib, "fmi2SetReal");
    let free: fmi2::fmi2FreeInstanceTYPE = function(&lib, "fmi2FreeInstance");
    let get_state: fmi2::fmi2GetFMUstateTYPE = function(&lib, "fmi2GetFMUstate");
    let set_state: fmi2::fmi2SetFMUstateTYPE = function(&lib, "fmi2SetFMUstate");
    let free_state: fmi2::fmi2FreeFMUstateTYPE = function(&lib, "fmi2FreeFMUstate");
    let size: fmi2::fmi2SerializedFMUstateSizeTYPE = function(&lib, "fmi2SerializedFMUstateSize");
    let serialize: fmi2::fmi2SerializeFMUstateTYPE = function(&lib, "fmi2SerializeFMUstate");
    let deserialize: fmi2::fmi2DeSerializeFMUstateTYPE = function(&lib, "fmi2DeSerializeFMUstate");
    let ok = fmi2::fmi2Status_fmi2OK;
    let (t_1, v_1) = ((2.0 / G).sqrt(), (2.0 * G).sqrt());
    // SAFETY: the instances are the library's own; every pointer is valid for its call.
    unsafe {
        // An added-up clock: 0.01 s a hundred times, through the first impact.
        let c = fmi2_instance::<BouncingBall>(&lib, fmi2::fmi2Type_fmi2CoSimulation);
        fmi2_start(&lib, c);
        let mut t = 0.0;
        for _ in 0..100 {
            assert_eq!(step.unwrap()(c, t, 0.01, 1), ok);
            t += 0.01;
            let h = fmi2_real(&lib, c, 1);
            let s = t - t_1;
            let exact = if s < 0.0 {
                1.0 - G * t * t / 2.0
            } else {
                0.7 * v_1 * s - G * s * s / 2.0
            };
            assert!((h - exact).abs() < 1e-12, "h({t}) = {h}, exact {exact}");
        }
        // A state, serialised and read back, continues bit for bit.
        let mut state = null_mut();
        assert_eq!(get_state.unwrap()(c, &mut state), ok);
        let mut n = 0;
        assert_eq!(size.unwrap()(c, state, &mut n), ok);
        let mut blob = vec![0; n];
        assert_eq!(serialize.unwrap()(c, state, blob.as_mut_ptr(), n), ok);
        assert_eq!(step.unwrap()(c, t, 0.9, 1), ok);
        let later = fmi2_real(&lib, c, 1);
        let mut restored = null_mut();
        assert_eq!(deserialize.unwrap()(c, blob.as_ptr(), n, &mut restored), ok);
        assert_eq!(set_state.unwrap()(c, restored), ok);
        assert_eq!(step.unwrap()(c, t, 0.9, 1), ok);
        assert_eq!(fmi2_real(&lib, c, 1).to_bits(), later.to_bits());
        assert_eq!(free_state.unwrap()(c, &mut state), ok);
        assert_eq!(free_state.unwrap()(c, &mut restored), ok);
        // Any step length: after 1e300 s the ball rests on the floor.
        assert_eq!(step.unwrap()(c, t + 0.9, 1e300, 1), ok);
        assert_eq!((fmi2_real(&lib, c, 1), fmi2_real(&lib, c, 3)), (0.0, 0.0));
        free.unwrap()(c);
        // e = 1 never rests: a step of more than 100,000 impacts is discarded, not looped.
        let c = fmi2_instance::<BouncingBall>(&lib, fmi2::fmi2Type_fmi2CoSimulation);
        assert_eq!(set.unwrap()(c, &6, 1, &1.0), ok);
        fmi2_start(&lib, c);
        assert_eq!(step.unwrap()(c, 0.0, 1e9, 1), fmi2::fmi2Status_fmi2Discard);
        assert_eq!(
            fmi2_real(&lib, c, 1),
            1.0,
            "a discarded step changes nothing"
        );
        free.unwrap()(c);
    }
}
