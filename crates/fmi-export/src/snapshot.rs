//! FMU states (fmi2FMUstate) and their serialised form: a copy of everything an instance is,
//! and the checks that a blob must pass before it becomes one.

use crate::model::Model;
use crate::state::{Interface, ModelPresence, State};
use crate::time::StopTime;
use crate::values::{InputRates, Values};
use crate::variables::{Causality, FmuInfo, Value, ValueReference};

/// An FMU state (fmi2FMUstate): a copy of everything an instance is.
#[derive(Clone)]
pub struct Snapshot<S> {
    pub(crate) guid: String,
    pub(crate) interface: Interface,
    pub(crate) state: State,
    pub(crate) time: f64,
    pub(crate) stop_time: Option<StopTime>,
    pub(crate) values: Values,
    pub(crate) rates: InputRates,
    pub(crate) model: Option<S>,
}

/// The serialised form: the FMU's magic (`FmuInfo::state_magic`), format version, model
/// identifier, GUID, the interface, the state, and an FNV-1a checksum of all that precedes it.
/// Format 2 added the interface and the stop time; format 3 holds the values by type (Real,
/// Integer, Boolean, String) and the input rates of the Real variables only.
pub const STATE_VERSION: u32 = 3;

fn fnv64(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf29ce484222325, |h, &b| {
        (h ^ u64::from(b)).wrapping_mul(0x100000001b3)
    })
}

