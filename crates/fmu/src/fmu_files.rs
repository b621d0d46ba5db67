//! The eight FMUs by identifier, and the files of their archives that the code writes: the
//! modelDescription.xml of each FMI version and FMI 3.0's terminalsAndIcons.xml. `ewb-fmu`
//! and the packager (`ewb-pack`) both ask here, so that an identifier means one thing.
//!
//! Every function is `#[inline]`, so that it is compiled into the tools that call it and not
//! into this crate's own code, which the FMU libraries link: with them the libraries are
//! byte for byte what they were before this module existed (checked with ./build_fmu.sh).

use crate::ModelId;

/// The vehicle FMU's identifier.
pub const VEHICLE: &str = "QuarterVehicle";

/// The FMI versions the FMUs are built for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FmiVersion {
    V2,
    V3,
}

/// Every FMU's identifier: the seven brakes in the catalog's order, then the vehicle.
#[inline]
pub fn identifiers() -> Vec<&'static str> {
    ModelId::ALL
        .iter()
        .map(|m| m.name())
        .chain([VEHICLE])
        .collect()
}

/// A brake's model, or the vehicle (`None`), by identifier; the error names the allowed ones.
#[inline]
fn model_of(id: &str) -> Result<Option<ModelId>, String> {
    if id == VEHICLE {
        return Ok(None);
    }
    ModelId::parse(id)
        .map(Some)
        .map_err(|e| format!("{e}, or {VEHICLE}"))
}

/// One FMU's modelDescription.xml.
#[inline]
pub fn model_description(id: &str, version: FmiVersion) -> Result<String, String> {
    Ok(match (model_of(id)?, version) {
        (None, FmiVersion::V2) => crate::vehicle_fmu::model_description(),
        (None, FmiVersion::V3) => crate::vehicle_fmu::model_description3(),
        (Some(m), FmiVersion::V2) => crate::brake_fmu::model_description(m),
        (Some(m), FmiVersion::V3) => crate::brake_fmu::model_description3(m),
    })
}

/// One FMI 3.0 FMU's terminalsAndIcons.xml.
#[inline]
pub fn terminals_and_icons(id: &str) -> Result<String, String> {
    match model_of(id)? {
        None => crate::vehicle_fmu::terminals_and_icons(),
        Some(m) => crate::brake_fmu::terminals_and_icons(m),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_identifier_has_both_descriptions_and_terminals() {
        let ids = identifiers();
        assert_eq!(ids.len(), 8);
        for id in ids {
            for v in [FmiVersion::V2, FmiVersion::V3] {
                let xml = model_description(id, v).unwrap();
                assert!(
                    xml.contains(&format!("modelIdentifier=\"{id}\"")),
                    "{id} {v:?}"
                );
            }
            assert!(terminals_and_icons(id).unwrap().contains("<Terminal "));
        }
    }

    #[test]
    fn an_unknown_identifier_names_the_allowed_ones() {
        let e = model_description("EwbRom9", FmiVersion::V2).unwrap_err();
        assert!(e.contains("EwbRom9") && e.contains(VEHICLE), "{e}");
    }
}
