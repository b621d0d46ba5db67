//! One FMU instance: the FMI 2.0 Co-Simulation state machine, the variable values and the
//! log, in safe Rust. The C functions in `export` only translate pointers to and from it.

use super::variables::{BaseType, Causality, FmuInfo, Kind, Variability};

/// What a model must provide to be served as an FMI 2.0 Co-Simulation slave. The model sees
/// plain values indexed by value reference, never FMI calls or pointers.
pub trait Slave: Sized + Clone {
    /// The FMU's fixed facts and table of variables.
    fn info() -> FmuInfo;
    /// Checks a complete set of values (parameters and inputs) as a whole. Returns warnings
    /// for a usable set, or an error that names the offending variable.
    fn check(values: &[f64]) -> Result<Vec<String>, String>;
    /// The model at the start time, for a set of values that passed `check`.
    fn new(values: &[f64]) -> Result<Self, String>;
    /// Advances the model over h with the inputs in `values`, each changing at the rate in
    /// `derivatives` (by value reference; 0 holds the input). On error nothing changes.
    fn do_step(&mut self, values: &[f64], derivatives: &[f64], h: f64) -> Result<(), String>;
    /// The output with value reference `vr` for the current state and the inputs in
    /// `values` (computed on request, so that a master pays only for what it reads).
    fn output(&self, vr: usize, values: &[f64]) -> f64;
    /// The time derivative of output `vr` for inputs changing at `derivatives`.
    fn output_derivative(&self, vr: usize, values: &[f64], derivatives: &[f64]) -> f64;
    /// The partial derivative of output `output` with respect to input `input` (its direct
    /// feed-through) at the current point.
    fn partial_derivative(&self, output: usize, input: usize, values: &[f64]) -> f64;
    /// Continues with changed tunable parameters (checked by `check`) from the current state.
    fn retune(&mut self, values: &[f64]) -> Result<(), String>;
    /// Model Exchange: the output or state derivative `vr` for the continuous states and
    /// inputs in `values`.
    fn continuous(&self, vr: usize, values: &[f64]) -> f64;
    /// Model Exchange: the partial derivative of an output or state derivative with respect
    /// to a continuous state or an input.
    fn continuous_partial(&self, unknown: usize, known: usize) -> f64;
    /// The model's exact state as numbers, for serialised FMU states.
    fn save(&self) -> Vec<f64>;
    /// The model for `values` in a state from `save`.
    fn restore(values: &[f64], saved: &[f64]) -> Result<Self, String>;
}

/// fmi2Status, as this layer returns it.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum Status {
    Ok = 0,
    Warning = 1,
    Discard = 2,
    Error = 3,
    Fatal = 4,
}

/// Which interface an instance serves (the fmuType of fmi2Instantiate).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Interface {
    ModelExchange,
    CoSimulation,
}

/// The states of the FMI 2.0 state machines (sections 3.2.3 and 4.2.4) after instantiation.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum State {
    Instantiated,
    InitializationMode,
    /// Model Exchange only.
    EventMode,
    /// Model Exchange only.
    ContinuousTimeMode,
    StepComplete,
    StepFailed,
    Terminated,
    Error,
    Fatal,
}

impl State {
    pub fn name(self) -> &'static str {
        match self {
            State::Instantiated => "Instantiated",
            State::InitializationMode => "InitializationMode",
            State::EventMode => "EventMode",
            State::ContinuousTimeMode => "ContinuousTimeMode",
            State::StepComplete => "StepComplete",
            State::StepFailed => "StepFailed",
            State::Terminated => "Terminated",
            State::Error => "Error",
            State::Fatal => "Fatal",
        }
    }
}

