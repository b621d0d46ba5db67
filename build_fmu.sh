#!/usr/bin/env bash
# Builds the eight FMUs (the seven brakes and the quarter vehicle; Co-Simulation and Model
# Exchange) for FMI 2.0 into target/fmu/<ID>.fmu and for FMI 3.0 into target/fmu3/<ID>.fmu,
# and checks them. Works on a fresh machine: installs libclang (which fmi-sys needs) with
# apt-get when it is missing and this script may, and the portable-build toolchain from PyPI;
# needs no zip program (Python's zipfile packs the FMUs).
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
command -v python3 >/dev/null || { echo "build_fmu.sh: python3 is needed to pack the FMUs" >&2; exit 1; }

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

# The checks both FMI versions' archives pass.
# The newest glibc symbol version a Linux library needs (readelf reads every architecture's
# ELF), refused when newer than the baseline of a portable build.
check_glibc() {
    local lib=$1 glibc
    glibc=$(readelf -W --dyn-syms "$lib" | grep -o 'GLIBC_[0-9][0-9.]*' | sed 's/GLIBC_//' | sort -uV | tail -n 1)
    if [ -n "$portable" ] && [ "$(printf '%s\n%s\n' "$glibc" "$GLIBC_BASELINE" | sort -V | tail -n 1)" != "$GLIBC_BASELINE" ]; then
        echo "build_fmu.sh: $lib needs GLIBC_$glibc, newer than the baseline $GLIBC_BASELINE" >&2
        exit 1
    fi
    echo "$glibc"
}
# The archive holds at least the files named after it.
check_layout() {
    python3 - "$@" <<'EOF'
import sys, zipfile
path, need = sys.argv[1], set(sys.argv[2:])
missing = need - set(zipfile.ZipFile(path).namelist())
if missing:
    sys.exit(f"build_fmu.sh: {path} lacks {sorted(missing)}")
EOF
}

cargo build --release --quiet --bin ewb --bin ewb-fmu
if [ -n "$portable" ]; then
    echo "build_fmu.sh: building the FMU libraries for glibc >= $GLIBC_BASELINE (cargo zigbuild --release --target $portable)"
    # cargo-zigbuild finds Zig through `python3 -m ziglang` of the toolchain's venv. It runs
    # from the toolchain's bin: Zig gives bindgen its header paths relative to the working
    # directory when they lie below it, and fmi-sys's build script runs elsewhere.
    (cd "$toolchain/bin" && PATH="$toolchain/bin:$PATH" cargo zigbuild --release --quiet \
        --manifest-path "$OLDPWD/Cargo.toml" --examples --target "$portable")
    libraries=target/x86_64-unknown-linux-gnu/release/examples
else
    echo "build_fmu.sh: building the FMU libraries (cargo build --release)"
    cargo build --release --quiet --examples
    libraries=target/release/examples
fi

# The shipped libraries by FMI platform: target/binaries/<platform>/<ID>.<so|dll|dylib>. Put
# libraries built elsewhere (win64, darwin64: see the README) beside linux64, and every
# platform found there is packed into each FMU.
mkdir -p target/binaries/linux64
MODELS=$(target/release/ewb models)
# The seven brakes, and the vehicle to brake with them.
FMUS="$MODELS QuarterVehicle"
for id in $FMUS; do
    cp "$libraries/lib$id.so" "target/binaries/linux64/$id.so"
done

# Windows (win64): the same libraries for x86_64-pc-windows-gnu, built with Debian's Rust and
# MinGW (scripts/windows/toolchain.sh installs them once). EWB_NO_WINDOWS=1 skips it on
# purpose; where the toolchain cannot be installed the build says so and goes on without.
rm -rf target/binaries/win64
source scripts/windows/toolchain.sh
windows=""
if [ "$want_windows" = 0 ]; then
    echo "build_fmu.sh: NOTE: --platforms $platforms${EWB_NO_WINDOWS:+ with EWB_NO_WINDOWS=$EWB_NO_WINDOWS}: the FMUs carry no Windows binaries" >&2
elif windows_toolchain; then
    echo "build_fmu.sh: building the FMU libraries for Windows (cargo build --target $WINDOWS_TARGET -Zbuild-std; Debian's Rust $(/usr/bin/rustc --version | cut -d' ' -f2), MinGW)"
    windows_build
    mkdir -p target/binaries/win64
    for id in $FMUS; do
        dll="$WINDOWS_DIR/$WINDOWS_TARGET/release/examples/$id.dll"
        # The DLL exports exactly what the Linux library exports.
        exports=$(x86_64-w64-mingw32-objdump -p "$dll" |
            sed -n '/\[Ordinal\/Name Pointer\] Table/,/^$/p' | awk 'NR > 1 && NF {print $NF}' | sort)
        linux=$(nm -D --defined-only "target/binaries/linux64/$id.so" | awk '{print $3}' | sort)
        if [ "$exports" != "$linux" ]; then
            echo "build_fmu.sh: $dll does not export exactly the fmi2 functions of $id.so:" >&2
            diff <(echo "$linux") <(echo "$exports") >&2 || true
            exit 1
        fi
        # Stripped by the linker (scripts/windows/linker.sh): strip here would stamp the time.
        cp "$dll" "target/binaries/win64/$id.dll"
    done
    windows=win64
