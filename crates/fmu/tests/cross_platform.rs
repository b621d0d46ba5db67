//! The same call sequences on every platform's libraries give the same bits. The trace (every
//! output as its 64 bits, the serialised states as bytes) is made by this one test on each
//! platform: the Windows build of it, run under Wine on the win64 DLLs, writes it to the file
//! `EWB_TRACE_WRITE` names; the Linux build compares its own trace, on the linux64 libraries,
//! with the file `EWB_TRACE_COMPARE` names, line by line (scripts/test.sh runs both). With
//! neither set it checks that two traces of one process agree. The seven brakes and the
//! QuarterVehicle.

use ewb::ModelId;
use ewb::fmi::sys::*;
use ewb_test_support::fmi2::*;

/// Every Real output of the brake table, the states included.
const OUTPUTS: [&str; 9] = [
    "F_c", "T_b", "X_w", "V_w", "theta_m", "omega_m", "I_m", "V_drive", "mu",
];

fn bits(values: &[f64]) -> String {
    values
        .iter()
        .map(|x| format!("{:016x}", x.to_bits()))
        .collect::<Vec<_>>()
        .join(" ")
}

/// One case: `steps` steps of 1 ms from time `t0`, the input of step k from `input`, every
/// output after each as a line.
fn steps(
    fmu: &Fmu,
    c: fmi2Component,
    case: &str,
    t0: f64,
    n: usize,
    input: impl Fn(usize) -> (&'static str, f64),
    lines: &mut Vec<String>,
) {
    let outputs = vrs(&OUTPUTS);
    for k in 0..n {
        let (name, value) = input(k);
        assert_eq!(fmu.set(c, &[vr(name)], &[value]), OK);
        assert_eq!(
            fmu.step(c, t0 + k as f64 * 1e-3, 1e-3),
            OK,
            "{case} step {k}"
        );
        lines.push(format!(
            "{} {case} {k}: {}",
            fmu.id,
            bits(&fmu.get(c, &outputs).1)
        ));
    }
}

/// The trace of one brake model: a 12 V step; apply, retract until the pads lift, re-contact;
/// force-request apply and release; a serialised state continued in a fresh instance; Model
/// Exchange derivatives and event indicators at states in both modes.
fn brake_trace(id: ModelId, lines: &mut Vec<String>) {
    let fmu = Fmu::load(id);
    let c = fmu.instantiate(&format!("trace-{id}"));
    fmu.initialize(c);
    steps(&fmu, c, "12V", 0.0, 200, |_| ("V_m", 12.0), lines);
    fmu.free(c);

    let c = fmu.instantiate(&format!("trace-lift-{id}"));
    fmu.initialize(c);
    let voltage = |k| ("V_m", if (100..400).contains(&k) { -12.0 } else { 12.0 });
    steps(&fmu, c, "lift", 0.0, 600, voltage, lines);
    fmu.free(c);

    let c = fmu.instantiate(&format!("trace-force-{id}"));
    assert_eq!(fmu.set_int(c, &[vr("control")], &[2]), OK);
    fmu.initialize(c);
    let request = |k| ("F_req", if k < 250 { 4000.0 } else { 0.0 });
    steps(&fmu, c, "force", 0.0, 500, request, lines);
    let state = fmu.new_state(c);
    let blob = fmu.serialize(c, state).unwrap();
    lines.push(format!(
        "{id} blob: {}",
        blob.iter().map(|b| format!("{b:02x}")).collect::<String>()
    ));
    let fresh = fmu.instantiate(&format!("trace-fresh-{id}"));
    assert_eq!(fmu.set_int(fresh, &[vr("control")], &[2]), OK);
    fmu.initialize(fresh);
    let mut restored = std::ptr::null_mut();
    assert_eq!(fmu.deserialize(fresh, &blob, &mut restored), OK);
    assert_eq!(fmu.set_state(fresh, restored), OK);
    steps(&fmu, fresh, "continued", 0.5, 200, request, lines);
    fmu.free(fresh);
    fmu.free(c);

    let me = fmu.instantiate_me(&format!("trace-me-{id}"));
    fmu.initialize(me);
    let new_discrete: NewDiscrete = fmu.sym("fmi2NewDiscreteStates");
    let indicators: EventIndicators = fmu.sym("fmi2GetEventIndicators");
    let mut info = fmi2EventInfo::default();
    // SAFETY: a valid event info.
    assert_eq!(unsafe { new_discrete(me, &mut info) }, OK);
    assert_eq!(fmu.one("fmi2EnterContinuousTimeMode", me), OK);
    assert_eq!(fmu.set(me, &[vr("V_m")], &[7.0]), OK);
    for k in 0..20 {
        let s = 1e-3 * (f64::from(k) - 10.0);
        let x: Vec<f64> = (0..id.order())
            .map(|j| s * (j as f64 + 1.0) / 3.0)
            .collect();
        assert_eq!(fmu.set_states(me, &x), OK);
        let (status, dx) = fmu.derivatives(me);
        assert_eq!(status, OK);
        let mut z = [f64::NAN];
        // SAFETY: an array of one indicator.
        assert_eq!(unsafe { indicators(me, z.as_mut_ptr(), 1) }, OK);
        lines.push(format!("{id} me {k}: {} {}", bits(&dx), bits(&z)));
    }
    fmu.free(me);
}

/// The QuarterVehicle braking from 100 km/h to its stop under a held torque (RK4 sub-steps,
/// the Burckhardt tyre's exp, the stop located within a sub-step).
fn vehicle_trace(lines: &mut Vec<String>) {
    use ewb::fmi::model::Model;
    use ewb::vehicle_fmu::VehicleFmu;
    let info = VehicleFmu::info();
    let vr = |name: &str| info.value_reference(name).unwrap().0;
    let outputs: Vec<u32> = [
        "v",
        "omega_wheel",
        "slip",
        "distance",
        "F_x",
        "F_req",
        "t_stop",
    ]
    .iter()
    .map(|n| vr(n))
    .collect();
    let fmu = Fmu::load_from(ModelId::Benchmark, &library("QuarterVehicle"));
    let c = fmu.instantiate_with(
        Some("trace-vehicle"),
        fmi2Type_fmi2CoSimulation,
        &info.guid,
        Some(&callbacks()),
    );
    fmu.initialize(c);
    for k in 0..4000 {
        let torque = if k < 2000 { 1500.0 } else { 3000.0 };
        assert_eq!(fmu.set(c, &[vr("T_b")], &[torque]), OK);
        assert_eq!(fmu.step(c, f64::from(k) * 1e-3, 1e-3), OK);
        lines.push(format!(
            "QuarterVehicle {k}: {}",
            bits(&fmu.get(c, &outputs).1)
        ));
    }
    fmu.free(c);
}

fn trace() -> Vec<String> {
    let mut lines = Vec::new();
    for id in ModelId::ALL {
        brake_trace(id, &mut lines);
    }
    vehicle_trace(&mut lines);
    lines
}

#[test]
fn every_platform_gives_the_same_bits() {
    let ours = trace();
    if let Some(path) = std::env::var_os("EWB_TRACE_WRITE") {
        std::fs::write(&path, ours.join("\n") + "\n").unwrap();
        return;
    }
    let Some(path) = std::env::var_os("EWB_TRACE_COMPARE") else {
        assert_eq!(trace(), ours, "two traces of one process differ");
        return;
    };
    let theirs = std::fs::read_to_string(&path).unwrap_or_else(|e| {
        panic!(
            "the other platform's trace {} cannot be read ({e}): run the Windows tests first",
            std::path::Path::new(&path).display()
        )
    });
    let theirs: Vec<&str> = theirs.lines().collect();
    assert_eq!(
        theirs.len(),
        ours.len(),
        "the traces have different lengths"
    );
    for (a, b) in ours.iter().zip(&theirs) {
        assert_eq!(a, b, "the first line that differs between the platforms");
    }
    eprintln!("cross_platform: {} lines equal bit for bit", ours.len());
}
