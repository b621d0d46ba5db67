//! The FMUs' packager, written once for both FMI versions: it stages each platform's
//! libraries under their modelIdentifier, checks them, and writes and checks the archives.
//! What differs between the versions is one table ([`versions`]); the checks are the same:
//!
//! - every library exports the version's functions alone (`fmi2*` or `fmi3*`), and every
//!   platform exports exactly what the reference platform (x86_64-linux) exports;
//! - each Linux library needs no glibc newer than the baseline of a portable build;
//! - the modelDescription.xml the code writes is the committed one (its GUID or
//!   instantiationToken is the one the binary accepts);
//! - the archive holds the files the version's layout names.
//!
//! `build_fmu.sh` builds the libraries and the documentation pages and calls `ewb-pack`.

pub mod archive;
pub mod binary;
pub mod examples;
pub mod versions;

use archive::Entry;
use binary::GlibcVersion;
use std::collections::BTreeSet;
use std::path::{Path, PathBuf};
use versions::{Layout, Target};

/// One packing run: one FMI version's FMUs from the libraries cargo built.
pub struct Request {
    pub layout: &'static Layout,
    /// Each built platform and the folder cargo wrote its libraries to.
    pub builds: Vec<(Target, PathBuf)>,
    /// The staged libraries, `<binaries>/<platform folder>/<ID>.<ext>`: the built ones are
    /// copied here, and every platform folder found here is packed (a user's darwin64, say).
    pub binaries: PathBuf,
    /// The documentation page and icon of each FMU: `<pages>/<ID>/index.html`, `icon.png`.
    pub pages: PathBuf,
    /// Where the FMUs go (emptied first).
    pub out: PathBuf,
    /// The project's root, below which the committed modelDescription files lie.
    pub root: PathBuf,
    /// The newest glibc a Linux library may need (a portable build's baseline).
    pub glibc_baseline: Option<GlibcVersion>,
}

/// What one packed FMU holds, for the build's summary.
pub struct Packed {
    pub path: PathBuf,
    /// The number of exported functions.
    pub functions: usize,
    /// Each Linux platform folder and the newest glibc its library needs.
    pub glibc: Vec<(String, GlibcVersion)>,
    /// The platform folders packed.
    pub platforms: Vec<String>,
}

impl std::fmt::Display for Packed {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let glibc: Vec<String> = self
            .glibc
            .iter()
            .map(|(p, v)| format!("{p} needs GLIBC_{v}"))
            .collect();
        write!(
            f,
            "{} ({} functions exported; {}; binaries: {})",
            self.path.display(),
            self.functions,
            glibc.join(", "),
            self.platforms.join(" ")
        )
    }
}

/// Stages the built libraries, then packs and checks every FMU.
pub fn pack(request: &Request) -> Result<Vec<Packed>, String> {
    let ids = ewb::fmu_files::identifiers();
    stage(request, &ids)?;
    let out = &request.out;
    if out.exists() {
        std::fs::remove_dir_all(out).map_err(|e| format!("cannot empty {}: {e}", out.display()))?;
    }
    std::fs::create_dir_all(out).map_err(|e| format!("cannot create {}: {e}", out.display()))?;
    ids.iter().map(|id| pack_one(request, id)).collect()
}

