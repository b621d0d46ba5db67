#!/usr/bin/env bash
# Builds the eight FMUs (the seven brakes and the quarter vehicle; Co-Simulation and Model
# Exchange) for FMI 2.0 into target/fmu/<ID>.fmu and for FMI 3.0 into target/fmu3/<ID>.fmu.
# A thin front: installs what is missing (libclang, which fmi-sys needs, with apt-get when it
# may; the portable-build toolchain from PyPI), builds the libraries, and calls the packager,
# ewb-pack (crates/pack), which writes and checks the archives of both versions.
set -euo pipefail
cd "$(dirname "$0")"

usage() {
    cat <<'EOF'
Usage: ./build_fmu.sh [--platforms LIST] [--fmi 2|3|all]

Builds the FMUs of the seven brakes and the quarter vehicle: FMI 2.0 into target/fmu/, FMI 3.0
into target/fmu3/, with the braking system descriptions in target/systems/ (with FMI 2.0).
With no option it builds everything a release ships.

  --platforms LIST  all (the default): x86_64-linux (portable: glibc 2.17), x86_64-windows and,
                    for FMI 3.0, aarch64-linux; native: this machine alone, against its own
                    glibc (fast: no cross toolchain, not portable); or a comma-separated list
                    of x86_64-linux, x86_64-windows and aarch64-linux (x86_64-linux is always
                    built: the checks and the other platforms' exports are compared with it)
  --fmi 2|3|all     which FMI versions to pack (default all)
  -h, --help        this text

The first run installs what is missing (libclang; for the portable Linux build Zig and
cargo-zigbuild from PyPI into target/toolchain; for Windows and aarch64 Debian's Rust, MinGW,
Wine and QEMU with apt-get, as root). EWB_NO_WINDOWS=1 and EWB_NO_AARCH64=1 drop those
platforms from any list.
EOF
}

platforms=all
fmi=all
while [ $# -gt 0 ]; do
    case "$1" in
        --platforms | --fmi)
            [ $# -ge 2 ] || { echo "build_fmu.sh: $1 needs a value (see ./build_fmu.sh --help)" >&2; exit 2; }
            if [ "$1" = --platforms ]; then platforms=$2; else fmi=$2; fi
            shift 2
            ;;
        --platforms=*) platforms=${1#*=}; shift ;;
        --fmi=*) fmi=${1#*=}; shift ;;
        -h | --help) usage; exit 0 ;;
        *) echo "build_fmu.sh: unknown argument '$1' (see ./build_fmu.sh --help)" >&2; exit 2 ;;
    esac
done
case "$fmi" in
    2) fmi2=1 fmi3=0 ;;
    3) fmi2=0 fmi3=1 ;;
    all) fmi2=1 fmi3=1 ;;
    *) echo "build_fmu.sh: --fmi $fmi is not allowed: it must be 2, 3 or all" >&2; exit 2 ;;
esac
want_windows=0
want_aarch64=0
case "$platforms" in
    all) want_windows=1 want_aarch64=1 ;;
    native) EWB_NATIVE=1 ;;
    *)
        IFS=, read -ra wanted <<<"$platforms"
        for p in "${wanted[@]}"; do
            case "$p" in
                x86_64-linux) ;;
                x86_64-windows) want_windows=1 ;;
                aarch64-linux) want_aarch64=1 ;;
                *) echo "build_fmu.sh: --platforms: '$p' is not allowed: the platforms are x86_64-linux, x86_64-windows and aarch64-linux (or all, or native)" >&2; exit 2 ;;
            esac
        done
        ;;
esac
[ "${EWB_NO_WINDOWS:-0}" = 1 ] && want_windows=0
[ "${EWB_NO_AARCH64:-0}" = 1 ] && want_aarch64=0
if [ "$want_aarch64" = 1 ] && [ "$fmi3" = 0 ]; then
    echo "build_fmu.sh: aarch64-linux is built for FMI 3.0 only: --fmi 2 builds no aarch64 binaries" >&2
    want_aarch64=0
fi

