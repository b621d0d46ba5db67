//! The table of variables: one list that feeds both the modelDescription and get/set.

use std::fmt;

/// A value reference (fmi2ValueReference): the variable's position in the table, so that get
/// and set find it in constant time. Transparent: an array of fmi2ValueReference is read as an
/// array of these, with no copy.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
#[repr(transparent)]
pub struct ValueReference(pub u32);

impl ValueReference {
    /// The variable's index in `FmuInfo::variables`.
    pub fn index(self) -> usize {
        self.0 as usize
    }

    /// The value reference of the variable at `index` in the table.
    pub fn at(index: usize) -> ValueReference {
        // A table of more than 2^32 variables cannot be described to FMI at all.
        ValueReference(u32::try_from(index).unwrap_or(u32::MAX))
    }
}

impl fmt::Display for ValueReference {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        self.0.fmt(f)
    }
}

/// A variable's causality: what it is to the importer.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Causality {
    /// Set by the importer before initialization (or, if tunable, between steps).
    Parameter,
    /// Computed from the parameters, once, by the model (`Model::initial_values`), and never
    /// set by the importer.
    CalculatedParameter,
    /// Set by the importer at every communication point or event.
    Input,
    /// Computed by the model on request.
    Output,
    /// Computed by the model on request, not for connections: a state derivative (its
    /// `derivative` names the state) or an internal variable.
    Local,
    /// The independent variable, time (FMI 3.0 declares it; its value is the instance's
    /// time).
    Independent,
}

impl Causality {
    /// The causality's name in a modelDescription.
    pub fn name(self) -> &'static str {
        match self {
            Causality::Parameter => "parameter",
            Causality::CalculatedParameter => "calculatedParameter",
            Causality::Input => "input",
            Causality::Output => "output",
            Causality::Local => "local",
            Causality::Independent => "independent",
        }
    }
}

/// How a variable's value is given at initialization, declared, never inferred.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Initial {
    /// The start value is the value (a parameter; a state the importer may start elsewhere).
    Exact,
    /// The start value is a guess the model may change.
    Approx,
    /// The model computes the value; there is no start value.
    Calculated,
}

impl Initial {
    /// The attribute's value in a modelDescription.
    pub fn name(self) -> &'static str {
        match self {
            Initial::Exact => "exact",
            Initial::Approx => "approx",
            Initial::Calculated => "calculated",
        }
    }
}

/// FMI 2.0 variability.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Variability {
    /// Never changes, and cannot be set (a model's constant).
    Constant,
    /// Set before initialization only.
    Fixed,
    /// May change between steps (in Event Mode in Model Exchange).
    Tunable,
    /// Changes only at events (in Co-Simulation: at communication points); Booleans and
    /// Integers that are not parameters.
    Discrete,
    /// Changes continuously in time.
    Continuous,
}

impl Variability {
    /// The variability's name in a modelDescription.
    pub fn name(self) -> &'static str {
        match self {
            Variability::Constant => "constant",
            Variability::Fixed => "fixed",
            Variability::Tunable => "tunable",
            Variability::Discrete => "discrete",
            Variability::Continuous => "continuous",
        }
    }
}

/// The type of a variable, with its type-specific attributes.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Kind {
    /// A Real: its unit and declared range.
    Real {
        /// The unit (one of the FMU's units).
        unit: &'static str,
        /// The unit tools show it in, if not `unit`.
        display_unit: Option<&'static str>,
        /// The smallest value allowed.
        min: Option<f64>,
        /// The largest value allowed.
        max: Option<f64>,
    },
    /// An Integer and its declared range.
    Integer {
        /// The smallest value allowed.
        min: Option<i32>,
        /// The largest value allowed.
        max: Option<i32>,
    },
    /// An enumeration of the given declared type; values are accessed as Integer.
    Enumeration {
        /// The declared enumeration type.
        declared_type: &'static str,
    },
    /// A Boolean.
    Boolean,
    /// A String.
    String,
}

impl Kind {
    /// The FMI base type through which the variable is read and written.
    pub fn base_type(self) -> BaseType {
        match self {
            Kind::Real { .. } => BaseType::Real,
            Kind::Integer { .. } | Kind::Enumeration { .. } => BaseType::Integer,
            Kind::Boolean => BaseType::Boolean,
            Kind::String => BaseType::String,
        }
    }
}

/// The FMI base types this layer serves.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum BaseType {
    /// Real (fmi2Real).
    Real,
    /// Integer (fmi2Integer), Enumerations too.
    Integer,
    /// Boolean (fmi2Boolean).
    Boolean,
    /// String (fmi2String).
    String,
}

impl BaseType {
    /// The base type's name, as in fmi2GetReal.
    pub fn name(self) -> &'static str {
        match self {
            BaseType::Real => "Real",
            BaseType::Integer => "Integer",
            BaseType::Boolean => "Boolean",
            BaseType::String => "String",
        }
    }
}