/// Copies each built library to `<binaries>/<folder>/<ID>.<ext>`. The folders of the table's
/// platforms that were not built are removed, so that no stale library is packed.
fn stage(request: &Request, ids: &[&str]) -> Result<(), String> {
    let layout = request.layout;
    let (reference, _) = layout.reference();
    if !request.builds.iter().any(|(t, _)| *t == reference) {
        return Err(format!(
            "{}: no --build {}=DIR: the other platforms' exports are compared with its libraries",
            layout.title,
            reference.name()
        ));
    }
    for &(target, folder) in layout.platforms {
        let dir = request.binaries.join(folder);
        if dir.exists() {
            std::fs::remove_dir_all(&dir)
                .map_err(|e| format!("cannot empty {}: {e}", dir.display()))?;
        }
        let Some((_, built)) = request.builds.iter().find(|(t, _)| *t == target) else {
            continue;
        };
        std::fs::create_dir_all(&dir)
            .map_err(|e| format!("cannot create {}: {e}", dir.display()))?;
        for id in ids {
            let from = built.join(target.artifact(&format!("{}{id}", layout.example_prefix)));
            let to = dir.join(format!("{id}.{}", target.extension()));
            std::fs::copy(&from, &to).map_err(|e| {
                format!(
                    "cannot copy {} to {}: {e} (was it built?)",
                    from.display(),
                    to.display()
                )
            })?;
        }
    }
    Ok(())
}

/// The libraries of `id` in the staged folders: (folder, path), the reference first.
fn libraries_of(request: &Request, id: &str) -> Result<Vec<(String, PathBuf)>, String> {
    let (_, reference) = request.layout.reference();
    let read = std::fs::read_dir(&request.binaries)
        .map_err(|e| format!("cannot read {}: {e}", request.binaries.display()))?;
    let mut found = Vec::new();
    for folder in read {
        let folder = folder.map_err(|e| e.to_string())?.path();
        if !folder.is_dir() {
            continue;
        }
        let name = folder
            .file_name()
            .unwrap_or_default()
            .to_string_lossy()
            .to_string();
        let files = std::fs::read_dir(&folder)
            .map_err(|e| format!("cannot read {}: {e}", folder.display()))?;
        for file in files {
            let path = file.map_err(|e| e.to_string())?.path();
            if path.file_stem().is_some_and(|s| s == id) && path.is_file() {
                found.push((name.clone(), path));
            }
        }
    }
    found.sort_by_key(|(folder, path)| (folder != reference, folder.clone(), path.clone()));
    if found.first().is_none_or(|(folder, _)| folder != reference) {
        return Err(format!(
            "{}: no {id} library in {}",
            request.layout.title,
            request.binaries.join(reference).display()
        ));
    }
    Ok(found)
}

/// Checks `id`'s libraries, description and pages, writes its FMU and checks the archive.
fn pack_one(request: &Request, id: &str) -> Result<Packed, String> {
    let layout = request.layout;
    let libraries = libraries_of(request, id)?;
    let mut entries = Vec::new();
    let description = ewb::fmu_files::model_description(id, layout.version)?;
    let committed = request
        .root
        .join(layout.committed)
        .join(format!("{id}.xml"));
    if std::fs::read(&committed).ok().as_deref() != Some(description.as_bytes()) {
        return Err(format!(
            "{} is out of date; regenerate it with\n  cargo run --release --bin ewb-fmu -- \
             model-description{} --out {}",
            committed.display(),
            if layout.version == ewb::fmu_files::FmiVersion::V3 {
                " --fmi-version 3"
            } else {
                ""
            },
            layout.committed
        ));
    }
    entries.push(Entry {
        path: "modelDescription.xml".into(),
        bytes: description.into_bytes(),
    });
    let (mut reference_exports, mut glibc, mut platforms) = (None, Vec::new(), Vec::new());
    for (folder, path) in &libraries {
        let library = binary::read(path)?;
        check_exports(layout, path, &library.exports, reference_exports.as_ref())?;
        if let Some(needed) = library.glibc {
            if let Some(baseline) = &request.glibc_baseline
                && needed > *baseline
            {
                return Err(format!(
                    "{} needs GLIBC_{needed}, newer than the baseline {baseline}",
                    path.display()
                ));
            }
            glibc.push((folder.clone(), needed));
        }
        reference_exports.get_or_insert(library.exports);
        let name = path.file_name().unwrap_or_default().to_string_lossy();
        entries.push(Entry {
            path: format!("binaries/{folder}/{name}"),
            bytes: read(path)?,
        });
        if !platforms.contains(folder) {
            platforms.push(folder.clone());
        }
    }
    let pages = request.pages.join(id);
    entries.push(Entry {
        path: "documentation/index.html".into(),
        bytes: read(&pages.join("index.html"))?,
    });
    entries.push(Entry {
        path: layout.icon.into(),
        bytes: read(&pages.join("icon.png"))?,
    });
    if let Some(terminals) = layout.terminals {
        let xml = ewb::fmu_files::terminals_and_icons(id)?;
        entries.push(Entry {
            path: terminals.into(),
            bytes: format!("{}\n", xml.trim_end()).into_bytes(),
        });
    }
    entries.sort_by(|a, b| a.path.cmp(&b.path));
    let path = request.out.join(format!("{id}.fmu"));
    archive::write(&path, &entries)?;
    // The layout, read back from the archive: what the version requires, and every library.
    let mut needed: BTreeSet<String> = [
        "modelDescription.xml",
        "documentation/index.html",
        layout.icon,
    ]
    .map(String::from)
    .into();
    needed.extend(layout.terminals.map(String::from));
    for &(target, folder) in layout.platforms {
        if request.builds.iter().any(|(t, _)| *t == target) {
            needed.insert(format!("binaries/{folder}/{id}.{}", target.extension()));
        }
    }
    archive::check_layout(&path, &needed)?;
    Ok(Packed {
        path,
        functions: reference_exports.map_or(0, |e| e.len()),
        glibc,
        platforms,
    })
}

