//! Limits what each FMU's shared library (the cdylib examples) exports to the fmi2*
//! functions, with the mechanism of the target's linker:
//! - ELF targets (Linux, the BSDs, illumos): a GNU version script (exports.map),
//!   which GNU ld, gold, lld and Zig's linker understand;
//! - Apple targets: ld64's `-exported_symbols_list` with the pattern `_fmi2*`;
//! - Windows: nothing to pass, since a Rust cdylib exports only its `#[no_mangle]` public
//!   functions there (the C code of fmi-sys is not `dllexport`).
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
            std::fs::write(&list, "_fmi2*\n").expect("OUT_DIR is writable");
            println!("cargo:rustc-link-arg-cdylib=-Wl,-exported_symbols_list,{list}");
        }
        _ => {}
    }
}