impl<S: Model> Snapshot<S> {
    /// The snapshot in its serialised form (see the module's layout).
    pub fn serialize(&self, info: &FmuInfo) -> Vec<u8> {
        let mut out = Vec::new();
        let text = |out: &mut Vec<u8>, s: &str| {
            out.extend((s.len() as u32).to_le_bytes());
            out.extend(s.as_bytes());
        };
        let numbers = |out: &mut Vec<u8>, v: &[f64]| {
            out.extend((v.len() as u32).to_le_bytes());
            v.iter().for_each(|x| out.extend(x.to_le_bytes()));
        };
        out.extend(info.state_magic);
        out.extend(STATE_VERSION.to_le_bytes());
        text(&mut out, info.model_identifier);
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
        // The variables every FMI version declares, so that the state crosses versions.
        let (reals, integers, booleans, strings) = self.values.portable_parts(info);
        numbers(&mut out, reals);
        out.extend((integers.len() as u32).to_le_bytes());
        integers.iter().for_each(|i| out.extend(i.to_le_bytes()));
        out.extend((booleans.len() as u32).to_le_bytes());
        out.extend(booleans.iter().map(|&b| u8::from(b)));
        out.extend((strings.len() as u32).to_le_bytes());
        strings
            .iter()
            .for_each(|s| text(&mut out, &s.to_string_lossy()));
        numbers(&mut out, self.rates.portable(info));
        match &self.model {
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
        standard: &crate::state::Standard,
    ) -> Result<Snapshot<S>, String> {
        if bytes.len() < info.state_magic.len() + 12 {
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
        if r.take(8)? != info.state_magic {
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
        let presence = state.reachable(interface, standard).ok_or_else(|| {
            format!(
                "the FMU state is in state {}, which a {} instance with an FMU state cannot be in",
                (standard.state_name)(state),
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
        let reals = r.numbers()?;
        let integers = r.integers()?;
        let booleans = r.booleans()?;
        let strings = r.texts()?;
        let rates = r.numbers()?;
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
        let values = Values::from_parts(info, reals, integers, booleans, strings)?;
        let rates = InputRates::from_slice(info, rates)?;
        for k in 0..info.variables.len() {
            let vr = ValueReference::at(k);
            let value = values.get(vr).ok_or("the FMU state holds invalid text")?;
            if let Some(why) = value_error::<S>(info, &values, vr, &value) {
                return Err(format!("the FMU state's value is invalid: {why}"));
            }
        }
        let reals = info
            .variables
            .iter()
            .filter(|v| v.kind.base_type() == crate::variables::BaseType::Real);
        for (v, &d) in reals.zip(rates.as_slice()) {
            if !d.is_finite() || (d != 0.0 && v.causality != Causality::Input) {
                return Err(format!(
                    "the FMU state's derivative of {} = {d:?} is not allowed: only inputs ramp, at a finite rate",
                    v.name
                ));
            }
            if d != 0.0 && standard.version >= 3 {
                return Err(format!(
                    "the FMU state's input {} ramps at {d:?} per second (fmi2SetRealInputDerivatives \
                     of an FMI 2.0 instance): FMI {} has no input derivatives, so this instance \
                     cannot continue the ramp; take the state between steps with the rate at 0",
                    v.name, standard.version
                ));
            }
        }
        S::check(info, &values).map_err(|e| format!("the FMU state's design is invalid: {e}"))?;
        if matches!(state, State::Instantiated | State::InitializationMode) {
            S::check_start(info, &values)
                .map_err(|e| format!("the FMU state's start values are invalid: {e}"))?;
        }
        if presence == ModelPresence::Built && saved.is_none() {
            return Err(format!(
                "the FMU state is in state {} but holds no model state",
                state.name()
            ));
        }
        let model = saved
            .map(|saved| S::restore(info, &values, &saved, interface, time))
            .transpose()
            .map_err(|e| format!("the FMU state's model state is invalid: {e}"))?;
        Ok(Snapshot {
            guid,
            interface,
            state,
            time,
            stop_time,
            values,
            rates,
            model,
        })
    }
}

/// Why `value` is not allowed for variable `vr`, for a set of `values` (the model's own
/// check names the rule exactly where it can, e.g. "> 0" where the table only says min = 0).
pub(crate) fn value_error<S: Model>(
    info: &FmuInfo,
    values: &Values,
    vr: ValueReference,
    value: &Value,
) -> Option<String> {
    let v = &info.variables[vr.index()];
    // The message is formatted only for a value refused: fmi2SetReal of an input is per step.
    if let &Value::Real(x) = value
        && !x.is_finite()
    {
        return Some(format!(
            "{} = {} is not allowed: it must be finite",
            v.name,
            value.shown()
        ));
    }
    if v.allows(value, &info.enumerations) {
        return None;
    }
    let mut probe = values.clone();
    probe.set(vr, value.clone());
    Some(match S::check(info, &probe) {
        Err(e) => e.message().to_string(),
        Ok(_) => format!(
            "{} = {} is not allowed: {}",
            v.name,
            value.shown(),
            v.range_text(&info.enumerations)
        ),
    })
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
    /// A count of items of `size` bytes each, checked against what is left before anything
    /// is allocated for them.
    fn count(&mut self, size: usize) -> Result<usize, String> {
        let n = self.u32()? as usize;
        if n.checked_mul(size)
            .is_none_or(|bytes| bytes > self.bytes.len() - self.at)
        {
            return Err("the FMU state ends early".into());
        }
        Ok(n)
    }
    fn numbers(&mut self) -> Result<Vec<f64>, String> {
        let n = self.count(8)?;
        (0..n).map(|_| self.f64()).collect()
    }
    fn integers(&mut self) -> Result<Vec<i32>, String> {
        let n = self.count(4)?;
        (0..n)
            .map(|_| Ok(i32::from_le_bytes(self.array()?)))
            .collect()
    }
    fn booleans(&mut self) -> Result<Vec<bool>, String> {
        let n = self.count(1)?;
        (0..n)
            .map(|_| match self.byte()? {
                0 => Ok(false),
                1 => Ok(true),
                other => Err(format!(
                    "the FMU state's Boolean byte {other} is not 0 or 1"
                )),
            })
            .collect()
    }
    fn texts(&mut self) -> Result<Vec<String>, String> {
        // Each text takes at least its 4-byte length.
        let n = self.count(4)?;
        (0..n).map(|_| self.text()).collect()
    }
}