/// The FMI functions whose calls depend on the state.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Call {
    SetDebugLogging,
    FreeInstance,
    SetupExperiment,
    EnterInitializationMode,
    ExitInitializationMode,
    Terminate,
    Reset,
    GetValues(&'static str),
    SetValues(&'static str),
    FmuState(&'static str),
    GetDirectionalDerivative,
    SetRealInputDerivatives,
    GetRealOutputDerivatives,
    DoStep,
    CancelStep,
    GetStatus(&'static str),
    EnterEventMode,
    NewDiscreteStates,
    EnterContinuousTimeMode,
    CompletedIntegratorStep,
    SetTime,
    SetContinuousStates,
    GetEventIndicators,
    GetContinuousStates,
    GetDerivatives,
    GetNominalsOfContinuousStates,
}

impl Call {
    pub fn name(self) -> &'static str {
        match self {
            Call::SetDebugLogging => "fmi2SetDebugLogging",
            Call::FreeInstance => "fmi2FreeInstance",
            Call::SetupExperiment => "fmi2SetupExperiment",
            Call::EnterInitializationMode => "fmi2EnterInitializationMode",
            Call::ExitInitializationMode => "fmi2ExitInitializationMode",
            Call::Terminate => "fmi2Terminate",
            Call::Reset => "fmi2Reset",
            Call::GetValues(f) | Call::SetValues(f) | Call::FmuState(f) | Call::GetStatus(f) => f,
            Call::GetDirectionalDerivative => "fmi2GetDirectionalDerivative",
            Call::SetRealInputDerivatives => "fmi2SetRealInputDerivatives",
            Call::GetRealOutputDerivatives => "fmi2GetRealOutputDerivatives",
            Call::DoStep => "fmi2DoStep",
            Call::CancelStep => "fmi2CancelStep",
            Call::EnterEventMode => "fmi2EnterEventMode",
            Call::NewDiscreteStates => "fmi2NewDiscreteStates",
            Call::EnterContinuousTimeMode => "fmi2EnterContinuousTimeMode",
            Call::CompletedIntegratorStep => "fmi2CompletedIntegratorStep",
            Call::SetTime => "fmi2SetTime",
            Call::SetContinuousStates => "fmi2SetContinuousStates",
            Call::GetEventIndicators => "fmi2GetEventIndicators",
            Call::GetContinuousStates => "fmi2GetContinuousStates",
            Call::GetDerivatives => "fmi2GetDerivatives",
            Call::GetNominalsOfContinuousStates => "fmi2GetNominalsOfContinuousStates",
        }
    }

    /// The interface a function belongs to; `None` for the functions common to both.
    pub fn interface(self) -> Option<Interface> {
        match self {
            Call::SetRealInputDerivatives
            | Call::GetRealOutputDerivatives
            | Call::DoStep
            | Call::CancelStep
            | Call::GetStatus(_) => Some(Interface::CoSimulation),
            Call::EnterEventMode
            | Call::NewDiscreteStates
            | Call::EnterContinuousTimeMode
            | Call::CompletedIntegratorStep
            | Call::SetTime
            | Call::SetContinuousStates
            | Call::GetEventIndicators
            | Call::GetContinuousStates
            | Call::GetDerivatives
            | Call::GetNominalsOfContinuousStates => Some(Interface::ModelExchange),
            _ => None,
        }
    }

    /// Whether the standard allows the call in `state` of an instance of `interface` (the
    /// tables of sections 3.2.3 and 4.2.4, as the Reference FMUs encode them; a function of
    /// the other interface is never allowed).
    pub fn allowed_in(self, state: State, interface: Interface) -> bool {
        use State::*;
        if self.interface().is_some_and(|i| i != interface) {
            return false;
        }
        let any_but_fatal = state != Fatal;
        match self {
            Call::FreeInstance => true,
            Call::SetDebugLogging | Call::Reset | Call::FmuState(_) => any_but_fatal,
            Call::SetupExperiment | Call::EnterInitializationMode => state == Instantiated,
            Call::ExitInitializationMode => state == InitializationMode,
            Call::Terminate => matches!(
                state,
                EventMode | ContinuousTimeMode | StepComplete | StepFailed
            ),
            Call::GetValues(_) | Call::GetDirectionalDerivative => matches!(
                state,
                InitializationMode
                    | EventMode
                    | ContinuousTimeMode
                    | StepComplete
                    | StepFailed
                    | Terminated
                    | Error
            ),
            Call::SetValues(_) => matches!(
                state,
                Instantiated | InitializationMode | EventMode | ContinuousTimeMode | StepComplete
            ),
            Call::SetRealInputDerivatives => {
                matches!(state, Instantiated | InitializationMode | StepComplete)
            }
            Call::GetRealOutputDerivatives => {
                matches!(state, StepComplete | StepFailed | Terminated | Error)
            }
            Call::DoStep => state == StepComplete,
            Call::CancelStep => false,
            Call::GetStatus(_) => matches!(state, StepComplete | StepFailed | Terminated),
            Call::EnterEventMode | Call::SetTime => matches!(state, EventMode | ContinuousTimeMode),
            Call::NewDiscreteStates | Call::EnterContinuousTimeMode => state == EventMode,
            Call::CompletedIntegratorStep | Call::SetContinuousStates => {
                state == ContinuousTimeMode
            }
            Call::GetEventIndicators | Call::GetContinuousStates => {
                matches!(
                    state,
                    InitializationMode | EventMode | ContinuousTimeMode | Terminated | Error
                )
            }
            Call::GetDerivatives => {
                matches!(state, EventMode | ContinuousTimeMode | Terminated | Error)
            }
            Call::GetNominalsOfContinuousStates => {
                matches!(
                    state,
                    Instantiated | EventMode | ContinuousTimeMode | Terminated | Error
                )
            }
        }
    }
}

/// A message for the importer's logger.
#[derive(Clone, Debug, PartialEq)]
pub struct LogRecord {
    pub status: Status,
    pub category: &'static str,
    pub message: String,
}

/// An FMU state (fmi2FMUstate): a copy of everything an instance is.
#[derive(Clone)]
pub struct Snapshot<S> {
    guid: String,
    interface: Interface,
    state: State,
    time: f64,
    stop_time: Option<StopTime>,
    values: Vec<f64>,
    derivatives: Vec<f64>,
    slave: Option<S>,
}

/// The stopTime of fmi2SetupExperiment, with the startTime it was set with.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StopTime {
    pub stop: f64,
    pub start: f64,
}

/// How far past stopTime a Model Exchange importer may evaluate, as a share of the
/// experiment: an integrator may step beyond its last output point and interpolate back
/// (CVODE in CV_NORMAL mode, as fmpy calls it, with steps of at most 1/50 of the experiment).
pub const ME_STOP_MARGIN: f64 = 0.05;

impl StopTime {
    /// The latest time an instance of `interface` may reach: stopTime with rounding in
    /// Co-Simulation, plus the integrator's margin in Model Exchange.
    pub fn limit(self, interface: Interface, h: f64) -> f64 {
        let rounding = self.stop + time_tolerance(self.stop, h);
        match interface {
            Interface::CoSimulation => rounding,
            Interface::ModelExchange => rounding + ME_STOP_MARGIN * (self.stop - self.start),
        }
    }
}

/// The serialised form: magic, format version, model identifier, GUID, the interface, the
/// state, and an FNV-1a checksum of all that precedes it.
const STATE_MAGIC: &[u8; 8] = b"EWBFMUS\0";
/// Format 2 added the interface and the stop time.
const STATE_VERSION: u32 = 2;

impl State {
    /// The state's code in the serialised form.
    fn code(self) -> u8 {
        match self {
            State::Instantiated => 0,
            State::InitializationMode => 1,
            State::StepComplete => 2,
            State::StepFailed => 3,
            State::Terminated => 4,
            State::Error => 5,
            State::Fatal => 6,
            State::EventMode => 7,
            State::ContinuousTimeMode => 8,
        }
    }

    fn from_code(code: u8) -> Option<State> {
        [
            State::Instantiated,
            State::InitializationMode,
            State::StepComplete,
            State::StepFailed,
            State::Terminated,
            State::Error,
            State::Fatal,
            State::EventMode,
            State::ContinuousTimeMode,
        ]
        .into_iter()
        .find(|s| s.code() == code)
    }

    /// Whether an instance of `interface` can be in this state with an FMU state taken
    /// (fmi2GetFMUstate is refused in Fatal), and whether it then has a model.
    fn reachable(self, interface: Interface) -> Option<ModelPresence> {
        use ModelPresence::*;
        match (self, interface) {
            (State::Instantiated | State::InitializationMode | State::Error, _) => Some(Either),
            (State::Terminated, _) => Some(Built),
            (State::StepComplete | State::StepFailed, Interface::CoSimulation) => Some(Built),
            (State::EventMode | State::ContinuousTimeMode, Interface::ModelExchange) => Some(Built),
            _ => None,
        }
    }
}

/// Whether an instance in a state must have built its model.
#[derive(Clone, Copy, PartialEq)]
enum ModelPresence {
    Built,
    Either,
}

impl Interface {
    pub fn name(self) -> &'static str {
        match self {
            Interface::ModelExchange => "Model Exchange",
            Interface::CoSimulation => "Co-Simulation",
        }
    }
}

fn fnv64(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf29ce484222325, |h, &b| {
        (h ^ u64::from(b)).wrapping_mul(0x100000001b3)
    })
}

