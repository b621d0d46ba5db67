//! The table of variables: one list that feeds both the modelDescription and get/set.

/// FMI 2.0 causality.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Causality {
    Parameter,
    Input,
    Output,
    /// A state derivative (Model Exchange).
    Local,
}

impl Causality {
    pub fn name(self) -> &'static str {
        match self {
            Causality::Parameter => "parameter",
            Causality::Input => "input",
            Causality::Output => "output",
            Causality::Local => "local",
        }
    }
}

/// FMI 2.0 variability.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Variability {
    Fixed,
    Tunable,
    Continuous,
}

impl Variability {
    pub fn name(self) -> &'static str {
        match self {
            Variability::Fixed => "fixed",
            Variability::Tunable => "tunable",
            Variability::Continuous => "continuous",
        }
    }
}

/// The type of a variable, with its type-specific attributes.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Kind {
    Real {
        unit: &'static str,
        display_unit: Option<&'static str>,
        min: Option<f64>,
        max: Option<f64>,
    },
    Integer {
        min: Option<i32>,
        max: Option<i32>,
    },
    /// An enumeration of the given declared type; values are accessed as Integer.
    Enumeration {
        declared_type: &'static str,
    },
}

impl Kind {
    /// The FMI base type through which the variable is read and written.
    pub fn base_type(self) -> BaseType {
        match self {
            Kind::Real { .. } => BaseType::Real,
            Kind::Integer { .. } | Kind::Enumeration { .. } => BaseType::Integer,
        }
    }
}

/// The FMI base types this layer serves.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum BaseType {
    Real,
    Integer,
}

impl BaseType {
    pub fn name(self) -> &'static str {
        match self {
            BaseType::Real => "Real",
            BaseType::Integer => "Integer",
        }
    }
}

/// One scalar variable. Its value reference is its index in the table, so that get and set
/// find it in constant time.
#[derive(Clone, Debug, PartialEq)]
pub struct Variable {
    pub name: &'static str,
    pub description: String,
    pub causality: Causality,
    pub variability: Variability,
    pub kind: Kind,
    /// The start value (Integer and Enumeration values are exact in f64). An output with a
    /// start value is a continuous state whose initial value may be set (initial="exact").
    pub start: Option<f64>,
    /// For a state derivative: the value reference of its state.
    pub derivative: Option<usize>,
}

impl Variable {
    /// Whether `value` lies within the variable's declared min and max.
    pub fn in_bounds(&self, value: f64) -> bool {
        match self.kind {
            Kind::Real { min, max, .. } => {
                value.is_finite()
                    && min.is_none_or(|m| value >= m)
                    && max.is_none_or(|m| value <= m)
            }
            Kind::Integer { min, max } => {
                min.is_none_or(|m| value >= f64::from(m))
                    && max.is_none_or(|m| value <= f64::from(m))
            }
            Kind::Enumeration { .. } => true,
        }
    }
}

/// A declared enumeration type.
#[derive(Clone, Debug, PartialEq)]
pub struct EnumerationType {
    pub name: &'static str,
    /// (name, value, description) of each item.
    pub items: Vec<(&'static str, i32, &'static str)>,
}

/// A unit in SI base units: exponents of kg, m, s, A, K, mol, cd, rad, and display units.
#[derive(Clone, Debug, PartialEq)]
pub struct Unit {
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
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Capabilities {
    pub can_get_and_set_fmu_state: bool,
    pub can_serialize_fmu_state: bool,
    pub provides_directional_derivative: bool,
    /// Co-Simulation: fmi2SetRealInputDerivatives (first order).
    pub can_interpolate_inputs: bool,
    /// Co-Simulation: fmi2GetRealOutputDerivatives up to this order (the layer serves 1).
    pub max_output_derivative_order: u32,
    pub can_handle_variable_communication_step_size: bool,
}

/// The fixed facts of an FMU: identity, capabilities and the table of variables.
#[derive(Clone, Debug, PartialEq)]
pub struct FmuInfo {
    pub model_identifier: &'static str,
    pub model_name: String,
    pub description: String,
    pub version: &'static str,
    pub guid: String,
    pub capabilities: Capabilities,
    /// The tool that generated the FMU, for the modelDescription's generationTool.
    pub generation_tool: String,
    /// The first 8 bytes of this FMU's serialised FMU states: they tell its blobs from other
    /// data (the model identifier and GUID inside tell them from other FMUs').
    pub state_magic: [u8; 8],
    pub variables: Vec<Variable>,
    pub units: Vec<Unit>,
    pub enumerations: Vec<EnumerationType>,
    /// (name, description) of the log categories.
    pub log_categories: Vec<(&'static str, &'static str)>,
    /// (start, stop, step) of the default experiment.
    pub default_experiment: (f64, f64, f64),
    /// For each output (by value reference): the inputs it depends on directly.
    pub output_dependencies: Vec<(usize, Vec<usize>)>,
    /// For each initial unknown: the knowns (inputs, parameters) its initial value depends
    /// on; `None` for "on all of them".
    pub initial_dependencies: Vec<(usize, Option<Vec<usize>>)>,
    /// The continuous states (Model Exchange), by value reference, in the model's order; their
    /// derivatives are the variables whose `derivative` names them.
    pub states: Vec<usize>,
    /// For each state derivative: the states and inputs it depends on.
    pub derivative_dependencies: Vec<(usize, Vec<usize>)>,
}

impl FmuInfo {
    /// The value reference of a variable by name.
    pub fn value_reference(&self, name: &str) -> Option<usize> {
        self.variables.iter().position(|v| v.name == name)
    }

    /// The value reference of the derivative of each state, in the order of `states`. A
    /// table declares one for every state (the ModelStructure needs it; a model's tests
    /// should check it); a state without one is left out rather than a panic.
    pub fn derivatives(&self) -> Vec<usize> {
        self.states
            .iter()
            .filter_map(|&s| self.variables.iter().position(|v| v.derivative == Some(s)))
            .collect()
    }

    /// The start values of all variables, indexed by value reference (0 where none).
    pub fn start_values(&self) -> Vec<f64> {
        self.variables
            .iter()
            .map(|v| v.start.unwrap_or(0.0))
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
