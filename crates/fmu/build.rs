//! Limits what each FMU's shared library (the cdylib examples) exports to the fmi2* and fmi3*
//! functions, with the mechanism of the target's linker:
//! - ELF targets (Linux, the BSDs, illumos): a GNU version script (exports.map),
//!   which GNU ld, gold, lld and Zig's linker understand;
//! - Apple targets: ld64's `-exported_symbols_list` with the patterns `_fmi2*` and `_fmi3*`;
//! - Windows: nothing here. rustc hands the linker a .def file with every `#[no_mangle]`
//!   function of every linked crate, fmi-sys's `callback_log` included; for the GNU target
//!   the linker wrapper scripts/windows/linker.sh cuts it to the fmi2 functions
//!   (build_fmu.sh checks the DLL's exports against the Linux library's).
use std::env;

fn main() {
    let dir = env!("CARGO_MANIFEST_DIR");
    println!("cargo:rerun-if-changed=exports.map");
    let os = env::var("CARGO_CFG_TARGET_OS").unwrap_or_default();
    match os.as_str() {
        "linux" | "android" | "freebsd" | "netbsd" | "openbsd" | "dragonfly" | "illumos"
        | "solaris" => {
            println!("cargo:rustc-link-arg=-Wl,--version-script={dir}/exports.map");
        }
        "macos" | "ios" => {
            let list = format!("{}/exported_symbols.txt", env::var("OUT_DIR").unwrap());
            std::fs::write(&list, "_fmi2*\n_fmi3*\n").expect("OUT_DIR is writable");
            println!("cargo:rustc-link-arg-cdylib=-Wl,-exported_symbols_list,{list}");
        }
        _ => {}
    }
}