/// A value of one of the FMI base types (an Enumeration's is its item's Integer value).
#[derive(Clone, Debug, PartialEq)]
pub enum Value {
    /// A Real value.
    Real(f64),
    /// An Integer or Enumeration item value.
    Integer(i32),
    /// A Boolean value.
    Boolean(bool),
    /// A String value.
    String(String),
}

impl Value {
    /// The value's base type.
    pub fn base_type(&self) -> BaseType {
        match self {
            Value::Real(_) => BaseType::Real,
            Value::Integer(_) => BaseType::Integer,
            Value::Boolean(_) => BaseType::Boolean,
            Value::String(_) => BaseType::String,
        }
    }

    /// The value for a message: whole Reals as integers (3, not 3.0), others in Rust's
    /// shortest round-trip form (2.5, 1e300, not 300 digits); strings quoted.
    pub fn shown(&self) -> String {
        match self {
            Value::Real(x) if x.fract() == 0.0 && x.abs() < 1e15 => format!("{x}"),
            Value::Real(x) => format!("{x:?}"),
            Value::Integer(i) => i.to_string(),
            Value::Boolean(b) => b.to_string(),
            Value::String(s) => format!("{s:?}"),
        }
    }
}

/// One scalar variable. Its value reference is its index in the table.
#[derive(Clone, Debug, PartialEq)]
pub struct Variable {
    /// The variable's name, unique in the table.
    pub name: &'static str,
    /// What it is, in a sentence.
    pub description: String,
    /// What it is to the importer.
    pub causality: Causality,
    /// When it may change.
    pub variability: Variability,
    /// Its type and type-specific attributes.
    pub kind: Kind,
    /// The start value, of the variable's base type.
    pub start: Option<Value>,
    /// How the value is given at initialization; `None` writes no attribute (the
    /// standard's default for the causality and variability: inputs, calculated outputs,
    /// derivatives).
    pub initial: Option<Initial>,
    /// For a state derivative: the value reference of its state.
    pub derivative: Option<ValueReference>,
    /// For a continuous state: its magnitude in a typical run, so that a solver's error
    /// control weighs the states alike (FMI 3.0's descriptions declare it; FMI 2.0's do not).
    pub nominal: Option<f64>,
    /// Declared only in FMI 3.0 FMUs (time, the event indicators): such variables stand at
    /// the end of the table, so that FMI 2.0's value references are those of the table.
    pub fmi3_only: bool,
}

impl Variable {
    /// A variable of any causality with no start value, no initial attribute and no
    /// description; the constructors below make the usual ones.
    pub fn new(
        name: &'static str,
        causality: Causality,
        variability: Variability,
        kind: Kind,
    ) -> Variable {
        Variable {
            name,
            description: String::new(),
            causality,
            variability,
            kind,
            start: None,
            initial: None,
            derivative: None,
            nominal: None,
            fmi3_only: false,
        }
    }

    /// A fixed parameter with its exact start value.
    pub fn parameter(name: &'static str, kind: Kind, start: Value) -> Variable {
        Variable {
            start: Some(start),
            initial: Some(Initial::Exact),
            ..Variable::new(name, Causality::Parameter, Variability::Fixed, kind)
        }
    }

    /// An input with its start value: continuous if Real, else discrete.
    pub fn input(name: &'static str, kind: Kind, start: Value) -> Variable {
        let variability = match kind {
            Kind::Real { .. } => Variability::Continuous,
            _ => Variability::Discrete,
        };
        Variable {
            start: Some(start),
            ..Variable::new(name, Causality::Input, variability, kind)
        }
    }

    /// A continuous output the model computes (initial calculated, the default).
    pub fn output(name: &'static str, kind: Kind) -> Variable {
        Variable::new(name, Causality::Output, Variability::Continuous, kind)
    }

    /// A continuous output that is a state: it starts from its exact start value, which the
    /// importer may set.
    pub fn state(name: &'static str, kind: Kind, start: f64) -> Variable {
        Variable {
            start: Some(Value::Real(start)),
            initial: Some(Initial::Exact),
            ..Variable::output(name, kind)
        }
    }

    /// The derivative of the state `of` (Model Exchange).
    pub fn derivative_of(name: &'static str, kind: Kind, of: ValueReference) -> Variable {
        Variable {
            derivative: Some(of),
            ..Variable::new(name, Causality::Local, Variability::Continuous, kind)
        }
    }

    /// The variable with its description.
    #[must_use]
    pub fn described(mut self, description: impl Into<String>) -> Variable {
        self.description = description.into();
        self
    }

