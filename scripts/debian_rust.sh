# Sourced by scripts/windows/toolchain.sh and scripts/aarch64/toolchain.sh: Debian's Rust
# (rustc-web, cargo-web, rust-web-src), which builds the standard library of another target.
#
# The locked dependencies need rustc 1.89 (nalgebra 0.35). A stock image's package index may
# be stale and offer bookworm's rustc-web 1.85 while bookworm-security has 1.96, so an
# install refreshes the index first.
DEBIAN_RUSTC_MIN_MINOR=89

# Whether Debian's cargo and a recent enough rustc with the std source are installed.
debian_rust_present() {
    local minor
    minor="$(/usr/bin/rustc --version 2>/dev/null | sed -n 's/^rustc 1\.\([0-9]*\)\..*/\1/p')"
    [ -x /usr/bin/cargo ] && [ -n "$minor" ] && [ "$minor" -ge "$DEBIAN_RUSTC_MIN_MINOR" ] &&
        [ -d "$(/usr/bin/rustc --print sysroot 2>/dev/null)/lib/rustlib/src/rust/library/std" ]
}

# Installs or upgrades Debian packages (as root with apt-get), from a refreshed index.
debian_install() {
    [ "$(id -u)" = 0 ] && command -v apt-get >/dev/null || return 1
    apt-get update -qq >/dev/null 2>&1
    DEBIAN_FRONTEND=noninteractive apt-get install -y -qq "$@" >/dev/null 2>&1
}

# Says why Debian's Rust does not do, if it does not.
debian_rust_explain() {
    debian_rust_present && return 0
    echo "build_fmu.sh: Debian's rustc is $(/usr/bin/rustc --version 2>/dev/null || echo absent); building for another target needs 1.$DEBIAN_RUSTC_MIN_MINOR or later with rust-web-src (rustc-web from bookworm-security)" >&2
}
