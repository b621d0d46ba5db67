# Sourced by build_fmu.sh and scripts/test.sh: the Windows (x86_64-pc-windows-gnu) build and
# its test runs under Wine, on the stock Debian image.
#
# rustup brings the host's standard library alone. Debian's rustc-web and cargo-web (Rust
# 1.96, at least 1.89: scripts/debian_rust.sh) with rust-web-src (the standard library's source beside its sysroot) build the
# target's standard library (-Zbuild-std, allowed by RUSTC_BOOTSTRAP=1); MinGW's gcc links;
# Wine runs the Windows test executables. Each is installed here once with apt-get (as root),
# as build_fmu.sh installs libclang. The build has its own target folder (target/windows):
# two compilers in one folder would rebuild each other's artefacts.

WINDOWS_TARGET=x86_64-pc-windows-gnu
WINDOWS_PACKAGES="rustc-web cargo-web rust-web-src gcc-mingw-w64-x86-64 wine64"
WINDOWS_DIR="$PWD/target/windows"
WINDOWS_CARGO=/usr/bin/cargo
WINE=/usr/lib/wine/wine64

source scripts/debian_rust.sh

# Whether the toolchain is here: Debian's Rust (scripts/debian_rust.sh), MinGW's gcc and Wine.
windows_toolchain_present() {
    debian_rust_present && [ -x "$WINDOWS_CARGO" ] &&
        command -v x86_64-w64-mingw32-gcc >/dev/null && [ -x "$WINE" ]
}

# Installs (or upgrades) the toolchain if it is missing and this script may (root with
# apt-get); says loudly and returns 1 where it cannot.
windows_toolchain() {
    windows_toolchain_present && return 0
    echo "build_fmu.sh: installing the Windows toolchain from Debian ($WINDOWS_PACKAGES; once)"
    debian_install $WINDOWS_PACKAGES
    windows_toolchain_present && return 0
    debian_rust_explain
    echo "build_fmu.sh: WARNING: the Windows toolchain ($WINDOWS_PACKAGES) could not be installed:" >&2
    echo "  the FMUs carry NO win64 binaries and will not load on Windows" >&2
    return 1
}

# The environment of a Windows build (exported: call it in a subshell): Debian's cargo and
# rustc first on PATH, std built for the target, bindgen pointed at libclang's own headers (it
# does not find them for a MinGW target), the linker wrapper that exports the fmi2 functions
# alone, Wine as the test runner.
windows_env() {
    local libclang
    libclang="$(scripts/find_libclang.sh)"
    export PATH="/usr/bin:$PATH" RUSTC=/usr/bin/rustc RUSTDOC=/usr/bin/rustdoc
    export RUSTC_BOOTSTRAP=1 CARGO_TARGET_DIR="$WINDOWS_DIR"
    export LIBCLANG_PATH="$(dirname "$libclang")"
    export BINDGEN_EXTRA_CLANG_ARGS_x86_64_pc_windows_gnu="-resource-dir=$(ls -d "$LIBCLANG_PATH"/clang/* | sort -V | tail -1)"
    export CARGO_TARGET_X86_64_PC_WINDOWS_GNU_LINKER="$PWD/scripts/windows/linker.sh"
    export CARGO_TARGET_X86_64_PC_WINDOWS_GNU_RUNNER="$PWD/scripts/windows/wine.sh"
    export WINEPREFIX="$WINDOWS_DIR/wine" WINEDEBUG=-all
}

# Builds the FMU libraries for Windows: $WINDOWS_DIR/x86_64-pc-windows-gnu/release/examples.
windows_build() {
    (windows_env && "$WINDOWS_CARGO" build --release --quiet --target "$WINDOWS_TARGET" \
        -Zbuild-std -p ewb-fmu --examples)
}

# A Wine prefix with the stand-in bcryptprimitives.dll that Wine 8 lacks (made once).
windows_wine_prefix() {
    local prefix="$WINDOWS_DIR/wine" shim
    shim="$prefix/drive_c/windows/system32/bcryptprimitives.dll"
    [ -f "$shim" ] && return 0
    mkdir -p "$prefix"
    WINEPREFIX="$prefix" WINEDEBUG=-all "$WINE" wineboot --init >/dev/null 2>&1 || true
    x86_64-w64-mingw32-gcc -shared -O2 -o "$shim" scripts/windows/bcryptprimitives.c \
        scripts/windows/bcryptprimitives.def -ladvapi32
}

# Runs Rust test targets (cargo test arguments) for Windows under Wine, on the DLLs of
# target/binaries/win64.
windows_test() {
    windows_wine_prefix
    (windows_env && export EWB_FMU_LIBRARIES="$PWD/target/binaries/win64" &&
        "$WINDOWS_CARGO" test --release --target "$WINDOWS_TARGET" -Zbuild-std "$@")
}
