//! Misuse: answered with fmi3Error and a message, nothing changed.

use ewb::ModelId;
use ewb_test_support::fmi3::{self, *};
use std::ffi::{CString, c_void};

#[test]
fn misuse_is_refused_with_a_message() {
    let fmu = Fmu3::load(ModelId::Rom1);
    // NULL and a wrong token.
    assert_eq!(fmu.one(std::ptr::null_mut(), "fmi3Terminate"), ERROR);
    let key = 1001;
    assert!(fmu.cs(key, false, Some("{not-this-one}")).is_null());
    assert!(
        messages(key)
            .iter()
            .any(|m| m.contains("instantiationToken") && m.contains("does not match"))
    );
    let key = 1002;
    let c = fmu.cs(key, false, None);
    assert!(!c.is_null());
    // Illegal in Instantiated: a step.
    assert_eq!(fmu.do_step(c, 0.0, 1e-3).status, ERROR);
    assert!(
        messages(key)
            .iter()
            .any(|m| m.contains("fmi3DoStep: illegal call in state Instantiated"))
    );
    assert_eq!(fmu.one(c, "fmi3Reset"), OK);
    // An enumeration read as Int32, a scalar count off, a type the FMU has none of.
    assert_eq!(fmu.enter_init(c, 0.0), OK);
    let contact = fmu.vr("contact");
    let mut i = 0;
    // SAFETY: arrays of one.
    let s = unsafe { fmu.sym::<GetI32>("fmi3GetInt32")(c, &contact, 1, &mut i, 1) };
    assert_eq!(s, ERROR);
    assert!(
        messages(key)
            .iter()
            .any(|m| m.contains("fmi3GetInt32") && m.contains("fmi3GetInt64"))
    );
    assert_eq!(fmu.one(c, "fmi3Reset"), OK);
    assert_eq!(fmu.enter_init(c, 0.0), OK);
    let mut e = 0i64;
    // SAFETY: arrays of one.
    let s = unsafe { fmu.sym::<GetI64>("fmi3GetInt64")(c, &contact, 1, &mut e, 1) };
    assert_eq!((s, e), (OK, 2), "the unilateral law is item 2");
    let too_big = i64::from(i32::MAX) + 1;
    // SAFETY: arrays of one.
    let s = unsafe { fmu.sym::<SetI64>("fmi3SetInt64")(c, &contact, 1, &too_big, 1) };
    assert_eq!(s, ERROR);
    assert!(
        messages(key)
            .iter()
            .any(|m| m.contains("beyond every enumeration item"))
    );
    assert_eq!(fmu.one(c, "fmi3Reset"), OK);
    assert_eq!(fmu.enter_init(c, 0.0), OK);
    let vr = fmu.vr("V_m");
    let mut two = [0.0; 2];
    // SAFETY: the output array holds two.
    let s = unsafe { fmu.sym::<GetF64>("fmi3GetFloat64")(c, &vr, 1, two.as_mut_ptr(), 2) };
    assert_eq!(s, ERROR);
    assert!(messages(key).iter().any(|m| m.contains("nValues = 2")));
    assert_eq!(fmu.one(c, "fmi3Reset"), OK);
    assert_eq!(fmu.enter_init(c, 0.0), OK);
    // SAFETY: no value references.
    let s = unsafe {
        fmu.sym::<GetF64>("fmi3GetFloat32")(c, std::ptr::null(), 0, std::ptr::null_mut(), 0)
    };
    assert_eq!(s, OK, "no Float32 asked for, none refused");
    // SAFETY: an array of one.
    let s = unsafe { fmu.sym::<GetF64>("fmi3GetFloat32")(c, &vr, 1, two.as_mut_ptr(), 1) };
    assert_eq!(s, ERROR);
    // Event Mode without eventModeUsed; Configuration Mode; NULL flags of fmi3DoStep.
    assert_eq!(fmu.one(c, "fmi3Reset"), OK);
    assert_eq!(fmu.enter_init(c, 0.0), OK);
    assert_eq!(fmu.one(c, "fmi3ExitInitializationMode"), OK);
    assert_eq!(fmu.one(c, "fmi3EnterEventMode"), ERROR);
    assert!(
        messages(key)
            .iter()
            .any(|m| m.contains("eventModeUsed = false"))
    );
    assert_eq!(fmu.one(c, "fmi3Reset"), OK);
    assert_eq!(fmu.one(c, "fmi3EnterConfigurationMode"), ERROR);
    assert!(
        messages(key)
            .iter()
            .any(|m| m.contains("no structural parameters"))
    );
    assert_eq!(fmu.one(c, "fmi3Reset"), OK);
    assert_eq!(fmu.enter_init(c, 0.0), OK);
    assert_eq!(fmu.one(c, "fmi3ExitInitializationMode"), OK);
    let mut flag = 0u8;
    let mut time = 0.0;
    // SAFETY: one output pointer is NULL on purpose.
    let s = unsafe {
        fmu.sym::<DoStep>("fmi3DoStep")(
            c,
            0.0,
            1e-3,
            false,
            fmi3::flag(&mut flag),
            std::ptr::null_mut(),
            fmi3::flag(&mut flag),
            &mut time,
        )
    };
    assert_eq!(s, ERROR);
    fmu.free(c);
    // Model Exchange of the vehicle: not offered.
    let vehicle = Fmu3::load_named("QuarterVehicle", ModelId::Rom1);
    let f: InstantiateMe = vehicle.sym("fmi3InstantiateModelExchange");
    let token = CString::new(
        ewb::vehicle_fmu::model_description3()
            .split("instantiationToken=\"")
            .nth(1)
            .unwrap()
            .split('"')
            .next()
            .unwrap(),
    )
    .unwrap();
    let key = 1003;
    // SAFETY: valid strings and logger.
    let c = unsafe {
        f(
            c"v".as_ptr(),
            token.as_ptr(),
            std::ptr::null(),
            false,
            false,
            key as *mut c_void,
            Some(fmi3::log_message),
        )
    };
    assert!(c.is_null());
    assert!(
        messages(key)
            .iter()
            .any(|m| m.contains("Co-Simulation only"))
    );
}
