//! `ewb-pack`: stages, writes and checks one FMI version's eight FMUs (see the library's
//! documentation for the checks). build_fmu.sh calls it after building the libraries.

use clap::Parser;
use ewb::fmu_files::FmiVersion;
use ewb_pack::binary::GlibcVersion;
use ewb_pack::versions::{Layout, Target};
use std::path::PathBuf;
use std::process::ExitCode;

/// Packs the FMUs of one FMI version from the libraries cargo built, and checks them: the
/// exported functions of every platform, the glibc baseline of each Linux library, the
/// committed modelDescription and the archive's layout.
#[derive(Parser)]
#[command(version, about)]
struct Cli {
    /// The FMI version: 2 or 3.
    #[arg(long, value_parser = parse_version)]
    fmi: FmiVersion,
    /// A built platform and the folder of its libraries (cargo's release/examples), as
    /// PLATFORM=DIR with PLATFORM x86_64-linux, x86_64-windows or aarch64-linux (FMI 3.0);
    /// repeatable. x86_64-linux is needed: the others are compared with it.
    #[arg(long = "build", value_name = "PLATFORM=DIR", value_parser = parse_build, required = true)]
    builds: Vec<(Target, PathBuf)>,
    /// Where the libraries are staged by platform folder (every folder found is packed).
    #[arg(long, value_name = "DIR", required_unless_present = "examples")]
    binaries: Option<PathBuf>,
    /// The documentation pages and icons: DIR/<ID>/index.html and DIR/<ID>/icon.png.
    #[arg(long, value_name = "DIR", required_unless_present = "examples")]
    pages: Option<PathBuf>,
    /// Packs fmi-export's example FMUs (Dahlquist, BouncingBall) instead, from the
    /// x86_64-linux build of `cargo build -p fmi-export --examples`.
    #[arg(long, conflicts_with_all = ["binaries", "pages", "glibc_baseline"])]
    examples: bool,
    /// Where the FMUs are written (emptied first).
    #[arg(long, value_name = "DIR")]
    out: PathBuf,
    /// The newest glibc a Linux library may need, such as 2.17 (a portable build's).
    #[arg(long, value_name = "VERSION", value_parser = GlibcVersion::parse)]
    glibc_baseline: Option<GlibcVersion>,
    /// The project's root, where modelDescription/ lies.
    #[arg(long, value_name = "DIR", default_value = ".")]
    root: PathBuf,
}

fn parse_version(text: &str) -> Result<FmiVersion, String> {
    match text {
        "2" => Ok(FmiVersion::V2),
        "3" => Ok(FmiVersion::V3),
        _ => Err(format!("{text:?} is not allowed: it must be 2 or 3")),
    }
}

fn parse_build(text: &str) -> Result<(Target, PathBuf), String> {
    let (platform, dir) = text
        .split_once('=')
        .ok_or_else(|| format!("{text:?} is not PLATFORM=DIR"))?;
    Ok((Target::parse(platform)?, PathBuf::from(dir)))
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let layout = Layout::of(cli.fmi);
    let run = || -> Result<Vec<ewb_pack::Packed>, String> {
        for (target, _) in &cli.builds {
            layout.folder(*target)?;
        }
        if cli.examples {
            let (reference, _) = layout.reference();
            let (_, dir) =
                cli.builds.iter().find(|(t, _)| *t == reference).ok_or(
                    "--examples packs the x86_64-linux build: give --build x86_64-linux=DIR",
                )?;
            return ewb_pack::examples::pack_examples(layout, dir, &cli.out);
        }
        ewb_pack::pack(&ewb_pack::Request {
            layout,
            builds: cli.builds.clone(),
            binaries: cli.binaries.clone().unwrap_or_default(),
            pages: cli.pages.clone().unwrap_or_default(),
            out: cli.out.clone(),
            root: cli.root.clone(),
            glibc_baseline: cli.glibc_baseline.clone(),
        })
    };
    match run() {
        Ok(packed) => {
            for fmu in &packed {
                println!("  {fmu}");
            }
            println!(
                "ewb-pack: {} {} FMUs in {}",
                packed.len(),
                layout.title,
                cli.out.display()
            );
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("ewb-pack: {e}");
            ExitCode::FAILURE
        }
    }
}
