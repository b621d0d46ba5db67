//! What the packager reads from a built library: the functions it exports (ELF, PE and
//! Mach-O, by the `object` crate) and, for ELF, the newest glibc symbol version it needs.

use object::Object;
use object::read::elf::{ElfFile, FileHeader};
use std::collections::BTreeSet;
use std::path::Path;

/// A library's facts the checks use.
#[derive(Debug)]
pub struct Library {
    /// The exported function names (Mach-O's leading underscore removed).
    pub exports: BTreeSet<String>,
    /// The newest `GLIBC_x.y` the library needs, for an ELF library that needs glibc.
    pub glibc: Option<GlibcVersion>,
}

/// A glibc symbol version, such as 2.17: compared part by part (2.9 < 2.17).
#[derive(Clone, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub struct GlibcVersion(pub Vec<u32>);

impl GlibcVersion {
    pub fn parse(text: &str) -> Result<GlibcVersion, String> {
        text.split('.')
            .map(str::parse::<u32>)
            .collect::<Result<Vec<_>, _>>()
            .ok()
            .filter(|parts| !parts.is_empty())
            .map(GlibcVersion)
            .ok_or_else(|| format!("{text:?} is not a glibc version: it must look like 2.17"))
    }
}

impl std::fmt::Display for GlibcVersion {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let parts: Vec<String> = self.0.iter().map(u32::to_string).collect();
        write!(f, "{}", parts.join("."))
    }
}

/// Reads `path`'s exports and glibc needs.
pub fn read(path: &Path) -> Result<Library, String> {
    let data = std::fs::read(path).map_err(|e| format!("cannot read {}: {e}", path.display()))?;
    let bad = |e: object::Error| {
        format!(
            "{} is not a library this packager reads: {e}",
            path.display()
        )
    };
    let file = object::File::parse(&*data).map_err(bad)?;
    let macho = matches!(file.format(), object::BinaryFormat::MachO);
    let mut exports = BTreeSet::new();
    for export in file.exports().map_err(bad)? {
        let export = export.map_err(bad)?;
        // An export by ordinal alone has no name to check: named as such, it fails the
        // prefix check.
        let name = match export.name() {
            object::NameOrOrdinal::Name(name) => String::from_utf8_lossy(name).to_string(),
            object::NameOrOrdinal::Ordinal(n) => format!("#{n}"),
        };
        let name = if macho {
            name.strip_prefix('_').unwrap_or(&name)
        } else {
            &name
        };
        exports.insert(name.to_string());
    }
    let glibc = match object::FileKind::parse(&*data).map_err(bad)? {
        object::FileKind::Elf64 => newest_glibc(
            &ElfFile::<object::elf::FileHeader64<object::Endianness>>::parse(&*data)
                .map_err(bad)?,
        ),
        object::FileKind::Elf32 => newest_glibc(
            &ElfFile::<object::elf::FileHeader32<object::Endianness>>::parse(&*data)
                .map_err(bad)?,
        ),
        _ => Ok(None),
    }
    .map_err(bad)?;
    Ok(Library { exports, glibc })
}

/// The newest GLIBC_ version among the library's version needs (SHT_GNU_VERNEED), which
/// the dynamic loader requires of the system's glibc.
fn newest_glibc<'data, Elf: FileHeader>(
    elf: &ElfFile<'data, Elf>,
) -> Result<Option<GlibcVersion>, object::Error> {
    let (endian, data) = (elf.endian(), elf.data());
    let sections = elf.elf_section_table();
    let Some((mut needs, link)) = sections.gnu_verneed(endian, data)? else {
        return Ok(None);
    };
    let strings = sections.strings(endian, data, link)?;
    let mut newest = None;
    while let Some((_, mut versions)) = needs.next()? {
        while let Some(aux) = versions.next()? {
            let name = String::from_utf8_lossy(aux.name(endian, strings)?);
            if let Some(v) = name
                .strip_prefix("GLIBC_")
                .and_then(|v| GlibcVersion::parse(v).ok())
            {
                newest = newest.max(Some(v));
            }
        }
    }
    Ok(newest)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn glibc_versions_compare_part_by_part() {
        let v = |s| GlibcVersion::parse(s).unwrap();
        assert!(v("2.9") < v("2.17"));
        assert!(v("2.17") < v("2.17.1"));
        assert_eq!(v("2.34").to_string(), "2.34");
        assert!(GlibcVersion::parse("two").unwrap_err().contains("\"two\""));
        assert!(GlibcVersion::parse("").is_err());
    }

    /// This test's own executable, read here and by binutils' readelf (an independent
    /// reader, which build_fmu.sh used before): the same newest GLIBC_ version.
    #[test]
    fn the_newest_glibc_is_the_one_readelf_reads() {
        let exe = std::env::current_exe().unwrap();
        let ours = read(&exe)
            .unwrap()
            .glibc
            .expect("a Linux test executable needs glibc");
        let out = std::process::Command::new("readelf")
            .args(["-W", "--version-info"])
            .arg(&exe)
            .output()
            .expect("readelf (binutils, which the linker comes with)");
        let text = String::from_utf8_lossy(&out.stdout);
        let theirs = text
            .split(|c: char| c.is_whitespace())
            .filter_map(|w| w.strip_prefix("GLIBC_"))
            .filter_map(|v| GlibcVersion::parse(v).ok())
            .max()
            .unwrap();
        assert_eq!(ours, theirs);
    }

    #[test]
    fn a_file_that_is_no_library_is_named() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("EwbRom5.so");
        std::fs::write(&path, b"not a library").unwrap();
        let e = read(&path).unwrap_err();
        assert!(
            e.contains("EwbRom5.so") && e.contains("not a library"),
            "{e}"
        );
    }
}
