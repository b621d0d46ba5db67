//! The state machine against an independent table of the standard (random call sequences),
//! on the brakes and on fmi-export's examples.

use ewb::ModelId;
use ewb::fmi::examples::{BouncingBall, Dahlquist};
use ewb::fmi::model::info_of;
use ewb_test_support::fmi3::{self, *};

/// The calls of the random sequences.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Op {
    EnterInit,
    ExitInit,
    EnterEvent,
    Update,
    EnterStep,
    EnterContinuous,
    Completed,
    SetTime,
    GetStates,
    SetInput,
    GetOutput,
    DoStep,
    Terminate,
    Reset,
}

const OPS: [Op; 14] = [
    Op::EnterInit,
    Op::ExitInit,
    Op::EnterEvent,
    Op::Update,
    Op::EnterStep,
    Op::EnterContinuous,
    Op::Completed,
    Op::SetTime,
    Op::GetStates,
    Op::SetInput,
    Op::GetOutput,
    Op::DoStep,
    Op::Terminate,
    Op::Reset,
];

/// The oracle's states: the standard's names, written here from the FMI 3.0 text
/// (sections 3.2 and 4.2), not from the layer.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Mode {
    Instantiated,
    Initialization,
    Event,
    ContinuousTime,
    Step,
    Terminated,
    Error,
}

/// The oracle: the state after `op` from `mode` (`Err` for a call the standard forbids there,
/// which the FMU answers with fmi3Error and enters Error).
fn oracle(mode: Mode, op: Op, me: bool, event_mode: bool) -> Result<Mode, ()> {
    use Mode::*;
    let ok = |next| Ok(next);
    match (op, mode) {
        (Op::Reset, _) => ok(Instantiated),
        (Op::EnterInit, Instantiated) => ok(Initialization),
        (Op::ExitInit, Initialization) => ok(if me || event_mode { Event } else { Step }),
        (Op::EnterEvent, ContinuousTime) if me => ok(Event),
        (Op::EnterEvent, Step) if !me && event_mode => ok(Event),
        (Op::Update, Event) => ok(Event),
        (Op::EnterStep, Event) if !me => ok(Step),
        (Op::EnterContinuous, Event) if me => ok(ContinuousTime),
        (Op::Completed, ContinuousTime) if me => ok(ContinuousTime),
        (Op::SetTime, Event | ContinuousTime) if me => ok(mode),
        (Op::GetStates, Initialization | Event | ContinuousTime | Terminated | Error) if me => {
            ok(mode)
        }
        (Op::SetInput, Instantiated | Initialization | Event | ContinuousTime | Step) => ok(mode),
        // FMI 3.0.2 lets an importer get values in Instantiated too.
        (
            Op::GetOutput,
            Instantiated | Initialization | Event | ContinuousTime | Step | Terminated | Error,
        ) => ok(mode),
        (Op::DoStep, Step) if !me => ok(Step),
        (Op::Terminate, Event | ContinuousTime | Step) => ok(Terminated),
        _ => Err(()),
    }
}

/// What the sequences run on: a library, and the names of a continuous input (if it has one)
/// and of an output.
struct Subject {
    fmu: Fmu3,
    input: Option<&'static str>,
    output: &'static str,
}

