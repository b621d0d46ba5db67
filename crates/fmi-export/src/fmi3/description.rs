//! FMI 3.0's modelDescription.xml and terminalsAndIcons.xml, written from the same table
//! the FMU's get and set use (and FMI 2.0's description): Float64, Int32, Enumerations,
//! Boolean and String variables, time as the independent variable, the event indicators and
//! the continuous states' nominals, which FMI 2.0's description has not.

use crate::description_xml::{
    DefaultExperiment, Item, LogCategories, UnitDefinitions, default_experiment, items,
    log_categories, serialize, unit_definitions,
};
use crate::variables::{Causality, FmuInfo, Initial, Kind, Value, ValueReference};
use serde::Serialize;

#[derive(Serialize)]
#[serde(rename = "fmiModelDescription")]
struct ModelDescription<'a> {
    #[serde(rename = "@fmiVersion")]
    fmi_version: &'a str,
    #[serde(rename = "@modelName")]
    model_name: &'a str,
    #[serde(rename = "@instantiationToken")]
    token: &'a str,
    #[serde(rename = "@description")]
    description: &'a str,
    #[serde(rename = "@version")]
    version: &'a str,
    #[serde(rename = "@generationTool")]
    generation_tool: &'a str,
    #[serde(rename = "@variableNamingConvention")]
    naming: &'a str,
    #[serde(rename = "ModelExchange", skip_serializing_if = "Option::is_none")]
    model_exchange: Option<ModelExchange<'a>>,
    #[serde(rename = "CoSimulation")]
    co_simulation: CoSimulation<'a>,
    #[serde(rename = "UnitDefinitions")]
    units: UnitDefinitions<'a>,
    #[serde(
        rename = "TypeDefinitions",
        skip_serializing_if = "TypeDefinitions::is_empty"
    )]
    types: TypeDefinitions<'a>,
    #[serde(rename = "LogCategories")]
    log_categories: LogCategories<'a>,
    #[serde(rename = "DefaultExperiment")]
    default_experiment: DefaultExperiment,
    #[serde(rename = "ModelVariables")]
    variables: ModelVariables<'a>,
    #[serde(rename = "ModelStructure")]
    structure: ModelStructure,
}

#[derive(Serialize)]
struct ModelExchange<'a> {
    #[serde(rename = "@modelIdentifier")]
    model_identifier: &'a str,
    #[serde(rename = "@canGetAndSetFMUState")]
    fmu_state: bool,
    #[serde(rename = "@canSerializeFMUState")]
    serialize: bool,
    #[serde(rename = "@providesDirectionalDerivatives")]
    directional: bool,
    #[serde(rename = "@providesAdjointDerivatives")]
    adjoint: bool,
    #[serde(rename = "@needsCompletedIntegratorStep")]
    needs_completed_integrator_step: bool,
}

#[derive(Serialize)]
struct CoSimulation<'a> {
    #[serde(rename = "@modelIdentifier")]
    model_identifier: &'a str,
    #[serde(rename = "@canGetAndSetFMUState")]
    fmu_state: bool,
    #[serde(rename = "@canSerializeFMUState")]
    serialize: bool,
    #[serde(rename = "@providesDirectionalDerivatives")]
    directional: bool,
    #[serde(rename = "@providesAdjointDerivatives")]
    adjoint: bool,
    #[serde(rename = "@canHandleVariableCommunicationStepSize")]
    variable_step: bool,
    #[serde(
        rename = "@fixedInternalStepSize",
        skip_serializing_if = "Option::is_none"
    )]
    fixed_internal_step: Option<f64>,
    #[serde(rename = "@maxOutputDerivativeOrder")]
    max_output_derivative_order: u32,
    #[serde(rename = "@hasEventMode")]
    has_event_mode: bool,
    #[serde(rename = "@mightReturnEarlyFromDoStep")]
    might_return_early: bool,
    #[serde(rename = "@canReturnEarlyAfterIntermediateUpdate")]
    early_after_intermediate_update: bool,
    #[serde(rename = "@providesIntermediateUpdate")]
    intermediate_update: bool,
}

