//! Writing an FMU archive and reading its layout back. The archive is reproducible: its
//! entries in a fixed order, each with the zip format's earliest time (1980-01-01), so that
//! the same files give the same bytes.

use std::collections::BTreeSet;
use std::io::Write as _;
use std::path::Path;
use zip::write::SimpleFileOptions;

/// One file of an archive: its path inside (with `/`) and its bytes.
pub struct Entry {
    pub path: String,
    pub bytes: Vec<u8>,
}

/// Writes `entries` to `out` (deflated), each folder entry before its first file, through a
/// temporary file beside it, so that a failed write leaves no half archive under the name.
pub fn write(out: &Path, entries: &[Entry]) -> Result<(), String> {
    let fail = |e: &dyn std::fmt::Display| format!("cannot write {}: {e}", out.display());
    let partial = out.with_extension("fmu.partial");
    let file = std::fs::File::create(&partial).map_err(|e| fail(&e))?;
    let mut zip = zip::ZipWriter::new(file);
    let when = zip::DateTime::default();
    let files = SimpleFileOptions::default()
        .compression_method(zip::CompressionMethod::Deflated)
        .compression_level(Some(9))
        .last_modified_time(when)
        .unix_permissions(0o644);
    let folders = SimpleFileOptions::default()
        .last_modified_time(when)
        .unix_permissions(0o755);
    let mut made = BTreeSet::new();
    for entry in entries {
        let mut parent = String::new();
        for part in entry
            .path
            .split('/')
            .rev()
            .skip(1)
            .collect::<Vec<_>>()
            .into_iter()
            .rev()
        {
            parent.push_str(part);
            parent.push('/');
            if made.insert(parent.clone()) {
                zip.add_directory(parent.as_str(), folders)
                    .map_err(|e| fail(&e))?;
            }
        }
        zip.start_file(entry.path.as_str(), files)
            .map_err(|e| fail(&e))?;
        zip.write_all(&entry.bytes).map_err(|e| fail(&e))?;
    }
    zip.finish().map_err(|e| fail(&e))?;
    std::fs::rename(&partial, out).map_err(|e| fail(&e))
}

/// The file paths of an archive (folders left out).
pub fn files(path: &Path) -> Result<BTreeSet<String>, String> {
    let fail = |e: &dyn std::fmt::Display| format!("cannot read {}: {e}", path.display());
    let file = std::fs::File::open(path).map_err(|e| fail(&e))?;
    let zip = zip::ZipArchive::new(file).map_err(|e| fail(&e))?;
    Ok(zip
        .file_names()
        .filter(|name| !name.ends_with('/'))
        .map(str::to_string)
        .collect())
}

/// Refuses an archive that lacks one of `needed`, naming what is missing.
pub fn check_layout(path: &Path, needed: &BTreeSet<String>) -> Result<(), String> {
    let have = files(path)?;
    let missing: Vec<&String> = needed.difference(&have).collect();
    if missing.is_empty() {
        Ok(())
    } else {
        Err(format!("{} lacks {missing:?}", path.display()))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn entries() -> Vec<Entry> {
        [
            "modelDescription.xml",
            "binaries/linux64/M.so",
            "documentation/index.html",
        ]
        .iter()
        .map(|p| Entry {
            path: p.to_string(),
            bytes: p.as_bytes().repeat(100),
        })
        .collect()
    }

    #[test]
    fn an_archive_reads_back_whole_and_the_same_bytes_twice() {
        let dir = tempfile::tempdir().unwrap();
        let (a, b) = (dir.path().join("a.fmu"), dir.path().join("b.fmu"));
        write(&a, &entries()).unwrap();
        write(&b, &entries()).unwrap();
        assert_eq!(std::fs::read(&a).unwrap(), std::fs::read(&b).unwrap());
        let mut zip = zip::ZipArchive::new(std::fs::File::open(&a).unwrap()).unwrap();
        let names: Vec<&str> = zip.file_names().collect();
        assert!(
            names.contains(&"binaries/") && names.contains(&"binaries/linux64/"),
            "{names:?}"
        );
        for e in entries() {
            let mut read = Vec::new();
            std::io::Read::read_to_end(&mut zip.by_name(&e.path).unwrap(), &mut read).unwrap();
            assert_eq!(read, e.bytes);
        }
        assert!(!dir.path().join("a.fmu.partial").exists());
    }

    #[test]
    fn a_missing_file_is_named() {
        let dir = tempfile::tempdir().unwrap();
        let a = dir.path().join("a.fmu");
        write(&a, &entries()).unwrap();
        let mut need: BTreeSet<String> = entries().into_iter().map(|e| e.path).collect();
        check_layout(&a, &need).unwrap();
        need.insert("model.png".into());
        let e = check_layout(&a, &need).unwrap_err();
        assert!(e.contains("a.fmu lacks [\"model.png\"]"), "{e}");
    }
}
