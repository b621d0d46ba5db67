//! modelDescription.xml, written from the same table the FMU's get and set use.

use crate::description_xml::{
    DefaultExperiment, Item, LogCategories, UnitDefinitions, default_experiment, items,
    log_categories, serialize, unit_definitions,
};
use crate::variables::{FmuInfo, Initial, Kind, Value, ValueReference};
use serde::Serialize;

#[derive(Serialize)]
#[serde(rename = "fmiModelDescription")]
struct ModelDescription<'a> {
    #[serde(rename = "@fmiVersion")]
    fmi_version: &'a str,
    #[serde(rename = "@modelName")]
    model_name: &'a str,
    #[serde(rename = "@guid")]
    guid: &'a str,
    #[serde(rename = "@description")]
    description: &'a str,
    #[serde(rename = "@version")]
    version: &'a str,
    #[serde(rename = "@generationTool")]
    generation_tool: String,
    #[serde(rename = "@variableNamingConvention")]
    naming: &'a str,
    #[serde(rename = "@numberOfEventIndicators")]
    event_indicators: u32,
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
struct CoSimulation<'a> {
    #[serde(rename = "@modelIdentifier")]
    model_identifier: &'a str,
    #[serde(rename = "@needsExecutionTool")]
    needs_execution_tool: bool,
    #[serde(rename = "@canHandleVariableCommunicationStepSize")]
    variable_step: bool,
    #[serde(rename = "@canInterpolateInputs")]
    interpolate_inputs: bool,
    #[serde(rename = "@maxOutputDerivativeOrder")]
    max_output_derivative_order: u32,
    #[serde(rename = "@canRunAsynchronuously")]
    asynchronous: bool,
    #[serde(rename = "@canBeInstantiatedOnlyOncePerProcess")]
    once_per_process: bool,
    #[serde(rename = "@canNotUseMemoryManagementFunctions")]
    no_memory_functions: bool,
    #[serde(rename = "@canGetAndSetFMUstate")]
    fmu_state: bool,
    #[serde(rename = "@canSerializeFMUstate")]
    serialize: bool,
    #[serde(rename = "@providesDirectionalDerivative")]
    directional_derivative: bool,
}

#[derive(Serialize)]
struct ModelExchange<'a> {
    #[serde(rename = "@modelIdentifier")]
    model_identifier: &'a str,
    #[serde(rename = "@needsExecutionTool")]
    needs_execution_tool: bool,
    #[serde(rename = "@completedIntegratorStepNotNeeded")]
    completed_step_not_needed: bool,
    #[serde(rename = "@canBeInstantiatedOnlyOncePerProcess")]
    once_per_process: bool,
    #[serde(rename = "@canNotUseMemoryManagementFunctions")]
    no_memory_functions: bool,
    #[serde(rename = "@canGetAndSetFMUstate")]
    fmu_state: bool,
    #[serde(rename = "@canSerializeFMUstate")]
    serialize: bool,
    #[serde(rename = "@providesDirectionalDerivative")]
    directional_derivative: bool,
}

#[derive(Serialize)]
struct TypeDefinitions<'a> {
    #[serde(rename = "SimpleType")]
    types: Vec<SimpleType<'a>>,
}

impl TypeDefinitions<'_> {
    fn is_empty(&self) -> bool {
        self.types.is_empty()
    }
}

#[derive(Serialize)]
struct SimpleType<'a> {
    #[serde(rename = "@name")]
    name: &'a str,
    #[serde(rename = "Enumeration")]
    enumeration: EnumerationXml<'a>,
}

#[derive(Serialize)]
struct EnumerationXml<'a> {
    #[serde(rename = "Item")]
    items: Vec<Item<'a>>,
}

#[derive(Serialize)]
struct ModelVariables<'a> {
    #[serde(rename = "ScalarVariable")]
    variables: Vec<ScalarVariable<'a>>,
}

#[derive(Serialize)]
struct ScalarVariable<'a> {
    #[serde(rename = "@name")]
    name: &'a str,
    #[serde(rename = "@valueReference")]
    value_reference: usize,
    #[serde(rename = "@description")]
    description: &'a str,
    #[serde(rename = "@causality")]
    causality: &'a str,
    #[serde(rename = "@variability")]
    variability: &'a str,
    #[serde(rename = "@initial", skip_serializing_if = "Option::is_none")]
    initial: Option<&'a str>,
    #[serde(rename = "$value")]
    kind: KindXml<'a>,
}

#[derive(Serialize)]
enum KindXml<'a> {
    Real {
        #[serde(rename = "@unit")]
        unit: &'a str,
        #[serde(rename = "@displayUnit", skip_serializing_if = "Option::is_none")]
        display_unit: Option<&'a str>,
        #[serde(rename = "@derivative", skip_serializing_if = "Option::is_none")]
        derivative: Option<usize>,
        #[serde(rename = "@min", skip_serializing_if = "Option::is_none")]
        min: Option<f64>,
        #[serde(rename = "@max", skip_serializing_if = "Option::is_none")]
        max: Option<f64>,
        #[serde(rename = "@start", skip_serializing_if = "Option::is_none")]
        start: Option<f64>,
    },
    Integer {
        #[serde(rename = "@min", skip_serializing_if = "Option::is_none")]
        min: Option<i32>,
        #[serde(rename = "@max", skip_serializing_if = "Option::is_none")]
        max: Option<i32>,
        #[serde(rename = "@start", skip_serializing_if = "Option::is_none")]
        start: Option<i32>,
    },
    Enumeration {
        #[serde(rename = "@declaredType")]
        declared_type: &'a str,
        #[serde(rename = "@start", skip_serializing_if = "Option::is_none")]
        start: Option<i32>,
    },
    Boolean {
        #[serde(rename = "@start", skip_serializing_if = "Option::is_none")]
        start: Option<bool>,
    },
    String {
        #[serde(rename = "@start", skip_serializing_if = "Option::is_none")]
        start: Option<&'a str>,
    },
}

