//! Limits what the example FMUs' shared libraries export to the fmi2* and fmi3* functions
//! (fmi-sys's C helper `callback_log` stays local), as an FMU's library should: a GNU version
//! script on ELF targets, ld64's exported-symbols list on Apple targets. Only this crate's
//! own targets are linked so (cargo passes no link argument to dependents): a crate that
//! exports its own FMU does the same in its build.rs.
use std::env;

fn main() {
    let dir = env!("CARGO_MANIFEST_DIR");
    println!("cargo:rerun-if-changed=exports.map");
    match env::var("CARGO_CFG_TARGET_OS").unwrap_or_default().as_str() {
        "linux" | "android" | "freebsd" | "netbsd" | "openbsd" | "dragonfly" | "illumos"
        | "solaris" => {
            println!("cargo:rustc-link-arg=-Wl,--version-script={dir}/exports.map");
        }
        "macos" | "ios" => {
            let Ok(out) = env::var("OUT_DIR") else { return };
            let list = format!("{out}/exported_symbols.txt");
            if std::fs::write(&list, "_fmi2*\n_fmi3*\n").is_ok() {
                println!("cargo:rustc-link-arg=-Wl,-exported_symbols_list,{list}");
            }
        }
        _ => {}
    }
}