fn read(path: &Path) -> Result<Vec<u8>, String> {
    std::fs::read(path).map_err(|e| format!("cannot read {}: {e}", path.display()))
}

/// The reference library exports the version's functions alone; every other library exports
/// exactly what the reference does.
pub fn check_exports(
    layout: &Layout,
    path: &Path,
    exports: &BTreeSet<String>,
    reference: Option<&BTreeSet<String>>,
) -> Result<(), String> {
    match reference {
        None => {
            let foreign: Vec<&String> = exports
                .iter()
                .filter(|e| !e.starts_with(layout.symbol_prefix))
                .collect();
            if exports.is_empty() || !foreign.is_empty() {
                return Err(format!(
                    "{} must export {}* functions alone: it exports {} functions, and these \
                     others: {foreign:?}",
                    path.display(),
                    layout.symbol_prefix,
                    exports.len()
                ));
            }
        }
        Some(reference) if reference != exports => {
            return Err(format!(
                "{} does not export exactly the {}* functions of the reference platform's \
                 library: missing {:?}, extra {:?}",
                path.display(),
                layout.symbol_prefix,
                reference.difference(exports).collect::<Vec<_>>(),
                exports.difference(reference).collect::<Vec<_>>()
            ));
        }
        Some(_) => {}
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn set(names: &[&str]) -> BTreeSet<String> {
        names.iter().map(ToString::to_string).collect()
    }

    #[test]
    fn a_foreign_or_missing_export_is_refused_and_named() {
        let path = Path::new("x/EwbRom5.so");
        let fmi3 = &versions::FMI3;
        check_exports(fmi3, path, &set(&["fmi3DoStep", "fmi3Terminate"]), None).unwrap();
        let e = check_exports(fmi3, path, &set(&["fmi3DoStep", "rust_panic"]), None).unwrap_err();
        assert!(e.contains("rust_panic") && e.contains("fmi3*"), "{e}");
        assert!(check_exports(fmi3, path, &set(&[]), None).is_err());
        let e = check_exports(
            fmi3,
            Path::new("x/EwbRom5.dll"),
            &set(&["fmi3DoStep"]),
            Some(&set(&["fmi3DoStep", "fmi3Terminate"])),
        )
        .unwrap_err();
        assert!(
            e.contains("EwbRom5.dll") && e.contains("missing [\"fmi3Terminate\"]"),
            "{e}"
        );
    }
}