#[derive(Serialize)]
struct TypeDefinitions<'a> {
    #[serde(rename = "EnumerationType")]
    types: Vec<EnumerationType<'a>>,
}

impl TypeDefinitions<'_> {
    fn is_empty(&self) -> bool {
        self.types.is_empty()
    }
}

#[derive(Serialize)]
struct EnumerationType<'a> {
    #[serde(rename = "@name")]
    name: &'a str,
    #[serde(rename = "Item")]
    items: Vec<Item<'a>>,
}

#[derive(Serialize)]
struct ModelVariables<'a> {
    #[serde(rename = "$value")]
    variables: Vec<VariableXml<'a>>,
}

/// The attributes every variable element has.
#[derive(Serialize)]
struct Common<'a> {
    #[serde(rename = "@name")]
    name: &'a str,
    #[serde(rename = "@valueReference")]
    value_reference: usize,
    #[serde(rename = "@description", skip_serializing_if = "str::is_empty")]
    description: &'a str,
    #[serde(rename = "@causality")]
    causality: &'a str,
    #[serde(rename = "@variability")]
    variability: &'a str,
    #[serde(rename = "@initial", skip_serializing_if = "Option::is_none")]
    initial: Option<&'a str>,
}

#[derive(Serialize)]
enum VariableXml<'a> {
    Float64 {
        #[serde(flatten)]
        common: Common<'a>,
        #[serde(rename = "@unit")]
        unit: &'a str,
        #[serde(rename = "@displayUnit", skip_serializing_if = "Option::is_none")]
        display_unit: Option<&'a str>,
        #[serde(rename = "@min", skip_serializing_if = "Option::is_none")]
        min: Option<f64>,
        #[serde(rename = "@max", skip_serializing_if = "Option::is_none")]
        max: Option<f64>,
        #[serde(rename = "@nominal", skip_serializing_if = "Option::is_none")]
        nominal: Option<f64>,
        #[serde(rename = "@start", skip_serializing_if = "Option::is_none")]
        start: Option<f64>,
        #[serde(rename = "@derivative", skip_serializing_if = "Option::is_none")]
        derivative: Option<usize>,
    },
    Int32 {
        #[serde(flatten)]
        common: Common<'a>,
        #[serde(rename = "@min", skip_serializing_if = "Option::is_none")]
        min: Option<i32>,
        #[serde(rename = "@max", skip_serializing_if = "Option::is_none")]
        max: Option<i32>,
        #[serde(rename = "@start", skip_serializing_if = "Option::is_none")]
        start: Option<i32>,
    },
    Enumeration {
        #[serde(flatten)]
        common: Common<'a>,
        #[serde(rename = "@declaredType")]
        declared_type: &'a str,
        #[serde(rename = "@start", skip_serializing_if = "Option::is_none")]
        start: Option<i32>,
    },
    Boolean {
        #[serde(flatten)]
        common: Common<'a>,
        #[serde(rename = "@start", skip_serializing_if = "Option::is_none")]
        start: Option<bool>,
    },
    String {
        #[serde(flatten)]
        common: Common<'a>,
        /// FMI 3.0 gives a String's start as a child element.
        #[serde(rename = "Start", skip_serializing_if = "Option::is_none")]
        start: Option<StringStart<'a>>,
    },
}

#[derive(Serialize)]
struct StringStart<'a> {
    #[serde(rename = "@value")]
    value: &'a str,
}

#[derive(Serialize)]
struct ModelStructure {
    #[serde(rename = "$value")]
    unknowns: Vec<Unknown>,
}

/// One element of ModelStructure, named by its kind.
#[derive(Serialize)]
#[allow(clippy::enum_variant_names)] // FMI 3.0's element names
enum Unknown {
    Output(Dependencies),
    ContinuousStateDerivative(Dependencies),
    InitialUnknown(Dependencies),
    EventIndicator(Dependencies),
}

#[derive(Serialize)]
struct Dependencies {
    #[serde(rename = "@valueReference")]
    value_reference: u32,
    /// Value references (FMI 2.0 gave indices); no list means "depends on all knowns".
    #[serde(rename = "@dependencies", skip_serializing_if = "Option::is_none")]
    dependencies: Option<String>,
}

