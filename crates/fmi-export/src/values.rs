//! The values of an instance, typed as the table declares them, and the handles a model
//! reads them through.
//!
//! Each base type has its own array; a variable's slot is its position among the variables of
//! its type. A model finds its variables by name once ([`FmuInfo::real`] and its siblings) and
//! reads them through the handles at every step, with neither a search nor a type test.

use crate::model::{ModelError, ModelResult};
use crate::variables::{BaseType, FmuInfo, Kind, Value, ValueReference};
use std::ffi::{CStr, CString};
use std::sync::Arc;

/// Where a variable's value lives: its base type and its index in that type's array.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
struct Slot {
    base: BaseType,
    index: usize,
}

/// The slots of a table's variables, by value reference.
fn slots(info: &FmuInfo) -> Vec<Slot> {
    let mut count = [0usize; 4];
    info.variables
        .iter()
        .map(|v| {
            let base = v.kind.base_type();
            let n = &mut count[base as usize];
            *n += 1;
            Slot {
                base,
                index: *n - 1,
            }
        })
        .collect()
}

macro_rules! handle {
    ($(#[$doc:meta])* $name:ident, $base:ident, $find:ident) => {
        $(#[$doc])*
        #[derive(Clone, Copy, Debug, PartialEq, Eq)]
        pub struct $name {
            vr: ValueReference,
            slot: usize,
        }

        impl $name {
            /// The variable's value reference.
            pub fn vr(self) -> ValueReference {
                self.vr
            }
        }

        impl FmuInfo {
            #[doc = concat!("The ", stringify!($base), " variable `name`, or an error naming it.")]
            pub fn $find(&self, name: &str) -> ModelResult<$name> {
                let vr = self.value_reference(name).ok_or_else(|| {
                    ModelError::Refused(format!("{} has no variable {name:?}", self.model_identifier))
                })?;
                let slot = slots(self)[vr.index()];
                if slot.base != BaseType::$base {
                    return Err(ModelError::Refused(format!(
                        "{} variable {name} is of type {}, not {}",
                        self.model_identifier,
                        slot.base.name(),
                        BaseType::$base.name()
                    )));
                }
                Ok($name { vr, slot: slot.index })
            }
        }
    };
}

handle!(
    /// A Real variable of a table.
    RealVariable, Real, real
);
handle!(
    /// An Integer or Enumeration variable of a table.
    IntegerVariable, Integer, integer
);
handle!(
    /// A Boolean variable of a table.
    BooleanVariable, Boolean, boolean
);
handle!(
    /// A String variable of a table.
    StringVariable, String, string
);

/// The current value of every variable.
#[derive(Clone, Debug, PartialEq)]
pub struct Values {
    reals: Vec<f64>,
    integers: Vec<i32>,
    booleans: Vec<bool>,
    /// NUL-terminated, so that fmi2GetString can hand them out as they are.
    strings: Vec<CString>,
    slots: Arc<[Slot]>,
}

/// How many Real, Integer, Boolean and String variables every FMI version declares: those
/// before the first variable declared for FMI 3.0 only, which the table keeps at its end
/// (`FmuInfo`'s builder checks it).
fn portable_counts(info: &FmuInfo) -> [usize; 4] {
    let mut count = [0usize; 4];
    for v in info.variables.iter().take_while(|v| !v.fmi3_only) {
        count[v.kind.base_type() as usize] += 1;
    }
    count
}

/// A default of a type for a variable without a start value (an output, a derivative).
fn default_of(base: BaseType) -> Value {
    match base {
        BaseType::Real => Value::Real(0.0),
        BaseType::Integer => Value::Integer(0),
        BaseType::Boolean => Value::Boolean(false),
        BaseType::String => Value::String(String::new()),
    }
}

/// A string as FMI passes it; a NUL inside (which a C string cannot hold) is written `\0`.
fn c_string(s: &str) -> CString {
    CString::new(s.replace('\0', "\\0")).unwrap_or_default()
}

impl Values {
    /// The start values of a table (a variable without one starts at 0, false or "").
    pub fn start(info: &FmuInfo) -> Values {
        let slots: Arc<[Slot]> = slots(info).into();
        let mut values = Values {
            reals: Vec::new(),
            integers: Vec::new(),
            booleans: Vec::new(),
            strings: Vec::new(),
            slots,
        };
        for v in &info.variables {
            let base = v.kind.base_type();
            match v.start.clone().filter(|s| s.base_type() == base) {
                Some(s) => values.push(s),
                None => values.push(default_of(base)),
            }
        }
        values
    }

    fn push(&mut self, value: Value) {
        match value {
            Value::Real(x) => self.reals.push(x),
            Value::Integer(i) => self.integers.push(i),
            Value::Boolean(b) => self.booleans.push(b),
            Value::String(s) => self.strings.push(c_string(&s)),
        }
    }

    /// A Real variable's value.
    pub fn real(&self, v: RealVariable) -> f64 {
        self.reals[v.slot]
    }

    /// An Integer (or Enumeration) variable's value.
    pub fn integer(&self, v: IntegerVariable) -> i32 {
        self.integers[v.slot]
    }

    /// A Boolean variable's value.
    pub fn boolean(&self, v: BooleanVariable) -> bool {
        self.booleans[v.slot]
    }

    /// A String variable's value.
    pub fn string(&self, v: StringVariable) -> &str {
        self.strings[v.slot].to_str().unwrap_or("")
    }

    /// The number of variables.
    pub fn len(&self) -> usize {
        self.slots.len()
    }

    /// Whether there are no variables.
    pub fn is_empty(&self) -> bool {
        self.slots.is_empty()
    }

    /// The value of any variable (`None` for a value reference the table does not have).
    pub fn get(&self, vr: ValueReference) -> Option<Value> {
        let slot = self.slots.get(vr.index())?;
        Some(match slot.base {
            BaseType::Real => Value::Real(self.reals[slot.index]),
            BaseType::Integer => Value::Integer(self.integers[slot.index]),
            BaseType::Boolean => Value::Boolean(self.booleans[slot.index]),
            BaseType::String => Value::String(self.string_at(vr)?.to_str().ok()?.to_string()),
        })
    }

    /// A Real variable's value by value reference (`None` if it is not one).
    pub(crate) fn real_at(&self, vr: ValueReference) -> Option<f64> {
        let slot = self.slots.get(vr.index())?;
        (slot.base == BaseType::Real).then(|| self.reals[slot.index])
    }

    /// A String variable's value by value reference, as C reads it.
    pub(crate) fn string_at(&self, vr: ValueReference) -> Option<&CStr> {
        let slot = self.slots.get(vr.index())?;
        (slot.base == BaseType::String).then(|| self.strings[slot.index].as_c_str())
    }

    /// Sets a variable; a value of another type than the variable's is refused (`false`).
    pub fn set(&mut self, vr: ValueReference, value: Value) -> bool {
        let Some(&slot) = self.slots.get(vr.index()) else {
            return false;
        };
        match (slot.base, value) {
            (BaseType::Real, Value::Real(x)) => self.reals[slot.index] = x,
            (BaseType::Integer, Value::Integer(i)) => self.integers[slot.index] = i,
            (BaseType::Boolean, Value::Boolean(b)) => self.booleans[slot.index] = b,
            (BaseType::String, Value::String(s)) => self.strings[slot.index] = c_string(&s),
            _ => return false,
        }
        true
    }

    /// A Real variable's slot, for its input rate.
    pub(crate) fn real_slot(&self, vr: ValueReference) -> Option<usize> {
        let slot = self.slots.get(vr.index())?;
        (slot.base == BaseType::Real).then_some(slot.index)
    }

    /// The end of a step with ramped inputs: each Real moves on by its rate times h, and the
    /// rates are spent (they hold for one step).
    pub(crate) fn ramp(&mut self, rates: &mut InputRates, h: f64) {
        for (x, r) in self.reals.iter_mut().zip(rates.rates.iter_mut()) {
            *x += *r * h;
            *r = 0.0;
        }
    }

    /// The first Real that a ramp over h would carry past the largest finite number: its
    /// value reference, value and rate.
    pub(crate) fn ramp_overflow(
        &self,
        rates: &InputRates,
        h: f64,
    ) -> Option<(ValueReference, f64, f64)> {
        self.slots.iter().enumerate().find_map(|(k, slot)| {
            if slot.base != BaseType::Real {
                return None;
            }
            let (x, r) = (self.reals[slot.index], rates.rates[slot.index]);
            (!(x + r * h).is_finite()).then_some((ValueReference::at(k), x, r))
        })
    }

    /// Values of the table `info` from the arrays of each type (a serialised FMU state), if
    /// their lengths fit the table.
    /// The values of the variables every FMI version declares, by type: the serialised
    /// form, so that an FMU state crosses between a model's FMI 2.0 and FMI 3.0 FMUs (the
    /// variables declared for FMI 3.0 only are at the table's end, and are computed: the
    /// time and event indicators).
    pub(crate) fn portable_parts(&self, info: &FmuInfo) -> (&[f64], &[i32], &[bool], &[CString]) {
        let [r, i, b, s] = portable_counts(info);
        (
            &self.reals[..r],
            &self.integers[..i],
            &self.booleans[..b],
            &self.strings[..s],
        )
    }

    /// Values of the table `info` from the arrays of each type (a serialised FMU state), if
    /// their lengths fit the variables every FMI version declares (the portable form) or
    /// the whole table; the variables of a later version only keep their start values.
    pub(crate) fn from_parts(
        info: &FmuInfo,
        reals: Vec<f64>,
        integers: Vec<i32>,
        booleans: Vec<bool>,
        strings: Vec<String>,
    ) -> Result<Values, String> {
        let mut values = Values::start(info);
        let whole = [
            values.reals.len(),
            values.integers.len(),
            values.booleans.len(),
            values.strings.len(),
        ];
        let portable = portable_counts(info);
        let got = [reals.len(), integers.len(), booleans.len(), strings.len()];
        if got != portable && got != whole {
            return Err(format!(
                "the FMU state holds {got:?} (Real, Integer, Boolean, String) values; this FMU \
                 has {portable:?} (the variables of every FMI version)"
            ));
        }
        values.reals[..got[0]].copy_from_slice(&reals);
        values.integers[..got[1]].copy_from_slice(&integers);
        values.booleans[..got[2]].copy_from_slice(&booleans);
        for (slot, s) in values.strings.iter_mut().zip(&strings) {
            *slot = c_string(s);
        }
        Ok(values)
    }
}

/// The rate at which each Real input changes over the next step (fmi2SetRealInputDerivatives;
/// 0 holds the input), by the Real slot.
#[derive(Clone, Debug, PartialEq)]
pub struct InputRates {
    rates: Vec<f64>,
}

impl InputRates {
    /// No input changing: one rate (0) for each Real variable of the table.
    pub fn hold(info: &FmuInfo) -> InputRates {
        let n = info
            .variables
            .iter()
            .filter(|v| matches!(v.kind, Kind::Real { .. }))
            .count();
        InputRates {
            rates: vec![0.0; n],
        }
    }

    /// The rate of a Real input over the next step (0 if it holds).
    pub fn rate(&self, v: RealVariable) -> f64 {
        self.rates[v.slot]
    }

    /// Whether any input ramps.
    pub fn any(&self) -> bool {
        self.rates.iter().any(|r| *r != 0.0)
    }

    pub(crate) fn set_slot(&mut self, slot: usize, rate: f64) {
        self.rates[slot] = rate;
    }

    pub(crate) fn as_slice(&self) -> &[f64] {
        &self.rates
    }

    /// The rates of the Real variables every FMI version declares (the serialised form).
    pub(crate) fn portable(&self, info: &FmuInfo) -> &[f64] {
        &self.rates[..portable_counts(info)[0]]
    }

    /// The rates from a serialised state: of the portable Reals, or of all (as `Values`).
    pub(crate) fn from_slice(info: &FmuInfo, rates: Vec<f64>) -> Result<InputRates, String> {
        let mut hold = InputRates::hold(info);
        let portable = portable_counts(info)[0];
        if rates.len() != portable && rates.len() != hold.rates.len() {
            return Err(format!(
                "the FMU state holds {} input rates; this FMU has {portable} Real variables \
                 (of every FMI version)",
                rates.len(),
            ));
        }
        hold.rates[..rates.len()].copy_from_slice(&rates);
        Ok(hold)
    }
}