impl<S: Slave> Snapshot<S> {
    pub fn serialize(&self, model_identifier: &str) -> Vec<u8> {
        let mut out = Vec::new();
        let text = |out: &mut Vec<u8>, s: &str| {
            out.extend((s.len() as u32).to_le_bytes());
            out.extend(s.as_bytes());
        };
        let numbers = |out: &mut Vec<u8>, v: &[f64]| {
            out.extend((v.len() as u32).to_le_bytes());
            v.iter().for_each(|x| out.extend(x.to_le_bytes()));
        };
        out.extend(STATE_MAGIC);
        out.extend(STATE_VERSION.to_le_bytes());
        text(&mut out, model_identifier);
        text(&mut out, &self.guid);
        out.push(match self.interface {
            Interface::ModelExchange => 0,
            Interface::CoSimulation => 1,
        });
        out.push(self.state.code());
        out.extend(self.time.to_le_bytes());
        match self.stop_time {
            None => out.push(0),
            Some(StopTime { stop, start }) => {
                out.push(1);
                out.extend(stop.to_le_bytes());
                out.extend(start.to_le_bytes());
            }
        }
        numbers(&mut out, &self.values);
        numbers(&mut out, &self.derivatives);
        match &self.slave {
            None => out.push(0),
            Some(s) => {
                out.push(1);
                numbers(&mut out, &s.save());
            }
        }
        let sum = fnv64(&out);
        out.extend(sum.to_le_bytes());
        out
    }

    /// Reads a serialised state for an instance of `interface` of the FMU described by
    /// `info`. Everything in it must pass the checks that fmi2Set* and the state machine
    /// apply; any flaw is an error that says what is wrong.
    pub fn deserialize(
        bytes: &[u8],
        info: &FmuInfo,
        interface: Interface,
    ) -> Result<Snapshot<S>, String> {
        if bytes.len() < STATE_MAGIC.len() + 12 {
            return Err(format!(
                "{} bytes are too few for an FMU state",
                bytes.len()
            ));
        }
        let (body, sum) = bytes.split_at(bytes.len() - 8);
        if fnv64(body).to_le_bytes() != sum {
            return Err(
                "the FMU state's checksum does not match: it is corrupt or truncated".into(),
            );
        }
        let mut r = Reader { bytes: body, at: 0 };
        if r.take(8)? != STATE_MAGIC {
            return Err("the bytes are not an FMU state of this library".into());
        }
        let version = r.u32()?;
        if version != STATE_VERSION {
            return Err(format!(
                "FMU state format {version} is not the supported {STATE_VERSION}"
            ));
        }
        let (identifier, guid) = (r.text()?, r.text()?);
        if identifier != info.model_identifier || guid != info.guid {
            return Err(format!(
                "the FMU state is of {identifier} {guid}, not of {} {}",
                info.model_identifier, info.guid
            ));
        }
        let saved_interface = match r.byte()? {
            0 => Interface::ModelExchange,
            1 => Interface::CoSimulation,
            other => {
                return Err(format!(
                    "the FMU state's interface code {other} is neither 0 (Model Exchange) nor 1 (Co-Simulation)"
                ));
            }
        };
        if saved_interface != interface {
            return Err(format!(
                "the FMU state is of a {} instance; this instance is {}",
                saved_interface.name(),
                interface.name()
            ));
        }
        let code = r.byte()?;
        let state = State::from_code(code)
            .ok_or_else(|| format!("the FMU state's state code {code} names no FMI state"))?;
        let presence = state.reachable(interface).ok_or_else(|| {
            format!(
                "the FMU state is in state {}, which a {} instance with an FMU state cannot be in",
                state.name(),
                interface.name()
            )
        })?;
        let time = r.f64()?;
        let stop_time = match r.byte()? {
            0 => None,
            1 => Some(StopTime {
                stop: r.f64()?,
                start: r.f64()?,
            }),
            other => {
                return Err(format!(
                    "the FMU state's stop-time flag {other} is not 0 or 1"
                ));
            }
        };
        let values = r.numbers()?;
        let derivatives = r.numbers()?;
        let saved = match r.byte()? {
            0 => None,
            1 => Some(r.numbers()?),
            other => return Err(format!("the FMU state's model flag {other} is not 0 or 1")),
        };
        if r.at != body.len() {
            return Err("the FMU state has trailing bytes".into());
        }
        if !time.is_finite() {
            return Err(format!("the FMU state's time {time} is not finite"));
        }
        if let Some(st @ StopTime { stop, start }) = stop_time
            && !(stop.is_finite()
                && start.is_finite()
                && start <= stop
                && time <= st.limit(interface, 0.0))
        {
            return Err(format!(
                "the FMU state's stop time {stop} (start time {start}) is not finite, before \
                 its start, or past its time {time}"
            ));
        }
        let n = info.variables.len();
        if values.len() != n || derivatives.len() != n {
            return Err(format!(
                "the FMU state holds {} values and {} input derivatives; this FMU has {n} variables",
                values.len(),
                derivatives.len()
            ));
        }
        for (vr, &value) in values.iter().enumerate() {
            if let Some(why) = value_error::<S>(info, &values, vr, value) {
                return Err(format!("the FMU state's value is invalid: {why}"));
            }
        }
        for (v, &d) in info.variables.iter().zip(&derivatives) {
            if !d.is_finite() || (d != 0.0 && v.causality != Causality::Input) {
                return Err(format!(
                    "the FMU state's derivative of {} = {d} is not allowed: only inputs ramp, at a finite rate",
                    v.name
                ));
            }
        }
        S::check(&values).map_err(|e| format!("the FMU state's design is invalid: {e}"))?;
        if presence == ModelPresence::Built && saved.is_none() {
            return Err(format!(
                "the FMU state is in state {} but holds no model state",
                state.name()
            ));
        }
        let slave = saved
            .map(|saved| S::restore(&values, &saved))
            .transpose()
            .map_err(|e| format!("the FMU state's model state is invalid: {e}"))?;
        Ok(Snapshot {
            guid,
            interface,
            state,
            time,
            stop_time,
            values,
            derivatives,
            slave,
        })
    }
}

/// Why `value` is not allowed for variable `vr`, for a set of `values` (the model's own
/// check names the rule exactly where it can, e.g. "> 0" where the table only says min = 0).
fn value_error<S: Slave>(info: &FmuInfo, values: &[f64], vr: usize, value: f64) -> Option<String> {
    let v = &info.variables[vr];
    // The message is formatted only for a value refused: fmi2SetReal of an input is per step.
    if !value.is_finite() {
        let shown = shortest(value);
        return Some(format!(
            "{} = {shown} is not allowed: it must be finite",
            v.name
        ));
    }
    let allowed = match v.kind {
        Kind::Enumeration { declared_type } => info
            .enumerations
            .iter()
            .filter(|e| e.name == declared_type)
            .flat_map(|e| &e.items)
            .any(|&(_, item, _)| f64::from(item) == value),
        Kind::Integer { .. } => value.fract() == 0.0 && v.in_bounds(value),
        Kind::Real { .. } => v.in_bounds(value),
    };
    if allowed {
        return None;
    }
    let mut probe = values.to_vec();
    probe[vr] = value;
    Some(match S::check(&probe) {
        Err(e) => e,
        Ok(_) => format!(
            "{} = {} is not allowed: {}",
            v.name,
            shortest(value),
            bounds_text(info, vr)
        ),
    })
}

