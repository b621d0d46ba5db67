#!/usr/bin/env bash
# Builds the seven FMI 2.0 Co-Simulation FMUs into target/fmu/<ID>.fmu and checks them.
# Works on a fresh machine: installs libclang (which fmi-sys needs) with apt-get when it is
# missing and this script may; needs no zip program (Python's zipfile packs the FMUs).
set -euo pipefail
cd "$(dirname "$0")"

MODELS="EwbBenchmark EwbRom1 EwbRom2 EwbRom3 EwbRom4 EwbRom5 EwbRom6"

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

echo "build_fmu.sh: building the FMU libraries (cargo build --release)"
cargo build --release --quiet --examples --bin ewb

out=target/fmu
rm -rf "$out"
mkdir -p "$out"
for id in $MODELS; do
    stage="$out/$id"
    mkdir -p "$stage/binaries/linux64" "$stage/documentation"
    cp "target/release/examples/lib$id.so" "$stage/binaries/linux64/$id.so"
    # The committed modelDescription must be what the code generates (tests/fmu_files.rs
    # checks the same): the GUID in it is the one the binary accepts.
    target/release/ewb model-description --model "$id" > "$stage/modelDescription.xml"
    if ! cmp -s "$stage/modelDescription.xml" "modelDescription/$id.xml"; then
        echo "build_fmu.sh: modelDescription/$id.xml is out of date; regenerate it with" >&2
        echo "  cargo run --release --bin ewb -- model-description --out modelDescription" >&2
        exit 1
    fi
    python3 scripts/fmu_documentation.py "$stage/modelDescription.xml" > "$stage/documentation/index.html"
    (cd "$stage" && python3 -m zipfile -c "../$id.fmu" modelDescription.xml binaries documentation)
    rm -rf "$stage"

    # Checks: the archive's layout, and that the library exports the fmi2 functions only.
    python3 - "$out/$id.fmu" "$id" <<'EOF'
import sys, zipfile
path, ident = sys.argv[1], sys.argv[2]
names = set(zipfile.ZipFile(path).namelist())
need = {"modelDescription.xml", f"binaries/linux64/{ident}.so", "documentation/index.html"}
missing = need - names
if missing:
    sys.exit(f"build_fmu.sh: {path} lacks {sorted(missing)}")
EOF
    extra=$(nm -D --defined-only "target/release/examples/lib$id.so" | awk '{print $3}' | grep -v '^fmi2' || true)
    if [ -n "$extra" ]; then
        echo "build_fmu.sh: lib$id.so exports symbols other than fmi2*: $extra" >&2
        exit 1
    fi
    count=$(nm -D --defined-only "target/release/examples/lib$id.so" | grep -c ' T fmi2')
    echo "  $out/$id.fmu ($count fmi2 functions exported)"
done
echo "build_fmu.sh: 7 FMUs in $out/"