    /// The independent variable time \[s\] (FMI 3.0 only).
    pub fn time(unit: &'static str) -> Variable {
        Variable {
            fmi3_only: true,
            ..Variable::new(
                "time",
                Causality::Independent,
                Variability::Continuous,
                Kind::Real {
                    unit,
                    display_unit: None,
                    min: None,
                    max: None,
                },
            )
        }
        .described("Simulation time")
    }

    /// A variable declared only in FMI 3.0 FMUs (an event indicator).
    #[must_use]
    pub fn fmi3_only(mut self) -> Variable {
        self.fmi3_only = true;
        self
    }

    /// The variable with its nominal value (a continuous state).
    #[must_use]
    pub fn with_nominal(mut self, nominal: f64) -> Variable {
        self.nominal = Some(nominal);
        self
    }

    /// The variable with another variability (a tunable parameter, a discrete output).
    #[must_use]
    pub fn with_variability(mut self, variability: Variability) -> Variable {
        self.variability = variability;
        self
    }

    /// Whether `value`, of the variable's base type, lies within its declared range (a
    /// finite Real within min and max, an Integer within them, an Enumeration's item).
    pub fn allows(&self, value: &Value, enumerations: &[EnumerationType]) -> bool {
        match (self.kind, value) {
            (Kind::Real { min, max, .. }, &Value::Real(x)) => {
                x.is_finite() && min.is_none_or(|m| x >= m) && max.is_none_or(|m| x <= m)
            }
            (Kind::Integer { min, max }, &Value::Integer(i)) => {
                min.is_none_or(|m| i >= m) && max.is_none_or(|m| i <= m)
            }
            (Kind::Enumeration { declared_type }, &Value::Integer(i)) => enumerations
                .iter()
                .filter(|e| e.name == declared_type)
                .flat_map(|e| &e.items)
                .any(|item| item.value == i),
            (Kind::Boolean, Value::Boolean(_)) | (Kind::String, Value::String(_)) => true,
            _ => false,
        }
    }

    /// The declared range, in words.
    pub fn range_text(&self, enumerations: &[EnumerationType]) -> String {
        match self.kind {
            Kind::Real { min, max, unit, .. } => match (min, max) {
                (Some(a), Some(b)) => format!("it must lie in [{a:?}, {b:?}] {unit}"),
                (Some(a), None) => format!("it must be >= {a:?} {unit}"),
                (None, Some(b)) => format!("it must be <= {b:?} {unit}"),
                (None, None) => "it must be finite".to_string(),
            },
            Kind::Integer { min, max } => format!(
                "it must be an integer in [{}, {}]",
                min.unwrap_or(i32::MIN),
                max.unwrap_or(i32::MAX)
            ),
            Kind::Enumeration { declared_type } => {
                let items: Vec<String> = enumerations
                    .iter()
                    .filter(|e| e.name == declared_type)
                    .flat_map(|e| e.items.iter().map(|i| format!("{} ({})", i.value, i.name)))
                    .collect();
                format!("it must be one of {}", items.join(", "))
            }
            Kind::Boolean => "it must be true or false".to_string(),
            Kind::String => "it must be a string".to_string(),
        }
    }
}

/// The default experiment: start and stop time and step size \[s\].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Experiment {
    /// The start time \[s\].
    pub start: f64,
    /// The stop time \[s\].
    pub stop: f64,
    /// The communication step size \[s\].
    pub step: f64,
}

/// A declared enumeration type.
#[derive(Clone, Debug, PartialEq)]
pub struct EnumerationType {
    /// The type's name (a variable's `declared_type`).
    pub name: &'static str,
    /// Its items.
    pub items: Vec<EnumerationItem>,
}

/// One item of a declared enumeration type.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EnumerationItem {
    /// The item's name.
    pub name: &'static str,
    /// The item's Integer value.
    pub value: i32,
    /// What the item means.
    pub description: &'static str,
}

/// A unit in SI base units: exponents of kg, m, s, A, K, mol, cd, rad, and display units.
#[derive(Clone, Debug, PartialEq)]
pub struct Unit {
    /// The unit's name, e.g. "N.m".
    pub name: &'static str,
    /// Exponents of kg, m, s, A, K, mol, cd, rad.
    pub base: [i8; 8],
    /// (name, factor) of display units: display value = factor * value.
    pub display: Vec<(&'static str, f64)>,
}

/// What a model declares that it can do: the capability flags of the modelDescription that
/// depend on the model. The layer serves a capability only where it is declared (a call of an
/// undeclared one is refused as not supported). The flags that are facts of the layer itself
/// (no execution tool, no memory callbacks, any number of instances, no asynchronous steps,
/// no need of fmi2CompletedIntegratorStep) are written by `description` as they are.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Capabilities {
    /// fmi2GetFMUstate, fmi2SetFMUstate and fmi2FreeFMUstate.
    pub can_get_and_set_fmu_state: bool,
    /// The serialisation of FMU states.
    pub can_serialize_fmu_state: bool,
    /// fmi2GetDirectionalDerivative.
    pub provides_directional_derivative: bool,
    /// Co-Simulation: fmi2SetRealInputDerivatives (first order).
    pub can_interpolate_inputs: bool,
    /// Co-Simulation: fmi2GetRealOutputDerivatives up to this order (the layer serves 1).
    pub max_output_derivative_order: u32,
    /// Co-Simulation: steps of any size.
    pub can_handle_variable_communication_step_size: bool,
}