/// A number as a message shows it: whole numbers as integers (3, not 3.0), others in Rust's
/// shortest round-trip form (2.5, 1e300, not 300 digits).
fn shortest(value: f64) -> String {
    if value.fract() == 0.0 && value.abs() < 1e15 {
        format!("{value}")
    } else {
        format!("{value:?}")
    }
}

/// The declared range of a variable, in words.
fn bounds_text(info: &FmuInfo, vr: usize) -> String {
    let v = &info.variables[vr];
    match v.kind {
        Kind::Real { min, max, unit, .. } => match (min, max) {
            (Some(a), Some(b)) => format!("it must lie in [{a}, {b}] {unit}"),
            (Some(a), None) => format!("it must be >= {a} {unit}"),
            (None, Some(b)) => format!("it must be <= {b} {unit}"),
            (None, None) => "it must be finite".to_string(),
        },
        Kind::Integer { min, max } => format!(
            "it must be an integer in [{}, {}]",
            min.unwrap_or(i32::MIN),
            max.unwrap_or(i32::MAX)
        ),
        Kind::Enumeration { declared_type } => {
            let items: Vec<String> = info
                .enumerations
                .iter()
                .filter(|e| e.name == declared_type)
                .flat_map(|e| e.items.iter().map(|(n, i, _)| format!("{i} ({n})")))
                .collect();
            format!("it must be one of {}", items.join(", "))
        }
    }
}

/// The model, built from `values` where it is not yet (a function of the two fields, so that
/// the model and the values can be borrowed together).
fn built<'a, S: Slave>(slave: &'a mut Option<S>, values: &[f64]) -> Result<&'a mut S, String> {
    if slave.is_none() {
        *slave = Some(S::new(values)?);
    }
    slave
        .as_mut()
        .ok_or_else(|| "the model could not be built".to_string())
}

/// How far a time may lie from a reference time `t` and still be taken as it: rounding of
/// the time (TIME_ULPS units of it) plus 1e-9 of the step `h`.
fn time_tolerance(t: f64, h: f64) -> f64 {
    TIME_ULPS * f64::EPSILON * t.abs() + 1e-9 * h
}

/// Reads the serialised form, refusing to read past its end.
struct Reader<'a> {
    bytes: &'a [u8],
    at: usize,
}

impl Reader<'_> {
    fn take(&mut self, n: usize) -> Result<&[u8], String> {
        let end = self.at.checked_add(n).ok_or("the FMU state is too large")?;
        let part = self
            .bytes
            .get(self.at..end)
            .ok_or("the FMU state ends early")?;
        self.at = end;
        Ok(part)
    }
    fn byte(&mut self) -> Result<u8, String> {
        Ok(self.take(1)?[0])
    }
    /// The next N bytes as an array.
    fn array<const N: usize>(&mut self) -> Result<[u8; N], String> {
        let mut a = [0; N];
        a.copy_from_slice(self.take(N)?);
        Ok(a)
    }
    fn u32(&mut self) -> Result<u32, String> {
        Ok(u32::from_le_bytes(self.array()?))
    }
    fn f64(&mut self) -> Result<f64, String> {
        Ok(f64::from_le_bytes(self.array()?))
    }
    fn text(&mut self) -> Result<String, String> {
        let n = self.u32()? as usize;
        String::from_utf8(self.take(n)?.to_vec())
            .map_err(|_| "the FMU state holds invalid text".into())
    }
    fn numbers(&mut self) -> Result<Vec<f64>, String> {
        let n = self.u32()? as usize;
        // Checked against what is left before anything is allocated for it.
        if n.checked_mul(8)
            .is_none_or(|bytes| bytes > self.bytes.len() - self.at)
        {
            return Err("the FMU state ends early".into());
        }
        (0..n).map(|_| self.f64()).collect()
    }
}

/// The log categories every FMU of this layer declares.
pub const LOG_CATEGORIES: [(&str, &str); 5] = [
    (
        "logStatusWarning",
        "Warnings: the call succeeded, but the user should know why",
    ),
    (
        "logStatusDiscard",
        "Discards: the call could not answer, the instance is unchanged",
    ),
    (
        "logStatusError",
        "Errors: the call failed; the message says why",
    ),
    (
        "logStatusFatal",
        "Fatal errors: the instance cannot be used any more",
    ),
    ("logAll", "Every call and what it changed"),
];

/// The instance's time may differ from the master's communication point by this many
/// rounding units of the time (plus 1e-9 of the step) and still be taken as the same point.
pub const TIME_ULPS: f64 = 16.0;

pub struct Instance<S: Slave> {
    pub name: String,
    interface: Interface,
    info: FmuInfo,
    state: State,
    values: Vec<f64>,
    /// du/dt of each input for the next step (fmi2SetRealInputDerivatives), by vr.
    derivatives: Vec<f64>,
    /// Whether any of `derivatives` is non-zero (the per-step fast path skips them).
    ramping: bool,
    slave: Option<S>,
    time: f64,
    /// The stopTime of fmi2SetupExperiment, if defined: no step or time may pass it.
    stop_time: Option<StopTime>,
    logging_on: bool,
    /// Which debug categories are enabled (index in `LOG_CATEGORIES`).
    categories: [bool; LOG_CATEGORIES.len()],
    log: Vec<LogRecord>,
}

impl<S: Slave> Instance<S> {
    pub fn new(name: &str, interface: Interface, logging_on: bool) -> Self {
        let info = S::info();
        let values = info.start_values();
        let mut instance = Instance {
            name: name.to_string(),
            interface,
            state: State::Instantiated,
            derivatives: vec![0.0; values.len()],
            ramping: false,
            values,
            info,
            slave: None,
            time: 0.0,
            stop_time: None,
            logging_on,
            categories: [true; LOG_CATEGORIES.len()],
            log: Vec::new(),
        };
        instance.debug(|| "fmi2Instantiate: instantiated".to_string());
        instance
    }

    pub fn info(&self) -> &FmuInfo {
        &self.info
    }

    pub fn state(&self) -> State {
        self.state
    }

    pub fn interface(&self) -> Interface {
        self.interface
    }

    /// The latest time the instance may reach with a step of h; infinite without stopTime.
    fn stop_limit(&self, h: f64) -> f64 {
        self.stop_time
            .map_or(f64::INFINITY, |s| s.limit(self.interface, h))
    }

    pub fn time(&self) -> f64 {
        self.time
    }

    /// Takes the messages queued since the last call.
    pub fn take_log(&mut self) -> Vec<LogRecord> {
        std::mem::take(&mut self.log)
    }