# bindgen (in fmi-sys) needs libclang itself; libclang-cpp, which some images ship alone, is
# another library (scripts/find_libclang.sh searches as clang-sys does).
if ! scripts/find_libclang.sh >/dev/null; then
    if [ "$(id -u)" = 0 ] && command -v apt-get >/dev/null; then
        echo "build_fmu.sh: installing libclang-dev (fmi-sys generates the FMI bindings with bindgen)"
        apt-get install -y -qq libclang-dev >/dev/null 2>&1 || {
            apt-get update -qq >/dev/null && apt-get install -y -qq libclang-dev >/dev/null
        }
        scripts/find_libclang.sh >/dev/null || {
            echo "build_fmu.sh: libclang-dev is installed, but no libclang library was found where bindgen looks; set LIBCLANG_PATH to its directory" >&2
            exit 1
        }
    else
        echo "build_fmu.sh: libclang is missing (bindgen needs libclang.so, not libclang-cpp); install it with: sudo apt-get install -y libclang-dev, or set LIBCLANG_PATH" >&2
        exit 1
    fi
fi
echo "build_fmu.sh: libclang: $(scripts/find_libclang.sh)"
command -v python3 >/dev/null || { echo "build_fmu.sh: python3 is needed to write the FMUs' documentation pages and icons" >&2; exit 1; }

# Portable Linux binaries: linked against glibc 2.17 (the manylinux2014 baseline, RHEL 7 and
# later) by cargo-zigbuild with Zig, both from PyPI, installed once into target/toolchain.
# EWB_NATIVE=1 builds against this machine's glibc instead. Where the toolchain cannot be had
# the build falls back to native, and says so.
GLIBC_BASELINE=2.17
toolchain="$PWD/target/toolchain"
portable=""
if [ "${EWB_NATIVE:-0}" != 1 ] && [ "$(uname -m)" = x86_64 ]; then
    if ! { [ -x "$toolchain/bin/cargo-zigbuild" ] && "$toolchain/bin/python" -m ziglang version >/dev/null 2>&1; }; then
        echo "build_fmu.sh: installing cargo-zigbuild and Zig from PyPI into $toolchain (once)"
        rm -rf "$toolchain"
        python3 -m venv "$toolchain" >/dev/null 2>&1 &&
            "$toolchain/bin/pip" install --quiet --disable-pip-version-check \
                cargo-zigbuild==0.24.0 ziglang==0.17.1 >/dev/null 2>&1 || rm -rf "$toolchain"
    fi
    if [ -x "$toolchain/bin/cargo-zigbuild" ]; then
        portable=x86_64-unknown-linux-gnu.$GLIBC_BASELINE
    else
        echo "build_fmu.sh: WARNING: cargo-zigbuild or Zig could not be installed from PyPI;" >&2
        echo "  building against this machine's glibc: the FMUs will NOT load on older Linux systems" >&2
    fi
elif [ "${EWB_NATIVE:-0}" = 1 ]; then
    echo "build_fmu.sh: --platforms native (or EWB_NATIVE=1): building against this machine's glibc (not portable)" >&2
else
    echo "build_fmu.sh: WARNING: portable builds are set up for x86_64 only; building natively on $(uname -m)" >&2
fi

cargo build --release --quiet --bin ewb --bin ewb-fmu --bin ewb-pack
# The FMU libraries are built with -p ewb-fmu: cargo unifies the features of the shared
# dependencies over the packages it builds, and the tools' dependencies (memchr's, through
# object) would otherwise change the libraries' code.
if [ -n "$portable" ]; then
    echo "build_fmu.sh: building the FMU libraries for glibc >= $GLIBC_BASELINE (cargo zigbuild --release --target $portable)"
    # cargo-zigbuild finds Zig through `python3 -m ziglang` of the toolchain's venv. It runs
    # from the toolchain's bin: Zig gives bindgen its header paths relative to the working
    # directory when they lie below it, and fmi-sys's build script runs elsewhere.
    (cd "$toolchain/bin" && PATH="$toolchain/bin:$PATH" cargo zigbuild --release --quiet \
        --manifest-path "$OLDPWD/Cargo.toml" -p ewb-fmu --examples --target "$portable")
    libraries=target/x86_64-unknown-linux-gnu/release/examples
else
    echo "build_fmu.sh: building the FMU libraries (cargo build --release)"
    cargo build --release --quiet -p ewb-fmu --examples
    libraries=target/release/examples
fi

MODELS=$(target/release/ewb models)
# The seven brakes, and the vehicle to brake with them.
FMUS="$MODELS QuarterVehicle"
builds=(--build "x86_64-linux=$libraries")