fn dependencies(vr: ValueReference, deps: Option<&Vec<ValueReference>>) -> Dependencies {
    Dependencies {
        value_reference: vr.0,
        dependencies: deps.map(|deps| {
            deps.iter()
                .map(|d| d.0.to_string())
                .collect::<Vec<_>>()
                .join(" ")
        }),
    }
}

/// An Int32 or Enumeration start value.
fn integer(start: &Option<Value>) -> Option<i32> {
    match start {
        Some(Value::Integer(i)) => Some(*i),
        _ => None,
    }
}

fn variable<'a>(vr: usize, v: &'a crate::variables::Variable) -> VariableXml<'a> {
    let common = Common {
        name: v.name,
        value_reference: vr,
        description: &v.description,
        causality: v.causality.name(),
        variability: v.variability.name(),
        initial: v.initial.map(Initial::name),
    };
    match (v.kind, &v.start) {
        (
            Kind::Real {
                unit,
                display_unit,
                min,
                max,
            },
            start,
        ) => VariableXml::Float64 {
            common,
            unit,
            display_unit,
            min,
            max,
            nominal: v.nominal,
            start: match start {
                Some(Value::Real(x)) => Some(*x),
                _ => None,
            },
            derivative: v.derivative.map(ValueReference::index),
        },
        (Kind::Integer { min, max }, start) => VariableXml::Int32 {
            common,
            min,
            max,
            start: integer(start),
        },
        (Kind::Enumeration { declared_type }, start) => VariableXml::Enumeration {
            common,
            declared_type,
            start: integer(start),
        },
        (Kind::Boolean, start) => VariableXml::Boolean {
            common,
            start: match start {
                Some(Value::Boolean(b)) => Some(*b),
                _ => None,
            },
        },
        (Kind::String, start) => VariableXml::String {
            common,
            start: match start {
                Some(Value::String(s)) => Some(StringStart { value: s }),
                _ => None,
            },
        },
    }
}

/// The FMI 3.0 modelDescription.xml of an FMU, with its XML declaration. Its instantiation
/// token is the FMI 2.0 description's GUID: one build, one identity, and the FMU states of
/// both versions are the same blobs.
pub fn model_description(info: &FmuInfo) -> String {
    let caps = info.capabilities;
    let variables = info
        .variables
        .iter()
        .enumerate()
        .map(|(vr, v)| variable(vr, v))
        .collect();
    let mut unknowns: Vec<Unknown> = info
        .output_dependencies
        .iter()
        .map(|(v, d)| Unknown::Output(dependencies(*v, Some(d))))
        .collect();
    unknowns.extend(
        info.derivative_dependencies
            .iter()
            .map(|(v, d)| Unknown::ContinuousStateDerivative(dependencies(*v, Some(d)))),
    );
    unknowns.extend(
        info.initial_dependencies
            .iter()
            .map(|(v, d)| Unknown::InitialUnknown(dependencies(*v, d.as_ref()))),
    );
    unknowns.extend(
        info.variables
            .iter()
            .enumerate()
            .filter(|(_, v)| v.fmi3_only && v.causality == Causality::Local)
            .map(|(vr, _)| Unknown::EventIndicator(dependencies(ValueReference(vr as u32), None))),
    );
    let md = ModelDescription {
        fmi_version: "3.0",
        model_name: &info.model_name,
        token: &info.guid,
        description: &info.description,
        version: info.version,
        generation_tool: &info.generation_tool,
        naming: "flat",
        model_exchange: info.model_exchange.then_some(ModelExchange {
            model_identifier: info.model_identifier,
            fmu_state: caps.can_get_and_set_fmu_state,
            serialize: caps.can_serialize_fmu_state,
            directional: caps.provides_directional_derivative,
            adjoint: caps.provides_directional_derivative,
            needs_completed_integrator_step: false,
        }),
        co_simulation: CoSimulation {
            model_identifier: info.model_identifier,
            fmu_state: caps.can_get_and_set_fmu_state,
            serialize: caps.can_serialize_fmu_state,
            directional: caps.provides_directional_derivative,
            adjoint: caps.provides_directional_derivative,
            variable_step: caps.can_handle_variable_communication_step_size,
            fixed_internal_step: None,
            max_output_derivative_order: caps.max_output_derivative_order.min(1),
            has_event_mode: true,
            might_return_early: true,
            early_after_intermediate_update: false,
            intermediate_update: false,
        },
        units: unit_definitions(info),
        types: TypeDefinitions {
            types: info
                .enumerations
                .iter()
                .map(|e| EnumerationType {
                    name: e.name,
                    items: items(e),
                })
                .collect(),
        },
        log_categories: log_categories(info),
        default_experiment: default_experiment(info),
        variables: ModelVariables { variables },
        structure: ModelStructure { unknowns },
    };
    serialize(&md)
}