    fn debug(&mut self, message: impl FnOnce() -> String) {
        if self.logging_on && self.categories[LOG_CATEGORIES.len() - 1] {
            self.log.push(LogRecord {
                status: Status::Ok,
                category: "logAll",
                message: message(),
            });
        }
    }

    fn warn(&mut self, message: String) {
        self.log.push(LogRecord {
            status: Status::Warning,
            category: "logStatusWarning",
            message,
        });
    }

    /// Logs an error, puts the instance into the Error state and returns fmi2Error.
    pub fn fail(&mut self, call: Call, message: impl std::fmt::Display) -> Status {
        self.log.push(LogRecord {
            status: Status::Error,
            category: "logStatusError",
            message: format!("{}: {message}", call.name()),
        });
        if self.state != State::Fatal {
            self.state = State::Error;
        }
        Status::Error
    }

    /// Logs why a call could not answer, without an error state, and returns fmi2Discard.
    pub fn discard(&mut self, call: Call, message: impl std::fmt::Display) -> Status {
        self.log.push(LogRecord {
            status: Status::Discard,
            category: "logStatusDiscard",
            message: format!("{}: {message}", call.name()),
        });
        Status::Discard
    }

    /// Marks the instance unusable after a panic inside a call.
    pub fn fatal(&mut self, call: &str, message: &str) {
        self.state = State::Fatal;
        self.log.push(LogRecord {
            status: Status::Fatal,
            category: "logStatusFatal",
            message: format!("{call}: internal error: {message}"),
        });
    }

    /// Checks that `call` is allowed now; logs and fails otherwise.
    pub fn enter(&mut self, call: Call) -> Result<(), Status> {
        if call.allowed_in(self.state, self.interface) {
            Ok(())
        } else if self.state == State::Fatal {
            // No state change out of Fatal, and no new error state.
            self.log.push(LogRecord {
                status: Status::Error,
                category: "logStatusError",
                message: format!("{}: illegal call in state Fatal", call.name()),
            });
            Err(Status::Error)
        } else {
            let state = self.state.name();
            let why = match call.interface() {
                Some(other) if other != self.interface => format!(
                    " of a {} instance (a {} function)",
                    self.interface.name(),
                    other.name()
                ),
                _ => String::new(),
            };
            Err(self.fail(call, format!("illegal call in state {state}{why}")))
        }
    }

    pub fn set_debug_logging(&mut self, on: bool, categories: &[&str]) -> Status {
        if let Err(s) = self.enter(Call::SetDebugLogging) {
            return s;
        }
        let mut enabled = [categories.is_empty(); LOG_CATEGORIES.len()];
        for c in categories {
            match LOG_CATEGORIES.iter().position(|(n, _)| n == c) {
                Some(i) => enabled[i] = true,
                None => {
                    let names: Vec<_> = LOG_CATEGORIES.iter().map(|(n, _)| *n).collect();
                    return self.fail(
                        Call::SetDebugLogging,
                        format!(
                            "unknown log category {c:?}: the categories are {}",
                            names.join(", ")
                        ),
                    );
                }
            }
        }
        self.logging_on = on;
        self.categories = enabled;
        self.debug(|| {
            format!(
                "fmi2SetDebugLogging: logging {}",
                if on { "on" } else { "off" }
            )
        });
        Status::Ok
    }

    pub fn setup_experiment(&mut self, start: f64, stop: Option<f64>) -> Status {
        if let Err(s) = self.enter(Call::SetupExperiment) {
            return s;
        }
        if !start.is_finite() {
            return self.fail(
                Call::SetupExperiment,
                format!("startTime = {start} is not finite"),
            );
        }
        if let Some(stop) = stop.filter(|stop| stop.is_nan() || *stop < start) {
            return self.fail(
                Call::SetupExperiment,
                format!("stopTime = {stop} must be a number >= startTime = {start}"),
            );
        }
        self.time = start;
        self.stop_time = stop.map(|stop| StopTime { stop, start });
        self.debug(|| format!("fmi2SetupExperiment: startTime = {start}, stopTime = {stop:?}"));
        Status::Ok
    }

    pub fn enter_initialization_mode(&mut self) -> Status {
        self.transition(Call::EnterInitializationMode, State::InitializationMode)
    }

    /// Builds the model from the current values if they changed since it was built.
    fn ensure_slave(&mut self, call: Call) -> Result<(), Status> {
        let built = built(&mut self.slave, &self.values).map(|_| ());
        built.map_err(|e| self.fail(call, e))
    }

    pub fn exit_initialization_mode(&mut self) -> Status {
        if let Err(s) = self.enter(Call::ExitInitializationMode) {
            return s;
        }
        if let Err(s) = self.ensure_slave(Call::ExitInitializationMode) {
            return s;
        }
        self.state = match self.interface {
            Interface::CoSimulation => State::StepComplete,
            Interface::ModelExchange => State::EventMode,
        };
        self.debug(|| "fmi2ExitInitializationMode".to_string());
        Status::Ok
    }

    /// fmi2FreeInstance: allowed in every state.
    pub fn free(&mut self) -> Status {
        if let Err(s) = self.enter(Call::FreeInstance) {
            return s;
        }
        self.debug(|| "fmi2FreeInstance".to_string());
        Status::Ok
    }

    pub fn terminate(&mut self) -> Status {
        self.transition(Call::Terminate, State::Terminated)
    }

    pub fn reset(&mut self) -> Status {
        if let Err(s) = self.enter(Call::Reset) {
            return s;
        }
        self.values = self.info.start_values();
        self.derivatives.iter_mut().for_each(|d| *d = 0.0);
        self.ramping = false;
        self.slave = None;
        self.time = 0.0;
        self.stop_time = None;
        self.state = State::Instantiated;
        self.debug(|| "fmi2Reset: start values restored".to_string());
        Status::Ok
    }

    /// Checks value references against the table and the base type of the call.
    fn lookup(&mut self, call: Call, vrs: &[u32], base: BaseType) -> Result<(), Status> {
        for &vr in vrs {
            match self.info.variables.get(vr as usize) {
                None => {
                    let n = self.info.variables.len();
                    return Err(self.fail(
                        call,
                        format!("unknown value reference {vr}: this FMU has 0 ... {}", n - 1),
                    ));
                }
                Some(v) if v.kind.base_type() != base => {
                    let msg = format!(
                        "value reference {vr} ({}) is of type {}, not {}",
                        v.name,
                        v.kind.base_type().name(),
                        base.name()
                    );
                    return Err(self.fail(call, msg));
                }
                Some(_) => {}
            }
        }
        Ok(())
    }