# Windows: the same libraries for x86_64-pc-windows-gnu, built with Debian's Rust and MinGW
# (scripts/windows/toolchain.sh installs them once); where the toolchain cannot be installed
# the build says so and goes on without.
source scripts/windows/toolchain.sh
windows=""
if [ "$want_windows" = 0 ]; then
    echo "build_fmu.sh: NOTE: --platforms $platforms${EWB_NO_WINDOWS:+ with EWB_NO_WINDOWS=$EWB_NO_WINDOWS}: the FMUs carry no Windows binaries" >&2
elif windows_toolchain; then
    echo "build_fmu.sh: building the FMU libraries for Windows (cargo build --target $WINDOWS_TARGET -Zbuild-std; Debian's Rust $(/usr/bin/rustc --version | cut -d' ' -f2), MinGW)"
    # Stripped by the linker (scripts/windows/linker.sh): strip here would stamp the time.
    windows_build
    windows="x86_64-windows=$WINDOWS_DIR/$WINDOWS_TARGET/release/examples"
fi

# aarch64-linux, for FMI 3.0 (FMI 2.0 names no platform folder for it).
source scripts/aarch64/toolchain.sh
aarch64=""
if [ "$want_aarch64" = 0 ]; then
    [ "$fmi3" = 1 ] && echo "build_fmu.sh: NOTE: --platforms $platforms${EWB_NO_AARCH64:+ with EWB_NO_AARCH64=$EWB_NO_AARCH64}: the FMI 3.0 FMUs carry no aarch64-linux binaries" >&2
elif aarch64_toolchain; then
    echo "build_fmu.sh: building the FMI 3.0 libraries for aarch64-linux (glibc >= $GLIBC_BASELINE; Debian's Rust with -Zbuild-std, linked by Zig)"
    aarch64_build
    aarch64="aarch64-linux=$AARCH64_DIR/$AARCH64_TARGET/release/examples"
fi

# Each FMU's documentation page and icon, the same in both versions: the page is written
# from the FMI 2.0 description (the same variables, units and texts as FMI 3.0's).
target/release/ewb models --json > target/models.json
rm -rf target/pages
for id in $FMUS; do
    mkdir -p "target/pages/$id"
    if [ "$id" = QuarterVehicle ]; then
        python3 scripts/fmu_documentation.py --vehicle "modelDescription/$id.xml" > "target/pages/$id/index.html"
    else
        python3 scripts/fmu_documentation.py "modelDescription/$id.xml" target/models.json > "target/pages/$id/index.html"
    fi
    python3 scripts/fmu_icon.py "target/pages/$id/icon.png"
done

# The packager (crates/pack) stages the libraries in target/binaries/<platform>/ (FMI 2.0)
# and target/binaries3/<platform>/ (FMI 3.0), writes target/fmu/ and target/fmu3/, and
# checks both alike: the exports of every platform, glibc, the committed modelDescription,
# the archive's layout. Libraries built elsewhere (darwin64: see docs/platforms.md) put
# beside the staged ones are packed too.
baseline=()
[ -n "$portable" ] && baseline=(--glibc-baseline "$GLIBC_BASELINE")
if [ "$fmi2" = 1 ]; then
    target/release/ewb-pack --fmi 2 "${builds[@]}" ${windows:+--build "$windows"} \
        --binaries target/binaries --pages target/pages --out target/fmu "${baseline[@]}"
fi
if [ "$fmi3" = 1 ]; then
    target/release/ewb-pack --fmi 3 "${builds[@]}" ${windows:+--build "$windows"} ${aarch64:+--build "$aarch64"} \
        --binaries target/binaries3 --pages target/pages --out target/fmu3 "${baseline[@]}"
fi

# fmi-export's example FMUs (Dahlquist, BouncingBall; crates/fmi-export/src/examples), for
# this machine's platform: target/examples/fmi2/ and target/examples/fmi3/.
echo "build_fmu.sh: fmi-export's example FMUs (cargo build --release -p fmi-export --examples)"
cargo build --release --quiet -p fmi-export --examples
if [ "$fmi2" = 1 ]; then
    target/release/ewb-pack --fmi 2 --examples --build x86_64-linux=target/release/examples \
        --out target/examples/fmi2
fi
if [ "$fmi3" = 1 ]; then
    target/release/ewb-pack --fmi 3 --examples --build x86_64-linux=target/release/examples \
        --out target/examples/fmi3
fi

# The braking system descriptions (scripts/systems/) with these FMUs: an OSP folder for
# libcosim and an SSP package.
if [ "$fmi2" = 1 ]; then
    echo "build_fmu.sh: system descriptions"
    python3 scripts/pack_systems.py
fi
