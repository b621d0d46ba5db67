# Sourced by build_fmu.sh and scripts/test.sh: the aarch64-linux (aarch64-unknown-linux-gnu)
# build of the FMI 3.0 libraries, linked against glibc 2.17, and its test runs under QEMU.
#
# As for Windows (scripts/windows/toolchain.sh): Debian's rustc-web, cargo-web and
# rust-web-src build the target's standard library (-Zbuild-std). Zig (the build's PyPI
# toolchain in target/toolchain) compiles fmi-sys's C and links, against glibc 2.17, through
# scripts/aarch64/cc.sh; QEMU's user mode (qemu-user) runs the test executables with the
# libraries of libc6-arm64-cross. Each is installed here once with apt-get (as root).

AARCH64_TARGET=aarch64-unknown-linux-gnu
AARCH64_PACKAGES="rustc-web cargo-web rust-web-src qemu-user libc6-arm64-cross"
AARCH64_DIR="$PWD/target/aarch64"
AARCH64_SYSROOT=/usr/aarch64-linux-gnu

source scripts/debian_rust.sh

# Whether the toolchain is here: Debian's Rust (scripts/debian_rust.sh), Zig, QEMU and the libc.
aarch64_toolchain_present() {
    debian_rust_present &&
        "$PWD/target/toolchain/bin/python" -m ziglang version >/dev/null 2>&1 &&
        command -v qemu-aarch64 >/dev/null && [ -f "$AARCH64_SYSROOT/lib/ld-linux-aarch64.so.1" ]
}

# Installs what is missing if this script may (root with apt-get); says loudly and returns 1
# where it cannot.
aarch64_toolchain() {
    aarch64_toolchain_present && return 0
    echo "build_fmu.sh: installing the aarch64 toolchain from Debian ($AARCH64_PACKAGES; once)"
    debian_install $AARCH64_PACKAGES
    aarch64_toolchain_present && return 0
    debian_rust_explain
    echo "build_fmu.sh: WARNING: the aarch64 toolchain ($AARCH64_PACKAGES, and Zig) is missing:" >&2
    echo "  the FMI 3.0 FMUs carry NO aarch64-linux binaries" >&2
    return 1
}

# The environment of an aarch64 build (exported: call it in a subshell).
aarch64_env() {
    local libclang
    libclang="$(scripts/find_libclang.sh)"
    export PATH="/usr/bin:$PATH" RUSTC=/usr/bin/rustc RUSTDOC=/usr/bin/rustdoc
    export RUSTC_BOOTSTRAP=1 CARGO_TARGET_DIR="$AARCH64_DIR"
    export LIBCLANG_PATH="$(dirname "$libclang")"
    # bindgen parses the FMI headers for the target with Zig's glibc 2.17 headers.
    export BINDGEN_EXTRA_CLANG_ARGS_aarch64_unknown_linux_gnu="$(scripts/aarch64/cc.sh --bindgen-args)"
    export CC_aarch64_unknown_linux_gnu="$PWD/scripts/aarch64/cc.sh"
    export AR_aarch64_unknown_linux_gnu="$PWD/scripts/aarch64/ar.sh"
    export CARGO_TARGET_AARCH64_UNKNOWN_LINUX_GNU_LINKER="$PWD/scripts/aarch64/cc.sh"
    export CARGO_TARGET_AARCH64_UNKNOWN_LINUX_GNU_RUNNER="qemu-aarch64 -L $AARCH64_SYSROOT"
}

# Builds the FMI 3.0 libraries for aarch64: $AARCH64_DIR/aarch64-unknown-linux-gnu/release/examples.
aarch64_build() {
    local examples=()
    for id in $FMUS; do examples+=(--example "fmi3_$id"); done
    (aarch64_env && /usr/bin/cargo build --release --quiet --target "$AARCH64_TARGET" \
        -Zbuild-std -p ewb-fmu "${examples[@]}")
}

# Runs Rust test targets (cargo test arguments) for aarch64 under QEMU, on the libraries of
# target/binaries3/aarch64-linux.
aarch64_test() {
    (aarch64_env && export EWB_FMU3_LIBRARIES="$PWD/target/binaries3/aarch64-linux" &&
        /usr/bin/cargo test --release --target "$AARCH64_TARGET" -Zbuild-std "$@")
}
