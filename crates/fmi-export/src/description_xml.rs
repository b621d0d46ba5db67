//! The parts of modelDescription.xml that FMI 2.0 and 3.0 write alike: the units, an
//! enumeration's items, the log categories and the default experiment, from the FmuInfo, and
//! the serialisation with its XML declaration.

use crate::variables::FmuInfo;
use serde::Serialize;

#[derive(Serialize)]
pub(crate) struct UnitDefinitions<'a> {
    #[serde(rename = "Unit")]
    units: Vec<UnitXml<'a>>,
}

#[derive(Serialize)]
pub(crate) struct UnitXml<'a> {
    #[serde(rename = "@name")]
    name: &'a str,
    #[serde(rename = "BaseUnit")]
    base: BaseUnit,
    #[serde(rename = "DisplayUnit")]
    display: Vec<DisplayUnit<'a>>,
}

#[derive(Serialize, Default)]
pub(crate) struct BaseUnit {
    #[serde(rename = "@kg", skip_serializing_if = "is_zero")]
    kg: i8,
    #[serde(rename = "@m", skip_serializing_if = "is_zero")]
    m: i8,
    #[serde(rename = "@s", skip_serializing_if = "is_zero")]
    s: i8,
    #[serde(rename = "@A", skip_serializing_if = "is_zero")]
    a: i8,
    #[serde(rename = "@K", skip_serializing_if = "is_zero")]
    k: i8,
    #[serde(rename = "@mol", skip_serializing_if = "is_zero")]
    mol: i8,
    #[serde(rename = "@cd", skip_serializing_if = "is_zero")]
    cd: i8,
    #[serde(rename = "@rad", skip_serializing_if = "is_zero")]
    rad: i8,
}

pub(crate) fn is_zero(v: &i8) -> bool {
    *v == 0
}

#[derive(Serialize)]
pub(crate) struct DisplayUnit<'a> {
    #[serde(rename = "@name")]
    name: &'a str,
    #[serde(rename = "@factor")]
    factor: f64,
}

#[derive(Serialize)]
pub(crate) struct Item<'a> {
    #[serde(rename = "@name")]
    name: &'a str,
    #[serde(rename = "@value")]
    value: i32,
    #[serde(rename = "@description")]
    description: &'a str,
}

#[derive(Serialize)]
pub(crate) struct LogCategories<'a> {
    #[serde(rename = "Category")]
    categories: Vec<Category<'a>>,
}

#[derive(Serialize)]
pub(crate) struct Category<'a> {
    #[serde(rename = "@name")]
    name: &'a str,
    #[serde(rename = "@description")]
    description: &'a str,
}

#[derive(Serialize)]
pub(crate) struct DefaultExperiment {
    #[serde(rename = "@startTime")]
    start: f64,
    #[serde(rename = "@stopTime")]
    stop: f64,
    #[serde(rename = "@stepSize")]
    step: f64,
}

/// The units of an FMU.
pub(crate) fn unit_definitions(info: &FmuInfo) -> UnitDefinitions<'_> {
    UnitDefinitions {
        units: info
            .units
            .iter()
            .map(|u| UnitXml {
                name: u.name,
                base: BaseUnit {
                    kg: u.base[0],
                    m: u.base[1],
                    s: u.base[2],
                    a: u.base[3],
                    k: u.base[4],
                    mol: u.base[5],
                    cd: u.base[6],
                    rad: u.base[7],
                },
                display: u
                    .display
                    .iter()
                    .map(|&(name, factor)| DisplayUnit { name, factor })
                    .collect(),
            })
            .collect(),
    }
}

/// The items of an enumeration type.
pub(crate) fn items(e: &crate::variables::EnumerationType) -> Vec<Item<'_>> {
    e.items
        .iter()
        .map(|item| Item {
            name: item.name,
            value: item.value,
            description: item.description,
        })
        .collect()
}

/// The log categories of an FMU.
pub(crate) fn log_categories(info: &FmuInfo) -> LogCategories<'_> {
    LogCategories {
        categories: info
            .log_categories
            .iter()
            .map(|&(name, description)| Category { name, description })
            .collect(),
    }
}

/// The default experiment of an FMU.
pub(crate) fn default_experiment(info: &FmuInfo) -> DefaultExperiment {
    DefaultExperiment {
        start: info.default_experiment.start,
        stop: info.default_experiment.stop,
        step: info.default_experiment.step,
    }
}

/// A document with its XML declaration, indented by two spaces.
pub(crate) fn serialize(doc: &impl Serialize) -> String {
    let mut body = String::new();
    let mut ser = quick_xml::se::Serializer::new(&mut body);
    ser.indent(' ', 2);
    doc.serialize(ser)
        .expect("the description holds only strings and numbers");
    format!("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n{body}\n")
}