/// The fixed facts of an FMU: identity, capabilities and the table of variables.
#[derive(Clone, Debug, PartialEq)]
pub struct FmuInfo {
    /// The modelIdentifier: the library's and the functions' name.
    pub model_identifier: &'static str,
    /// The model's name (modelName).
    pub model_name: String,
    /// What the model is, in a sentence.
    pub description: String,
    /// The model's version.
    pub version: &'static str,
    /// The GUID, which instantiation must be given.
    pub guid: String,
    /// What the model can do.
    pub capabilities: Capabilities,
    /// The tool that generated the FMU, for the modelDescription's generationTool.
    pub generation_tool: String,
    /// The first 8 bytes of this FMU's serialised FMU states: they tell its blobs from other
    /// data (the model identifier and GUID inside tell them from other FMUs').
    pub state_magic: [u8; 8],
    /// The table of variables: value reference k is the k-th.
    pub variables: Vec<Variable>,
    /// The units the variables use.
    pub units: Vec<Unit>,
    /// The declared enumeration types.
    pub enumerations: Vec<EnumerationType>,
    /// (name, description) of the log categories.
    pub log_categories: Vec<(&'static str, &'static str)>,
    /// The default experiment.
    pub default_experiment: Experiment,
    /// For each output: the inputs it depends on directly.
    pub output_dependencies: Vec<(ValueReference, Vec<ValueReference>)>,
    /// For each initial unknown: the knowns (inputs, parameters) its initial value depends
    /// on; `None` for "on all of them".
    pub initial_dependencies: Vec<(ValueReference, Option<Vec<ValueReference>>)>,
    /// The continuous states (Model Exchange), in the model's order; their derivatives are
    /// the variables whose `derivative` names them.
    pub states: Vec<ValueReference>,
    /// For each state derivative: the states and inputs it depends on.
    pub derivative_dependencies: Vec<(ValueReference, Vec<ValueReference>)>,
    /// The number of event indicators (Model Exchange).
    pub event_indicators: usize,
    /// Whether the FMU offers Model Exchange as well as Co-Simulation: set by
    /// [`info_of`](crate::model::info_of) from [`Model::MODEL_EXCHANGE`](crate::model::Model::MODEL_EXCHANGE),
    /// whatever `Model::info` says.
    pub model_exchange: bool,
}

impl FmuInfo {
    /// The value reference of a variable by name.
    pub fn value_reference(&self, name: &str) -> Option<ValueReference> {
        self.variables
            .iter()
            .position(|v| v.name == name)
            .map(ValueReference::at)
    }

    /// The variable behind a value reference, if the table has one.
    pub fn variable(&self, vr: ValueReference) -> Option<&Variable> {
        self.variables.get(vr.index())
    }

    /// The value references of the variables of one causality (a role: the inputs, the
    /// outputs, the parameters, the state derivatives), in table order.
    pub fn with_causality(&self, causality: Causality) -> Vec<ValueReference> {
        (0..self.variables.len())
            .filter(|&k| self.variables[k].causality == causality)
            .map(ValueReference::at)
            .collect()
    }

    /// The derivative of each state, in the order of `states`. A table declares one for
    /// every state (the ModelStructure needs it; a model's tests should check it); a state
    /// without one is left out rather than a panic.
    pub fn derivatives(&self) -> Vec<ValueReference> {
        self.states
            .iter()
            .filter_map(|&s| self.variables.iter().position(|v| v.derivative == Some(s)))
            .map(ValueReference::at)
            .collect()
    }
}

/// A GUID that depends only on its input text: FNV-1a (128-bit) formatted as a UUID.
pub fn stable_guid(text: &str) -> String {
    const OFFSET: u128 = 0x6c62272e07bb014262b821756295c58d;
    const PRIME: u128 = 0x0000000001000000000000000000013B;
    let mut h = OFFSET;
    for b in text.bytes() {
        h ^= u128::from(b);
        h = h.wrapping_mul(PRIME);
    }
    let hex = format!("{h:032x}");
    format!(
        "{{{}-{}-{}-{}-{}}}",
        &hex[0..8],
        &hex[8..12],
        &hex[12..16],
        &hex[16..20],
        &hex[20..32]
    )
}
