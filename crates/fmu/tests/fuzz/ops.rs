//! The calls a sequence is made of, and their random arguments.

use super::*;

/// The states of the standard's tables that a sequence can reach.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) enum St {
    None,
    Instantiated,
    Init,
    /// Co-Simulation.
    StepComplete,
    /// Model Exchange.
    EventMode,
    /// Model Exchange.
    ContinuousTime,
    Terminated,
    Error,
}

/// Which FMU state a state call is given.
#[derive(Clone, Copy, Debug)]
pub(super) enum Which {
    /// One of the instance's own live states (the k-th, modulo how many there are).
    Own(usize),
    /// One the instance made and freed.
    Freed,
    /// A live state of another instance of the same model and interface.
    Sibling,
    /// A live state of an instance of the same model and the other interface.
    OtherInterface,
    /// A live state of another model's library.
    OtherLibrary,
    Null,
}

/// Which bytes fmi2DeSerializeFMUstate is given.
#[derive(Clone, Copy, Debug)]
pub(super) enum Bytes {
    /// A blob this instance serialised (the k-th, modulo how many there are).
    Own(usize),
    Sibling,
    OtherInterface,
    OtherLibrary,
    Corrupt,
}

#[derive(Clone, Debug)]
pub(super) enum Op {
    Instantiate {
        good_guid: bool,
        good_name: bool,
    },
    Setup {
        start: f64,
        stop: Option<f64>,
    },
    Enter,
    Exit,
    Terminate,
    Reset,
    SetReal {
        vrs: Vec<u32>,
        values: Vec<f64>,
        null: bool,
    },
    SetInteger {
        vrs: Vec<u32>,
        values: Vec<i32>,
    },
    GetReal {
        vrs: Vec<u32>,
        null: bool,
    },
    DoStep {
        t_offset: f64,
        h: f64,
    },
    DebugLogging {
        on: bool,
        categories: Vec<&'static str>,
    },
    LastSuccessfulTime,
    // Model Exchange
    EnterEventMode,
    NewDiscreteStates,
    EnterContinuousTime,
    CompletedIntegratorStep,
    SetTime {
        t_offset: f64,
    },
    SetStates {
        value: f64,
    },
    GetDerivatives,
    // FMU states
    GetState {
        reuse: bool,
    },
    SetState(Which),
    FreeState(Which),
    Serialize(Which),
    Deserialize {
        bytes: Bytes,
        garbage_out: bool,
    },
    Free,
}

pub(super) fn value() -> impl Strategy<Value = f64> {
    prop_oneof![
        Just(0.0),
        Just(-1.0),
        Just(12.0),
        Just(0.3),
        Just(5e8),
        Just(1e-300),
        Just(1e300),
        Just(f64::NAN),
        Just(f64::INFINITY),
        Just(f64::NEG_INFINITY),
        -1e3..1e3f64,
    ]
}

pub(super) fn step_size() -> impl Strategy<Value = f64> {
    prop_oneof![
        Just(1e-3),
        Just(0.0),
        Just(-1e-3),
        Just(1e-12),
        Just(1e3),
        Just(1e305),
        Just(f64::MAX),
        Just(f64::NAN),
        Just(f64::INFINITY),
        1e-6..1e-1f64,
    ]
}

pub(super) fn which() -> impl Strategy<Value = Which> {
    prop_oneof![
        4 => (0usize..4).prop_map(Which::Own),
        1 => Just(Which::Freed),
        1 => Just(Which::Sibling),
        1 => Just(Which::OtherInterface),
        1 => Just(Which::OtherLibrary),
        1 => Just(Which::Null),
    ]
}

pub(super) fn bytes() -> impl Strategy<Value = Bytes> {
    prop_oneof![
        4 => (0usize..4).prop_map(Bytes::Own),
        1 => Just(Bytes::Sibling),
        1 => Just(Bytes::OtherInterface),
        1 => Just(Bytes::OtherLibrary),
        1 => Just(Bytes::Corrupt),
    ]
}

pub(super) fn op() -> impl Strategy<Value = Op> {
    let vrs = prop::collection::vec(0u32..34, 0..4);
    prop_oneof![
        1 => (any::<bool>(), any::<bool>()).prop_map(|(g, n)| Op::Instantiate { good_guid: g, good_name: n }),
        2 => (prop_oneof![Just(0.0), Just(f64::NAN), -1.0..1.0f64],
              prop_oneof![Just(None), Just(Some(0.05)), Just(Some(5.0)), Just(Some(-3.0))])
            .prop_map(|(start, stop)| Op::Setup { start, stop }),
        2 => Just(Op::Enter),
        2 => Just(Op::Exit),
        1 => Just(Op::Terminate),
        1 => Just(Op::Reset),
        4 => (vrs.clone(), prop::collection::vec(value(), 4), any::<bool>())
            .prop_map(|(vrs, values, null)| Op::SetReal { null: null && values[0] > 100.0, vrs, values }),
        2 => (vrs.clone(), prop::collection::vec(-2i32..20, 4)).prop_map(|(vrs, values)| Op::SetInteger { vrs, values }),
        3 => (vrs, any::<bool>()).prop_map(|(vrs, null)| Op::GetReal { vrs, null }),
        5 => (prop_oneof![Just(0.0), Just(0.0), Just(1e-3), Just(f64::NAN), Just(1e-15)], step_size())
            .prop_map(|(t_offset, h)| Op::DoStep { t_offset, h }),
        1 => (any::<bool>(), prop::sample::subsequence(vec!["logAll", "logStatusError", "bogus%s"], 0..3))
            .prop_map(|(on, categories)| Op::DebugLogging { on, categories }),
        1 => Just(Op::LastSuccessfulTime),
        1 => Just(Op::EnterEventMode),
        1 => Just(Op::NewDiscreteStates),
        2 => Just(Op::EnterContinuousTime),
        1 => Just(Op::CompletedIntegratorStep),
        2 => prop_oneof![Just(0.0), Just(1e-3), Just(10.0), Just(f64::NAN)].prop_map(|t_offset| Op::SetTime { t_offset }),
        2 => value().prop_map(|value| Op::SetStates { value }),
        2 => Just(Op::GetDerivatives),
        3 => any::<bool>().prop_map(|reuse| Op::GetState { reuse }),
        3 => which().prop_map(Op::SetState),
        2 => which().prop_map(Op::FreeState),
        2 => which().prop_map(Op::Serialize),
        2 => (bytes(), any::<bool>()).prop_map(|(bytes, garbage_out)| Op::Deserialize { bytes, garbage_out }),
        1 => Just(Op::Free),
    ]
}