    /// Answers a computed value that is not finite (states beyond what double precision can
    /// carry through the model): fmi2Discard in Model Exchange, where the solver may retry
    /// with other states, fmi2Error in Co-Simulation. No call returns such a value with fmi2OK.
    fn not_finite(&mut self, call: Call, what: &str, value: f64) -> Status {
        let message = format!(
            "{what} = {value} is not a finite number: the states are too large for double \
             precision (the model is linear, so every value scales with them)"
        );
        match self.interface {
            Interface::ModelExchange => self.discard(call, message),
            Interface::CoSimulation => self.fail(call, message),
        }
    }

    /// The first entry of `values` that is not finite, with the name of its variable.
    fn first_non_finite(&self, vrs: &[u32], values: &[f64]) -> Option<(&'static str, f64)> {
        vrs.iter()
            .zip(values)
            .find(|(_, v)| !v.is_finite())
            .map(|(&vr, &v)| (self.info.variables[vr as usize].name, v))
    }

    /// fmi2GetReal and fmi2GetInteger: `put(k, value)` receives the value of `vrs[k]`.
    pub fn get(
        &mut self,
        call: Call,
        base: BaseType,
        vrs: &[u32],
        mut put: impl FnMut(usize, f64),
    ) -> Status {
        if let Err(s) = self.enter(call) {
            return s;
        }
        if let Err(s) = self.lookup(call, vrs, base) {
            return s;
        }
        if !vrs.is_empty() {
            let needs_model = vrs.iter().any(|&vr| {
                matches!(
                    self.info.variables[vr as usize].causality,
                    Causality::Output | Causality::Local
                )
            });
            if needs_model && let Err(s) = self.ensure_slave(call) {
                return s;
            }
        }
        let me = self.interface == Interface::ModelExchange;
        for (k, &vr) in vrs.iter().enumerate() {
            let vr = vr as usize;
            let value = match (&self.slave, self.info.variables[vr].causality) {
                (Some(slave), Causality::Output | Causality::Local) if me => {
                    slave.continuous(vr, &self.values)
                }
                (Some(slave), Causality::Output) => slave.output(vr, &self.values),
                // In Co-Simulation a state derivative is the rate of its state output.
                (Some(slave), Causality::Local) => match self.info.variables[vr].derivative {
                    Some(state) => slave.output_derivative(state, &self.values, &self.derivatives),
                    None => self.values[vr],
                },
                _ => self.values[vr],
            };
            if !value.is_finite() {
                let name = self.info.variables[vr].name;
                return self.not_finite(call, name, value);
            }
            put(k, value);
        }
        Status::Ok
    }

    /// fmi2SetReal and fmi2SetInteger: all values are checked before any is taken, so that
    /// a refused call changes nothing.
    /// `value(k)` is the new value of `vrs[k]`.
    pub fn set(
        &mut self,
        call: Call,
        base: BaseType,
        vrs: &[u32],
        value: impl Fn(usize) -> f64,
    ) -> Status {
        let new = || vrs.iter().enumerate().map(|(k, &vr)| (vr, value(k)));
        if let Err(s) = self.enter(call) {
            return s;
        }
        if let Err(s) = self.lookup(call, vrs, base) {
            return s;
        }
        // First every value on its own; nothing is taken yet.
        let mut parameters_changed = false;
        for (vr, value) in new() {
            let v = &self.info.variables[vr as usize];
            let before_end = matches!(self.state, State::Instantiated | State::InitializationMode);
            let settable = match (v.causality, v.variability) {
                // A state's start value, until initialization ends.
                (Causality::Output, _) if v.start.is_some() && before_end => Ok(()),
                (Causality::Output, _) => Err("it is an output"),
                (Causality::Local, _) => Err("it is a state derivative"),
                (Causality::Input, _) => Ok(()),
                (Causality::Parameter, Variability::Tunable) => Ok(()),
                (Causality::Parameter, _) if !before_end => {
                    Err("it is a fixed parameter, which can only be set before initialization ends")
                }
                (Causality::Parameter, _) => Ok(()),
            };
            if let Err(why) = settable {
                let msg = format!("cannot set {} (value reference {vr}): {why}", v.name);
                return self.fail(call, msg);
            }
            if let Some(msg) = value_error::<S>(&self.info, &self.values, vr as usize, value) {
                return self.fail(call, msg);
            }
            // A state's start value, too, is part of what the model is built from.
            parameters_changed |= v.causality != Causality::Input;
        }
        // Then, where parameters change, the design as a whole (inputs alone cannot make it
        // invalid, so the per-step fmi2SetReal of an input costs no check of the design).
        let mut warnings = Vec::new();
        if parameters_changed {
            let mut tentative = self.values.clone();
            for (vr, value) in new() {
                tentative[vr as usize] = value;
            }
            match S::check(&tentative) {
                Ok(w) => warnings = w,
                Err(e) => return self.fail(call, e),
            }
            match self.slave.as_mut() {
                // Between steps only tunable parameters get here: the model continues from
                // its state with the new design.
                Some(slave)
                    if !matches!(self.state, State::Instantiated | State::InitializationMode) =>
                {
                    if let Err(e) = slave.retune(&tentative) {
                        return self.fail(call, e);
                    }
                    let t = self.time;
                    for (vr, value) in new() {
                        let (name, old) = (
                            self.info.variables[vr as usize].name,
                            self.values[vr as usize],
                        );
                        self.debug(|| {
                            format!(
                                "{}: {name} changed from {old} to {value} at t = {t}",
                                call.name()
                            )
                        });
                    }
                }
                _ => self.slave = None,
            }
            self.values = tentative;
        } else {
            for (vr, value) in new() {
                self.values[vr as usize] = value;
            }
        }
        self.debug(|| format!("{}: {} value(s) set", call.name(), vrs.len()));
        if warnings.is_empty() {
            Status::Ok
        } else {
            for w in warnings {
                self.warn(format!("{}: {w}", call.name()));
            }
            Status::Warning
        }
    }

    /// Boolean and String calls: this layer declares no such variables, so any value
    /// reference is unknown.
    pub fn no_variables_of_type(&mut self, call: Call, type_name: &str, vrs: &[u32]) -> Status {
        if let Err(s) = self.enter(call) {
            return s;
        }
        match vrs.first() {
            None => Status::Ok,
            Some(vr) => self.fail(
                call,
                format!("unknown value reference {vr}: this FMU has no {type_name} variables"),
            ),
        }
    }

