//! Issue 33: the instances of one design share its immutable data (the stepper at rest with
//! both modes' matrices, modal forms and ladders, the paper's matrices, the step matrices of
//! each step size) and the last one releases it; an instance of a shared design steps bit for
//! bit as a brake made alone. One test in its own process: the registries are the process's.

use ewb::ModelId;
use ewb::brake::Benchmark;
use ewb::brake::parameters::Parameters;
use ewb::brake_fmu::{BrakeFmu, designs_in_use, info};
use ewb::fmi::model::Model;
use ewb::fmi::values::{InputRates, Values};
use ewb::fmi::variables::{FmuInfo, Value};
use ewb::hybrid::{ContactLaw, HybridStepper};
use ewb::numerics::stepper::ladder::ladders_in_use;
use ewb::numerics::stepper::steps_in_use;

type Brake = BrakeFmu<Benchmark>;

/// The brake's values with V_m set.
fn with_voltage(info: &FmuInfo, values: &Values, v_m: f64) -> Values {
    let mut values = values.clone();
    let vr = info.value_reference("V_m").unwrap();
    assert!(values.set(vr, Value::Real(v_m)));
    values
}

/// The master's voltage after `v` for X_w = `x`: +-12 V, switching at +-0.02 mm.
fn bang_bang(x: f64, v: f64) -> f64 {
    if x > 2e-5 {
        -12.0
    } else if x < -2e-5 {
        12.0
    } else {
        v
    }
}

/// X_w's bits after each of `steps` steps of 1 ms of a bang-bang master (+-12 V at +-0.02 mm:
/// lift-off and re-contact).
fn run(info: &FmuInfo, values: &Values, brake: &mut Brake, steps: u32) -> Vec<u64> {
    let x_w = info.value_reference("X_w").unwrap();
    let rates = InputRates::hold(info);
    let (mut v, mut trace) = (12.0, Vec::new());
    for k in 0..steps {
        v = bang_bang(brake.output(x_w, &with_voltage(info, values, v)), v);
        let u = with_voltage(info, values, v);
        brake
            .do_step(&u, &rates, f64::from(k) * 1e-3, 1e-3)
            .unwrap();
        trace.push(brake.output(x_w, &u).to_bits());
    }
    trace
}

/// X_w's bits of the same master on a stepper made alone, as `BrakeFmu::new` would make it
/// without the registry.
fn run_alone(steps: u32) -> Vec<u64> {
    let mut s = HybridStepper::new(
        ModelId::Benchmark,
        &Parameters::default(),
        ContactLaw::Unilateral,
        12.0,
    )
    .unwrap();
    s.share_ladders();
    let (mut v, mut trace) = (12.0f64, Vec::new());
    for _ in 0..steps {
        v = bang_bang(s.output(1, v), v);
        s.step(v, 0.0, 1e-3).unwrap();
        trace.push(s.output(1, v).to_bits());
    }
    assert!(
        s.switches() >= 2,
        "the master lifts the pads off and back: {}",
        s.switches()
    );
    trace
}

#[test]
fn a_thousand_instances_share_one_design_and_the_last_releases_it() {
    let info = info(ModelId::Benchmark);
    let values = Values::start(&info);
    assert_eq!(
        (designs_in_use(), ladders_in_use(), steps_in_use()),
        (0, 0, 0)
    );

    let mut fleet: Vec<Brake> = (0..1000)
        .map(|_| Brake::new(&info, &values).unwrap())
        .collect();
    // One design, its two modes' ladders; no step size yet.
    assert_eq!(
        (designs_in_use(), ladders_in_use(), steps_in_use()),
        (1, 2, 0)
    );

    // The last instance, after the first has stepped 2000 steps, steps as the first did, and
    // as a brake made alone: the sharing changes no bit.
    let first = run(&info, &values, &mut fleet[0], 2000);
    // One step size, both modes' matrices of it.
    assert_eq!(steps_in_use(), 2);
    let last = run(&info, &values, fleet.last_mut().unwrap(), 2000);
    assert!(
        first == last,
        "the last instance steps other bits than the first"
    );
    assert!(
        first == run_alone(2000),
        "a shared design steps other bits than one made alone"
    );
    assert_eq!(
        steps_in_use(),
        2,
        "the last instance shares the first one's step matrices"
    );

    // A changed design (mu is tunable) takes a design of its own and lets it go when changed
    // back; the lifted mode does not depend on mu, so it shares that ladder.
    let mu = info.value_reference("mu").unwrap();
    let mut tuned = values.clone();
    assert!(tuned.set(mu, Value::Real(0.4)));
    let mut other = Brake::new(&info, &values).unwrap();
    other.retune(&info, &tuned).unwrap();
    assert_eq!((designs_in_use(), ladders_in_use()), (2, 3));
    other.retune(&info, &values).unwrap();
    assert_eq!((designs_in_use(), ladders_in_use()), (1, 2));

    drop(fleet);
    assert_eq!(
        designs_in_use(),
        1,
        "the tuned instance still holds its design"
    );
    drop(other);
    // Nothing left once no instance is.
    assert_eq!(
        (designs_in_use(), ladders_in_use(), steps_in_use()),
        (0, 0, 0)
    );
}
