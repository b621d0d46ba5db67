//! The FMI export crate's example FMUs (`fmi_export::examples`: Dahlquist, BouncingBall),
//! packed for the host platform with the checks of the brakes' archives: the exports and the
//! layout. Their modelDescription is written by `fmi-export` from the model itself.

use crate::archive::{self, Entry};
use crate::versions::{Layout, Target};
use crate::{Packed, binary, check_exports, read};
use ewb::fmu_files::FmiVersion;
use fmi_export::examples::{BouncingBall, Dahlquist};
use fmi_export::model::{Model, info_of};
use std::collections::BTreeSet;
use std::path::Path;

/// The examples' model identifiers.
pub const EXAMPLES: [&str; 2] = ["Dahlquist", "BouncingBall"];

fn description<M: Model>(version: FmiVersion) -> String {
    let info = info_of::<M>();
    match version {
        FmiVersion::V2 => fmi_export::fmi2::description::model_description(&info),
        FmiVersion::V3 => fmi_export::fmi3::description::model_description(&info),
    }
}

/// Packs `<out>/<ID>.fmu` for each example from the libraries cargo built in `libraries`
/// (`cargo build -p fmi-export --examples`) for the reference platform, x86_64-linux.
pub fn pack_examples(layout: &Layout, libraries: &Path, out: &Path) -> Result<Vec<Packed>, String> {
    let (target, folder) = layout.reference();
    debug_assert_eq!(target, Target::X86_64Linux);
    if out.exists() {
        std::fs::remove_dir_all(out).map_err(|e| format!("cannot empty {}: {e}", out.display()))?;
    }
    std::fs::create_dir_all(out).map_err(|e| format!("cannot create {}: {e}", out.display()))?;
    EXAMPLES
        .iter()
        .map(|&id| {
            let xml = match id {
                "Dahlquist" => description::<Dahlquist>(layout.version),
                _ => description::<BouncingBall>(layout.version),
            };
            let built = libraries.join(target.artifact(&format!("{}{id}", layout.example_prefix)));
            let library = binary::read(&built)?;
            check_exports(layout, &built, &library.exports, None)?;
            let inside = format!("binaries/{folder}/{id}.{}", target.extension());
            let entries = vec![
                Entry {
                    path: inside.clone(),
                    bytes: read(&built)?,
                },
                Entry {
                    path: "modelDescription.xml".into(),
                    bytes: xml.into_bytes(),
                },
            ];
            let path = out.join(format!("{id}.fmu"));
            archive::write(&path, &entries)?;
            let needed: BTreeSet<String> = ["modelDescription.xml".to_string(), inside].into();
            archive::check_layout(&path, &needed)?;
            Ok(Packed {
                path,
                functions: library.exports.len(),
                glibc: library
                    .glibc
                    .into_iter()
                    .map(|g| (folder.to_string(), g))
                    .collect(),
                platforms: vec![folder.to_string()],
            })
        })
        .collect()
}