/// Runs one call; returns its status and, for a step, the time reached.
fn run(subject: &Subject, c: Instance, op: Op, time: &mut f64) -> Status {
    let fmu = &subject.fmu;
    match op {
        Op::EnterInit => fmu.enter_init(c, *time),
        Op::ExitInit => fmu.one(c, "fmi3ExitInitializationMode"),
        Op::EnterEvent => fmu.one(c, "fmi3EnterEventMode"),
        Op::Update => fmu.update(c).0,
        Op::EnterStep => fmu.one(c, "fmi3EnterStepMode"),
        Op::EnterContinuous => fmu.one(c, "fmi3EnterContinuousTimeMode"),
        Op::Completed => {
            let (mut e, mut t) = (7u8, 7u8);
            // SAFETY: two valid output pointers; the FMU only writes them.
            unsafe {
                fmu.sym::<Completed>("fmi3CompletedIntegratorStep")(
                    c,
                    true,
                    fmi3::flag(&mut e),
                    fmi3::flag(&mut t),
                )
            }
        }
        Op::SetTime => {
            // SAFETY: as for `one`.
            let s = unsafe { fmu.sym::<SetTime>("fmi3SetTime")(c, *time + 1e-4) };
            if s == OK {
                *time += 1e-4;
            }
            s
        }
        Op::GetStates => {
            let mut x = vec![0.0; fmu.states];
            // SAFETY: an array of the model's order.
            unsafe { fmu.sym::<Vector>("fmi3GetContinuousStates")(c, x.as_mut_ptr(), x.len()) }
        }
        Op::SetInput => fmu.set(c, subject.input.unwrap_or(subject.output), 6.0),
        Op::GetOutput => fmu.get(c, &[subject.output]).0,
        Op::DoStep => {
            let s = fmu.do_step(c, *time, 1e-3);
            if s.status == OK {
                *time = s.time;
            }
            s.status
        }
        Op::Terminate => fmu.one(c, "fmi3Terminate"),
        Op::Reset => {
            let s = fmu.one(c, "fmi3Reset");
            *time = 0.0;
            s
        }
    }
}

#[test]
fn random_call_sequences_follow_the_standards_state_machine() {
    // A small deterministic generator (xorshift), so that a failure repeats.
    let mut seed = 0x2545_f491_4f6c_dd1du64;
    let mut next = move || {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        seed
    };
    let brake = |id| Subject {
        fmu: Fmu3::load(id),
        input: Some("V_m"),
        output: "F_c",
    };
    // fmi-export's examples (no input), from the build beside this test.
    let example = |name, info, output| {
        Fmu3::load_example(name, &info).map(|fmu| Subject {
            fmu,
            input: None,
            output,
        })
    };
    let mut subjects = vec![
        ("EwbBenchmark", brake(ModelId::Benchmark), false, false),
        ("EwbRom3", brake(ModelId::Rom3), false, true),
        ("EwbRom5", brake(ModelId::Rom5), true, false),
    ];
    for (me, event_mode) in [(false, false), (true, false), (false, true)] {
        let dahlquist = example("Dahlquist", info_of::<Dahlquist>(), "x");
        let ball = example("BouncingBall", info_of::<BouncingBall>(), "h");
        for (name, subject) in [("Dahlquist", dahlquist), ("BouncingBall", ball)] {
            subjects.extend(subject.map(|s| (name, s, me, event_mode)));
        }
    }
    let mut checked = 0;
    for (id, subject, me, event_mode) in &subjects {
        let (fmu, me, event_mode) = (&subject.fmu, *me, *event_mode);
        for sequence in 0..40 {
            let key = 2000 + sequence;
            let c = if me {
                fmu.me(key)
            } else {
                fmu.cs(key, event_mode, None)
            };
            assert!(!c.is_null());
            let (mut mode, mut time) = (Mode::Instantiated, 0.0);
            for step in 0..60 {
                let op = match OPS[(next() % OPS.len() as u64) as usize] {
                    // An example has no input: its output is read instead.
                    Op::SetInput if subject.input.is_none() => Op::GetOutput,
                    op => op,
                };
                let expected = oracle(mode, op, me, event_mode);
                let status = run(subject, c, op, &mut time);
                let context = || {
                    format!(
                        "{id} me={me} events={event_mode} #{sequence}.{step}: {op:?} in {mode:?}"
                    )
                };
                match expected {
                    Ok(next_mode) => {
                        assert_eq!(status, OK, "{}: {:?}", context(), messages(key));
                        mode = next_mode;
                    }
                    Err(()) => {
                        assert_eq!(status, ERROR, "{}", context());
                        mode = Mode::Error;
                    }
                }
                checked += 1;
            }
            fmu.free(c);
        }
    }
    assert_eq!(checked, subjects.len() * 40 * 60);
}