    pub fn do_step(&mut self, t: f64, h: f64) -> Status {
        let call = Call::DoStep;
        if let Err(s) = self.enter(call) {
            return s;
        }
        if !(h.is_finite() && h > 0.0) {
            return self.fail(
                call,
                format!("communicationStepSize = {h} is not allowed: it must be finite and > 0"),
            );
        }
        let tolerance = time_tolerance(t.abs().max(self.time.abs()), h);
        if !t.is_finite() || (t - self.time).abs() > tolerance {
            let now = self.time;
            return self.fail(
                call,
                format!(
                    "currentCommunicationPoint = {t} is not this FMU's time {now} \
                     (it can neither skip nor repeat time)"
                ),
            );
        }
        if let Some(StopTime { stop, .. }) = self.stop_time
            && t + h > self.stop_limit(h)
        {
            return self.fail(
                call,
                format!(
                    "the step from {t} over {h} s ends at {} s, past stopTime = {stop} s \
                     (fmi2SetupExperiment)",
                    t + h
                ),
            );
        }
        let slave = match built(&mut self.slave, &self.values) {
            Ok(slave) => slave,
            Err(e) => return self.fail(call, e),
        };
        if let Err(e) = slave.do_step(&self.values, &self.derivatives, h) {
            return self.fail(call, e);
        }
        // A ramped input ends the step at its end value; its derivative served this step.
        if self.ramping {
            for (v, d) in self.values.iter_mut().zip(self.derivatives.iter_mut()) {
                *v += *d * h;
                *d = 0.0;
            }
            self.ramping = false;
        }
        // The master's clock is the reference: the new time is its point plus the step.
        self.time = t + h;
        self.debug(|| format!("fmi2DoStep: {t} + {h} s"));
        Status::Ok
    }

    /// Checks that every value reference names a Real variable of the given causality.
    fn expect_causality(
        &mut self,
        call: Call,
        vrs: &[u32],
        causality: Causality,
    ) -> Result<(), Status> {
        self.lookup(call, vrs, BaseType::Real)?;
        for &vr in vrs {
            let v = &self.info.variables[vr as usize];
            if v.causality != causality {
                let msg = format!(
                    "{} (value reference {vr}) is not an {}",
                    v.name,
                    causality.name()
                );
                return Err(self.fail(call, msg));
            }
        }
        Ok(())
    }

    /// Only first derivatives are served (canInterpolateInputs, maxOutputDerivativeOrder = 1).
    fn expect_first_order(&mut self, call: Call, orders: &[i32]) -> Result<(), Status> {
        match orders.iter().find(|&&o| o != 1) {
            None => Ok(()),
            Some(o) => Err(self.fail(
                call,
                format!("derivative order {o} is not supported: only order 1 (maxOutputDerivativeOrder = 1)"),
            )),
        }
    }

    /// fmi2SetRealInputDerivatives: the inputs ramp at these rates over the next step.
    pub fn set_input_derivatives(&mut self, vrs: &[u32], orders: &[i32], values: &[f64]) -> Status {
        let call = Call::SetRealInputDerivatives;
        if let Err(s) = self.enter(call) {
            return s;
        }
        if let Err(s) = self
            .expect_causality(call, vrs, Causality::Input)
            .and_then(|_| self.expect_first_order(call, orders))
        {
            return s;
        }
        if let Some((vr, v)) = vrs.iter().zip(values).find(|(_, v)| !v.is_finite()) {
            let name = self.info.variables[*vr as usize].name;
            return self.fail(
                call,
                format!("the derivative of {name} = {v} is not finite"),
            );
        }
        for (&vr, &v) in vrs.iter().zip(values) {
            self.derivatives[vr as usize] = v;
            self.ramping |= v != 0.0;
        }
        self.debug(|| {
            format!(
                "fmi2SetRealInputDerivatives: {} input(s) ramp over the next step",
                vrs.len()
            )
        });
        Status::Ok
    }

    /// fmi2GetRealOutputDerivatives: the exact dy/dt at the communication point.
    pub fn get_output_derivatives(
        &mut self,
        vrs: &[u32],
        orders: &[i32],
        out: &mut [f64],
    ) -> Status {
        let call = Call::GetRealOutputDerivatives;
        if let Err(s) = self.enter(call) {
            return s;
        }
        if let Err(s) = self
            .expect_causality(call, vrs, Causality::Output)
            .and_then(|_| self.expect_first_order(call, orders))
        {
            return s;
        }
        let slave = match built(&mut self.slave, &self.values) {
            Ok(slave) => slave,
            Err(e) => return self.fail(call, e),
        };
        for (o, &vr) in out.iter_mut().zip(vrs) {
            *o = slave.output_derivative(vr as usize, &self.values, &self.derivatives);
        }
        match self.first_non_finite(vrs, out) {
            Some((name, v)) => self.not_finite(call, &format!("the derivative of {name}"), v),
            None => Status::Ok,
        }
    }

    /// fmi2GetDirectionalDerivative: d(unknowns) = (d unknowns / d knowns) d(knowns), with
    /// outputs as unknowns and inputs as knowns (Co-Simulation).
    pub fn directional_derivative(
        &mut self,
        unknowns: &[u32],
        knowns: &[u32],
        seed: &[f64],
        out: &mut [f64],
    ) -> Status {
        if self.interface == Interface::ModelExchange {
            return self.me_directional_derivative(unknowns, knowns, seed, out);
        }
        let call = Call::GetDirectionalDerivative;
        if let Err(s) = self.enter(call) {
            return s;
        }
        if let Err(s) = self
            .expect_causality(call, unknowns, Causality::Output)
            .and_then(|_| self.expect_causality(call, knowns, Causality::Input))
        {
            return s;
        }
        let slave = match built(&mut self.slave, &self.values) {
            Ok(slave) => slave,
            Err(e) => return self.fail(call, e),
        };
        for (o, &y) in out.iter_mut().zip(unknowns) {
            *o = knowns
                .iter()
                .zip(seed)
                .map(|(&u, &d)| slave.partial_derivative(y as usize, u as usize, &self.values) * d)
                .sum();
        }
        match self.first_non_finite(unknowns, out) {
            Some((name, v)) => {
                self.not_finite(call, &format!("the directional derivative of {name}"), v)
            }
            None => Status::Ok,
        }
    }

    /// fmi2GetFMUstate: everything that makes this instance what it is.
    pub fn snapshot(&mut self) -> Result<Snapshot<S>, Status> {
        self.enter(Call::FmuState("fmi2GetFMUstate"))?;
        Ok(Snapshot {
            guid: self.info.guid.clone(),
            interface: self.interface,
            state: self.state,
            time: self.time,
            stop_time: self.stop_time,
            values: self.values.clone(),
            derivatives: self.derivatives.clone(),
            slave: self.slave.clone(),
        })
    }

