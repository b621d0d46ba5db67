//! The one table of what differs between the FMI versions' archives: the platform folders
//! (FMI 2.0 section 2.1.13: `linux64`, `win64`; FMI 3.0 section 2.5.1.4: `<arch>-<os>`), the
//! names cargo gives each version's libraries, the exported prefix, and the extra files.

use ewb::fmu_files::FmiVersion;

/// A platform the project builds libraries for, by its target name in `--build`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Target {
    X86_64Linux,
    X86_64Windows,
    Aarch64Linux,
}

impl Target {
    pub const ALL: [Target; 3] = [
        Target::X86_64Linux,
        Target::X86_64Windows,
        Target::Aarch64Linux,
    ];

    pub fn name(self) -> &'static str {
        match self {
            Target::X86_64Linux => "x86_64-linux",
            Target::X86_64Windows => "x86_64-windows",
            Target::Aarch64Linux => "aarch64-linux",
        }
    }

    pub fn parse(name: &str) -> Result<Target, String> {
        Target::ALL
            .into_iter()
            .find(|t| t.name() == name)
            .ok_or_else(|| {
                format!(
                    "{name:?} is not a platform: they are {}",
                    Target::ALL.map(Target::name).join(", ")
                )
            })
    }

    /// The file name cargo gives a cdylib example `stem` for this target.
    pub fn artifact(self, stem: &str) -> String {
        match self {
            Target::X86_64Windows => format!("{stem}.dll"),
            Target::X86_64Linux | Target::Aarch64Linux => format!("lib{stem}.so"),
        }
    }

    /// The extension of the library inside the FMU (its name is the modelIdentifier).
    pub fn extension(self) -> &'static str {
        match self {
            Target::X86_64Windows => "dll",
            Target::X86_64Linux | Target::Aarch64Linux => "so",
        }
    }
}

/// One FMI version's archive.
pub struct Layout {
    pub version: FmiVersion,
    /// "FMI 2.0", for messages.
    pub title: &'static str,
    /// The prefix of every exported function.
    pub symbol_prefix: &'static str,
    /// The prefix cargo's example names carry (`fmi3_EwbRom5`).
    pub example_prefix: &'static str,
    /// The committed modelDescription files the generated ones must equal.
    pub committed: &'static str,
    /// Where the FMU's icon goes.
    pub icon: &'static str,
    /// Where terminalsAndIcons.xml goes, for a version that has one.
    pub terminals: Option<&'static str>,
    /// The platforms this version is built for, with their folders; the first is the
    /// reference every other is compared with, and must be built.
    pub platforms: &'static [(Target, &'static str)],
}

pub const FMI2: Layout = Layout {
    version: FmiVersion::V2,
    title: "FMI 2.0",
    symbol_prefix: "fmi2",
    example_prefix: "",
    committed: "modelDescription",
    icon: "model.png",
    terminals: None,
    platforms: &[
        (Target::X86_64Linux, "linux64"),
        (Target::X86_64Windows, "win64"),
    ],
};

pub const FMI3: Layout = Layout {
    version: FmiVersion::V3,
    title: "FMI 3.0",
    symbol_prefix: "fmi3",
    example_prefix: "fmi3_",
    committed: "modelDescription/fmi3",
    icon: "terminalsAndIcons/icon.png",
    terminals: Some("terminalsAndIcons/terminalsAndIcons.xml"),
    platforms: &[
        (Target::X86_64Linux, "x86_64-linux"),
        (Target::X86_64Windows, "x86_64-windows"),
        (Target::Aarch64Linux, "aarch64-linux"),
    ],
};

impl Layout {
    pub fn of(version: FmiVersion) -> &'static Layout {
        match version {
            FmiVersion::V2 => &FMI2,
            FmiVersion::V3 => &FMI3,
        }
    }

    /// The folder of `target` in this version, or why it has none.
    pub fn folder(&self, target: Target) -> Result<&'static str, String> {
        self.platforms
            .iter()
            .find(|(t, _)| *t == target)
            .map(|(_, folder)| *folder)
            .ok_or_else(|| {
                format!(
                    "{} is not built for {}: its platforms are {}",
                    self.title,
                    target.name(),
                    self.platforms
                        .iter()
                        .map(|(t, _)| t.name())
                        .collect::<Vec<_>>()
                        .join(", ")
                )
            })
    }

    /// The reference platform's folder (x86_64-linux).
    pub fn reference(&self) -> (Target, &'static str) {
        self.platforms[0]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fmi2_has_no_aarch64_folder_and_says_which_it_has() {
        let e = FMI2.folder(Target::Aarch64Linux).unwrap_err();
        assert!(
            e.contains("FMI 2.0") && e.contains("x86_64-linux, x86_64-windows"),
            "{e}"
        );
        assert_eq!(FMI3.folder(Target::Aarch64Linux), Ok("aarch64-linux"));
    }

    #[test]
    fn cargo_names_the_libraries_by_target() {
        assert_eq!(
            Target::X86_64Linux.artifact("fmi3_EwbRom5"),
            "libfmi3_EwbRom5.so"
        );
        assert_eq!(Target::X86_64Windows.artifact("EwbRom5"), "EwbRom5.dll");
        assert!(
            Target::parse("riscv64-linux")
                .unwrap_err()
                .contains("aarch64-linux")
        );
    }
}