fi

target/release/ewb models --json > target/models.json
if [ "$fmi2" = 1 ]; then
    out=target/fmu
    rm -rf "$out"
    mkdir -p "$out"
    for id in $FMUS; do
        lib="target/binaries/linux64/$id.so"
        stage="$out/$id"
        mkdir -p "$stage/documentation"
        for platform_dir in target/binaries/*/; do
            platform=$(basename "$platform_dir")
            for f in "$platform_dir$id".*; do
                [ -f "$f" ] || continue
                mkdir -p "$stage/binaries/$platform"
                cp "$f" "$stage/binaries/$platform/"
            done
        done
        # The committed modelDescription must be what the code generates (crates/fmu/tests/fmu_files.rs
        # checks the same): the GUID in it is the one the binary accepts.
        target/release/ewb-fmu model-description --model "$id" > "$stage/modelDescription.xml"
        if ! cmp -s "$stage/modelDescription.xml" "modelDescription/$id.xml"; then
            echo "build_fmu.sh: modelDescription/$id.xml is out of date; regenerate it with" >&2
            echo "  cargo run --release --bin ewb-fmu -- model-description --out modelDescription" >&2
            exit 1
        fi
        if [ "$id" = QuarterVehicle ]; then
            python3 scripts/fmu_documentation.py --vehicle "$stage/modelDescription.xml" > "$stage/documentation/index.html"
        else
            python3 scripts/fmu_documentation.py "$stage/modelDescription.xml" target/models.json > "$stage/documentation/index.html"
        fi
        python3 scripts/fmu_icon.py "$stage/model.png"
        (cd "$stage" && python3 -m zipfile -c "../$id.fmu" modelDescription.xml model.png binaries documentation)
        platforms=$(cd "$stage/binaries" && echo *)
        rm -rf "$stage"

        # Checks: the archive's layout, that the library exports the fmi2 functions only, and the
        # newest glibc symbol version it needs.
        check_layout "$out/$id.fmu" modelDescription.xml model.png "binaries/linux64/$id.so" \
            documentation/index.html ${windows:+"binaries/win64/$id.dll"}
        extra=$(nm -D --defined-only "$lib" | awk '{print $3}' | grep -v '^fmi2' || true)
        if [ -n "$extra" ]; then
            echo "build_fmu.sh: $lib exports symbols other than fmi2*: $extra" >&2
            exit 1
        fi
        count=$(nm -D --defined-only "$lib" | grep -c ' T fmi2')
        glibc=$(check_glibc "$lib")
        echo "  $out/$id.fmu ($count fmi2 functions exported; needs GLIBC_$glibc; binaries: $platforms)"
    done
    echo "build_fmu.sh: $(echo $FMUS | wc -w) FMUs in $out/"
fi

# FMI 3.0: the same eight models from the same tables, with the FMI 3.0 libraries
# (src/fmus3/) for x86_64-linux, x86_64-windows (when built above) and aarch64-linux (below),
# terminalsAndIcons/ (the brake-vehicle terminal and the icon) and the same documentation page.
if [ "$fmi3" = 1 ]; then
    source scripts/aarch64/toolchain.sh
    rm -rf target/binaries3
    mkdir -p target/binaries3/x86_64-linux
    aarch64=""
    if [ "$want_aarch64" = 0 ]; then
        echo "build_fmu.sh: NOTE: --platforms $platforms${EWB_NO_AARCH64:+ with EWB_NO_AARCH64=$EWB_NO_AARCH64}: the FMI 3.0 FMUs carry no aarch64-linux binaries" >&2
    elif aarch64_toolchain; then
        echo "build_fmu.sh: building the FMI 3.0 libraries for aarch64-linux (glibc >= $GLIBC_BASELINE; Debian's Rust with -Zbuild-std, linked by Zig)"
        aarch64_build
        aarch64=aarch64-linux
        mkdir -p target/binaries3/aarch64-linux
    fi
    [ -n "$windows" ] && mkdir -p target/binaries3/x86_64-windows
    for id in $FMUS; do
        cp "$libraries/libfmi3_$id.so" "target/binaries3/x86_64-linux/$id.so"
        if [ -n "$windows" ]; then
            cp "$WINDOWS_DIR/$WINDOWS_TARGET/release/examples/fmi3_$id.dll" \
                "target/binaries3/x86_64-windows/$id.dll"
        fi
        if [ -n "$aarch64" ]; then
            cp "$AARCH64_DIR/$AARCH64_TARGET/release/examples/libfmi3_$id.so" "target/binaries3/aarch64-linux/$id.so"
        fi
    done
    out3=target/fmu3
    rm -rf "$out3"
    mkdir -p "$out3"
    for id in $FMUS; do
        stage="$out3/$id"
        mkdir -p "$stage/documentation" "$stage/terminalsAndIcons"
        for platform_dir in target/binaries3/*/; do
            platform=$(basename "$platform_dir")
            for f in "$platform_dir$id".*; do
                [ -f "$f" ] || continue
                mkdir -p "$stage/binaries/$platform"
                cp "$f" "$stage/binaries/$platform/"
            done
        done
        target/release/ewb-fmu model-description --fmi-version 3 --model "$id" > "$stage/modelDescription.xml"
        if ! cmp -s "$stage/modelDescription.xml" "modelDescription/fmi3/$id.xml"; then
            echo "build_fmu.sh: modelDescription/fmi3/$id.xml is out of date; regenerate it with" >&2
            echo "  cargo run --release --bin ewb-fmu -- model-description --fmi-version 3 --out modelDescription/fmi3" >&2
            exit 1
        fi
        target/release/ewb-fmu terminals --model "$id" > "$stage/terminalsAndIcons/terminalsAndIcons.xml"
        # The page is written from the FMI 2.0 description: the same variables, units and texts.
        if [ "$id" = QuarterVehicle ]; then
            python3 scripts/fmu_documentation.py --vehicle "modelDescription/$id.xml" > "$stage/documentation/index.html"
        else
            python3 scripts/fmu_documentation.py "modelDescription/$id.xml" target/models.json > "$stage/documentation/index.html"
        fi
        python3 scripts/fmu_icon.py "$stage/terminalsAndIcons/icon.png"
        (cd "$stage" && python3 -m zipfile -c "../$id.fmu" modelDescription.xml binaries documentation terminalsAndIcons)
        platforms=$(cd "$stage/binaries" && echo *)
        rm -rf "$stage"
        lib="target/binaries3/x86_64-linux/$id.so"
        extra=$(nm -D --defined-only "$lib" | awk '{print $3}' | grep -v '^fmi3' || true)
        if [ -n "$extra" ]; then
            echo "build_fmu.sh: $lib exports symbols other than fmi3*: $extra" >&2
            exit 1
        fi
        for other in target/binaries3/*/"$id".*; do
            case "$other" in
                *.dll) exports=$(x86_64-w64-mingw32-objdump -p "$other" |
                    sed -n '/\[Ordinal\/Name Pointer\] Table/,/^$/p' | awk 'NR > 1 && NF {print $NF}' | sort) ;;
                *) exports=$(nm -D --defined-only "$other" | awk '{print $3}' | sort) ;;
            esac
            if [ "$exports" != "$(nm -D --defined-only "$lib" | awk '{print $3}' | sort)" ]; then
                echo "build_fmu.sh: $other does not export exactly the fmi3 functions of $lib" >&2
                exit 1
            fi
        done
        count=$(nm -D --defined-only "$lib" | grep -c ' T fmi3')
        # The same checks as FMI 2.0's: the layout, and glibc on both Linux platforms.
        check_layout "$out3/$id.fmu" modelDescription.xml "binaries/x86_64-linux/$id.so" \
            documentation/index.html terminalsAndIcons/terminalsAndIcons.xml terminalsAndIcons/icon.png \
            ${windows:+"binaries/x86_64-windows/$id.dll"} ${aarch64:+"binaries/aarch64-linux/$id.so"}
        glibc=$(check_glibc "$lib")
        glibc_arm=""
        if [ -n "$aarch64" ]; then
            glibc_arm="; aarch64-linux needs GLIBC_$(check_glibc "target/binaries3/aarch64-linux/$id.so")"
        fi
        echo "  $out3/$id.fmu (FMI 3.0; $count fmi3 functions exported; needs GLIBC_$glibc$glibc_arm; binaries: $platforms)"
    done
    echo "build_fmu.sh: $(echo $FMUS | wc -w) FMI 3.0 FMUs in $out3/"
fi

# The braking system descriptions (scripts/systems/) with these FMUs: an OSP folder for
# libcosim and an SSP package.
if [ "$fmi2" = 1 ]; then
    echo "build_fmu.sh: system descriptions"
    python3 scripts/pack_systems.py
fi