/// A terminal: a named group of variables that tools connect to a matching terminal of
/// another FMU in one step, member by member.
#[derive(Clone, Debug, PartialEq)]
pub struct Terminal {
    /// The terminal's name.
    pub name: &'static str,
    /// What it is, shared by the terminals that match (e.g. a plug's and its socket's).
    pub kind: &'static str,
    /// What it is, in a sentence.
    pub description: &'static str,
    /// (variable name, member name): members of the same name connect.
    pub members: Vec<(&'static str, &'static str)>,
}

#[derive(Serialize)]
#[serde(rename = "fmiTerminalsAndIcons")]
struct TerminalsAndIcons<'a> {
    #[serde(rename = "@fmiVersion")]
    fmi_version: &'a str,
    #[serde(rename = "Terminals")]
    terminals: Terminals<'a>,
}

#[derive(Serialize)]
struct Terminals<'a> {
    #[serde(rename = "Terminal")]
    terminals: Vec<TerminalXml<'a>>,
}

#[derive(Serialize)]
struct TerminalXml<'a> {
    #[serde(rename = "@name")]
    name: &'a str,
    #[serde(rename = "@matchingRule")]
    matching_rule: &'a str,
    #[serde(rename = "@terminalKind")]
    kind: &'a str,
    #[serde(rename = "@description")]
    description: &'a str,
    #[serde(rename = "TerminalMemberVariable")]
    members: Vec<Member<'a>>,
}

#[derive(Serialize)]
struct Member<'a> {
    #[serde(rename = "@variableName")]
    variable: &'a str,
    #[serde(rename = "@memberName")]
    member: &'a str,
    #[serde(rename = "@variableKind")]
    kind: &'a str,
}

/// A terminal's member that names no variable of the FMU.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct UnknownMember {
    /// The terminal.
    pub terminal: &'static str,
    /// The FMU's model identifier.
    pub model: &'static str,
    /// The variable it names.
    pub variable: &'static str,
}

impl std::fmt::Display for UnknownMember {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "terminal {}: {} has no variable {}",
            self.terminal, self.model, self.variable
        )
    }
}

impl std::error::Error for UnknownMember {}

/// terminalsAndIcons/terminalsAndIcons.xml for the terminals of an FMU (matched as plugs:
/// members of the same name connect; every variable must be one of the table's).
pub fn terminals_and_icons(
    info: &FmuInfo,
    terminals: &[Terminal],
) -> Result<String, UnknownMember> {
    for t in terminals {
        if let Some(&(variable, _)) = t
            .members
            .iter()
            .find(|(v, _)| info.value_reference(v).is_none())
        {
            return Err(UnknownMember {
                terminal: t.name,
                model: info.model_identifier,
                variable,
            });
        }
    }
    let doc = TerminalsAndIcons {
        fmi_version: "3.0",
        terminals: Terminals {
            terminals: terminals
                .iter()
                .map(|t| TerminalXml {
                    name: t.name,
                    matching_rule: "plug",
                    kind: t.kind,
                    description: t.description,
                    members: t
                        .members
                        .iter()
                        .map(|&(variable, member)| Member {
                            variable,
                            member,
                            kind: "signal",
                        })
                        .collect(),
                })
                .collect(),
        },
    };
    Ok(serialize(&doc))
}