    /// fmi2SetFMUstate: back to a snapshot, bit for bit. A snapshot of another model is
    /// refused and changes nothing.
    pub fn restore(&mut self, snapshot: &Snapshot<S>) -> Status {
        let call = Call::FmuState("fmi2SetFMUstate");
        if let Err(s) = self.enter(call) {
            return s;
        }
        if snapshot.guid != self.info.guid || snapshot.values.len() != self.values.len() {
            return self.fail(
                call,
                format!("the FMU state is of another model (GUID {})", snapshot.guid),
            );
        }
        if snapshot.interface != self.interface {
            let (theirs, ours) = (snapshot.interface.name(), self.interface.name());
            return self.fail(
                call,
                format!("the FMU state is of a {theirs} instance; this instance is {ours}"),
            );
        }
        self.state = snapshot.state;
        self.time = snapshot.time;
        self.stop_time = snapshot.stop_time;
        self.values.clone_from(&snapshot.values);
        self.derivatives.clone_from(&snapshot.derivatives);
        self.ramping = self.derivatives.iter().any(|d| *d != 0.0);
        self.slave.clone_from(&snapshot.slave);
        let (state, time) = (self.state.name(), self.time);
        self.debug(|| format!("fmi2SetFMUstate: restored to {state} at t = {time}"));
        Status::Ok
    }

    // ---- Model Exchange ----

    /// A call without arguments that moves the ME state machine.
    pub fn transition(&mut self, call: Call, to: State) -> Status {
        if let Err(s) = self.enter(call) {
            return s;
        }
        self.state = to;
        self.debug(|| call.name().to_string());
        Status::Ok
    }

    /// fmi2SetTime.
    pub fn set_time(&mut self, t: f64) -> Status {
        if let Err(s) = self.enter(Call::SetTime) {
            return s;
        }
        if !t.is_finite() {
            return self.fail(Call::SetTime, format!("time = {t} is not finite"));
        }
        if let Some(StopTime { stop, .. }) = self.stop_time
            && t > self.stop_limit(0.0)
        {
            let margin = ME_STOP_MARGIN * 100.0;
            return self.fail(
                Call::SetTime,
                format!(
                    "time = {t} s is past stopTime = {stop} s (fmi2SetupExperiment), beyond the \
                     {margin} % of the experiment an integrator may step past it"
                ),
            );
        }
        self.time = t;
        Status::Ok
    }

    fn expect_states(&mut self, call: Call, n: usize) -> Result<(), Status> {
        self.enter(call)?;
        let nx = self.info.states.len();
        if n != nx {
            return Err(self.fail(
                call,
                format!("nx = {n}: this model has {nx} continuous states"),
            ));
        }
        Ok(())
    }

    /// fmi2SetContinuousStates: all or nothing.
    pub fn set_continuous_states(&mut self, x: &[f64]) -> Status {
        let call = Call::SetContinuousStates;
        if let Err(s) = self.expect_states(call, x.len()) {
            return s;
        }
        if let Some(k) = x.iter().position(|v| !v.is_finite()) {
            let name = self.info.variables[self.info.states[k]].name;
            return self.fail(
                call,
                format!(
                    "x[{k}] ({name}) = {} is not allowed: it must be finite",
                    x[k]
                ),
            );
        }
        for (&vr, &v) in self.info.states.iter().zip(x) {
            self.values[vr] = v;
        }
        Status::Ok
    }

    /// fmi2GetContinuousStates.
    pub fn get_continuous_states(&mut self, out: &mut [f64]) -> Status {
        if let Err(s) = self.expect_states(Call::GetContinuousStates, out.len()) {
            return s;
        }
        for (o, &vr) in out.iter_mut().zip(&self.info.states) {
            *o = self.values[vr];
        }
        Status::Ok
    }

    /// fmi2GetDerivatives.
    pub fn get_derivatives(&mut self, out: &mut [f64]) -> Status {
        let call = Call::GetDerivatives;
        if let Err(s) = self.expect_states(call, out.len()) {
            return s;
        }
        let slave = match built(&mut self.slave, &self.values) {
            Ok(slave) => slave,
            Err(e) => return self.fail(call, e),
        };
        let derivatives = self.info.derivatives();
        for (o, &vr) in out.iter_mut().zip(&derivatives) {
            *o = slave.continuous(vr, &self.values);
        }
        match out.iter().position(|v| !v.is_finite()) {
            Some(k) => {
                let name = self.info.variables[derivatives[k]].name;
                self.not_finite(call, name, out[k])
            }
            None => Status::Ok,
        }
    }

    /// fmi2GetNominalsOfContinuousStates.
    pub fn get_nominals(&mut self, out: &mut [f64]) -> Status {
        let call = Call::GetNominalsOfContinuousStates;
        if let Err(s) = self.expect_states(call, out.len()) {
            return s;
        }
        out.iter_mut().for_each(|o| *o = 1.0);
        Status::Ok
    }

    /// fmi2GetEventIndicators: this model has none.
    pub fn get_event_indicators(&mut self, n: usize) -> Status {
        let call = Call::GetEventIndicators;
        if let Err(s) = self.enter(call) {
            return s;
        }
        if n != 0 {
            return self.fail(
                call,
                format!("ni = {n}: this model has no event indicators"),
            );
        }
        Status::Ok
    }

    /// Model Exchange directional derivatives: outputs and derivatives with respect to
    /// states and inputs.
    pub fn me_directional_derivative(
        &mut self,
        unknowns: &[u32],
        knowns: &[u32],
        seed: &[f64],
        out: &mut [f64],
    ) -> Status {
        let call = Call::GetDirectionalDerivative;
        if let Err(s) = self.enter(call) {
            return s;
        }
        let states = &self.info.states;
        let vars = &self.info.variables;
        let bad_unknown = unknowns.iter().find(|&&u| {
            !matches!(
                vars.get(u as usize).map(|v| v.causality),
                Some(Causality::Output | Causality::Local)
            )
        });
        let bad_known = knowns.iter().find(|&&k| {
            !(vars.get(k as usize).map(|v| v.causality) == Some(Causality::Input)
                || states.contains(&(k as usize)))
        });
        if let Some(u) = bad_unknown {
            return self.fail(
                call,
                format!("value reference {u} is neither an output nor a state derivative"),
            );
        }
        if let Some(k) = bad_known {
            return self.fail(
                call,
                format!("value reference {k} is neither an input nor a continuous state"),
            );
        }
        let slave = match built(&mut self.slave, &self.values) {
            Ok(slave) => slave,
            Err(e) => return self.fail(call, e),
        };
        for (o, &y) in out.iter_mut().zip(unknowns) {
            *o = knowns
                .iter()
                .zip(seed)
                .map(|(&x, &d)| slave.continuous_partial(y as usize, x as usize) * d)
                .sum();
        }
        match self.first_non_finite(unknowns, out) {
            Some((name, v)) => {
                self.not_finite(call, &format!("the directional derivative of {name}"), v)
            }
            None => Status::Ok,
        }
    }

    /// An optional function this FMU does not provide (its capability flag is false).
    pub fn unsupported(&mut self, call: Call, flag: &str) -> Status {
        if let Err(s) = self.enter(call) {
            return s;
        }
        self.fail(call, format!("not supported by this FMU ({flag})"))
    }
}
