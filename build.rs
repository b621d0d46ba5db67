//! Links each FMU's shared library (the cdylib examples) with a version script, so that it
//! exports the fmi2* functions and nothing else.
fn main() {
    let map = format!("{}/src/fmi/exports.map", env!("CARGO_MANIFEST_DIR"));
    println!("cargo:rerun-if-changed=src/fmi/exports.map");
    println!("cargo:rustc-link-arg=-Wl,--version-script={map}");
}
