#!/usr/bin/env bash
# Runs every test of the project: builds the FMUs (portable: glibc 2.17), then the Rust tests
# (library, CLI, the FMUs through the C ABI and the `fmi` crate, call-sequence fuzzing,
# threads, long runs) on the shipped libraries, the Python tests (fmpy, the report, the
# braking manoeuvre, the FMU documentation) and valgrind memcheck.
# On a fresh machine it installs what it needs: libclang and the Windows toolchain (Debian's
# Rust 1.96 with its std source, MinGW, Wine: build_fmu.sh does, with apt-get),
# cargo-zigbuild and Zig (build_fmu.sh does, from PyPI) and a Python virtual environment in
# .venv with the packages of scripts/requirements.txt.
set -euo pipefail
cd "$(dirname "$0")/.."

./build_fmu.sh

source scripts/venv.sh

# The Windows DLLs the FMUs carry, under Wine: the C-ABI tests built for Windows, and the
# trace of crates/fmu/tests/cross_platform.rs that the Linux run compares bit for bit.
if [ -d target/binaries/win64 ]; then
    source scripts/windows/toolchain.sh
    echo "test.sh: Rust C-ABI tests for Windows, under Wine, on the DLLs in target/binaries/win64"
    trace="$WINDOWS_DIR/trace.txt"
    rm -f "$trace"
    EWB_TRACE_WRITE="$trace" windows_test --quiet -p ewb-fmu --test c_abi --test c_abi_attacks \
        --test contact --test force --test fuzz --test cosim --test model_exchange \
        --test hardening --test vehicle --test model_structure --test cross_platform
    export EWB_TRACE_COMPARE="$trace"
else
    echo "test.sh: WARNING: the FMUs carry no win64 binaries: the Windows tests do not run" >&2
fi

# The C-ABI tests load the libraries the FMUs carry; crates/fmu/tests/portable_build.rs compares them
# with the native build, bit for bit.
export EWB_FMU_LIBRARIES="$PWD/target/binaries/linux64"
echo "test.sh: Rust tests (on the shipped libraries in $EWB_FMU_LIBRARIES)"
cargo build --release --quiet --examples
cargo test --release

echo "test.sh: Python tests"
.venv/bin/python -m pytest -q tests/python

echo "test.sh: valgrind memcheck of 7,000 brake and 200 vehicle FMU life cycles (about 10 minutes)"
scripts/memcheck.sh