#[derive(Serialize)]
struct ModelStructure {
    #[serde(rename = "Outputs")]
    outputs: Unknowns,
    #[serde(rename = "Derivatives", skip_serializing_if = "Unknowns::is_empty")]
    derivatives: Unknowns,
    #[serde(rename = "InitialUnknowns")]
    initial_unknowns: Unknowns,
}

#[derive(Serialize)]
struct Unknowns {
    #[serde(rename = "Unknown")]
    unknowns: Vec<Unknown>,
}

impl Unknowns {
    fn is_empty(&self) -> bool {
        self.unknowns.is_empty()
    }
}

#[derive(Serialize)]
struct Unknown {
    #[serde(rename = "@index")]
    index: usize,
    #[serde(rename = "@dependencies", skip_serializing_if = "Option::is_none")]
    dependencies: Option<String>,
}

/// ModelStructure refers to variables by their 1-based position in ModelVariables; no
/// dependency list means "depends on all knowns".
fn unknowns<'a>(
    list: impl IntoIterator<Item = (ValueReference, Option<&'a Vec<ValueReference>>)>,
) -> Unknowns {
    Unknowns {
        unknowns: list
            .into_iter()
            .map(|(vr, deps)| Unknown {
                index: vr.index() + 1,
                dependencies: deps.map(|deps| {
                    deps.iter()
                        .map(|d| (d.index() + 1).to_string())
                        .collect::<Vec<_>>()
                        .join(" ")
                }),
            })
            .collect(),
    }
}

/// An Integer or Enumeration start value.
fn integer(start: &Option<Value>) -> Option<i32> {
    match start {
        Some(Value::Integer(i)) => Some(*i),
        _ => None,
    }
}

/// The modelDescription.xml of an FMU, with its XML declaration.
pub fn model_description(info: &FmuInfo) -> String {
    let variables = info
        .variables
        .iter()
        .enumerate()
        // FMI 3.0's own variables stand at the end of the table.
        .filter(|(_, v)| !v.fmi3_only)
        .map(|(vr, v)| ScalarVariable {
            name: v.name,
            value_reference: vr,
            description: &v.description,
            causality: v.causality.name(),
            variability: v.variability.name(),
            initial: v.initial.map(Initial::name),
            kind: match (v.kind, &v.start) {
                (
                    Kind::Real {
                        unit,
                        display_unit,
                        min,
                        max,
                    },
                    start,
                ) => KindXml::Real {
                    unit,
                    display_unit,
                    derivative: v.derivative.map(|s| s.index() + 1),
                    min,
                    max,
                    start: match start {
                        Some(Value::Real(x)) => Some(*x),
                        _ => None,
                    },
                },
                (Kind::Integer { min, max }, start) => KindXml::Integer {
                    min,
                    max,
                    start: integer(start),
                },
                (Kind::Enumeration { declared_type }, start) => KindXml::Enumeration {
                    declared_type,
                    start: integer(start),
                },
                (Kind::Boolean, start) => KindXml::Boolean {
                    start: match start {
                        Some(Value::Boolean(b)) => Some(*b),
                        _ => None,
                    },
                },
                (Kind::String, start) => KindXml::String {
                    start: match start {
                        Some(Value::String(s)) => Some(s.as_str()),
                        _ => None,
                    },
                },
            },
        })
        .collect();
    let caps = info.capabilities;
    let md = ModelDescription {
        fmi_version: "2.0",
        model_name: &info.model_name,
        guid: &info.guid,
        description: &info.description,
        version: info.version,
        generation_tool: info.generation_tool.clone(),
        naming: "flat",
        event_indicators: info.event_indicators as u32,
        model_exchange: info.model_exchange.then_some(ModelExchange {
            model_identifier: info.model_identifier,
            needs_execution_tool: false,
            completed_step_not_needed: true,
            once_per_process: false,
            no_memory_functions: true,
            fmu_state: caps.can_get_and_set_fmu_state,
            serialize: caps.can_serialize_fmu_state,
            directional_derivative: caps.provides_directional_derivative,
        }),
        co_simulation: CoSimulation {
            model_identifier: info.model_identifier,
            needs_execution_tool: false,
            variable_step: caps.can_handle_variable_communication_step_size,
            interpolate_inputs: caps.can_interpolate_inputs,
            max_output_derivative_order: caps.max_output_derivative_order.min(1),
            asynchronous: false,
            once_per_process: false,
            no_memory_functions: true,
            fmu_state: caps.can_get_and_set_fmu_state,
            serialize: caps.can_serialize_fmu_state,
            directional_derivative: caps.provides_directional_derivative,
        },
        units: unit_definitions(info),
        types: TypeDefinitions {
            types: info
                .enumerations
                .iter()
                .map(|e| SimpleType {
                    name: e.name,
                    enumeration: EnumerationXml { items: items(e) },
                })
                .collect(),
        },
        log_categories: log_categories(info),
        default_experiment: default_experiment(info),
        variables: ModelVariables { variables },
        structure: ModelStructure {
            outputs: unknowns(info.output_dependencies.iter().map(|(v, d)| (*v, Some(d)))),
            derivatives: unknowns(
                info.derivative_dependencies
                    .iter()
                    .map(|(v, d)| (*v, Some(d))),
            ),
            initial_unknowns: unknowns(
                info.initial_dependencies
                    .iter()
                    .map(|(v, d)| (*v, d.as_ref())),
            ),
        },
    };
    serialize(&md)
}
