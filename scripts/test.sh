#!/usr/bin/env bash
# Runs every test of the project: builds the FMUs (FMI 2.0 and 3.0; portable: glibc 2.17), the
# FMI 3.0 C-ABI tests on the Windows and aarch64 libraries (Wine, QEMU), then the Rust tests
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

# The Windows DLLs the FMUs carry, under Wine: the C-ABI tests built for Windows, the trace of
# crates/fmu/tests/cross_platform.rs that the Linux run compares bit for bit, and the
# allocation count of heap_calls.rs (the Windows build of the same code).
if [ -d target/binaries/win64 ]; then
    source scripts/windows/toolchain.sh
    echo "test.sh: Rust C-ABI tests for Windows, under Wine, on the DLLs in target/binaries/win64"
    trace="$WINDOWS_DIR/trace.txt"
    rm -f "$trace"
    EWB_TRACE_WRITE="$trace" windows_test --quiet -p ewb-fmu --test c_abi --test c_abi_attacks \
        --test contact --test force --test fuzz --test cosim --test model_exchange \
        --test hardening --test vehicle --test model_structure --test cross_platform \
        --test heap_calls
    export EWB_TRACE_COMPARE="$trace"
else
    echo "test.sh: WARNING: the FMUs carry no win64 binaries: the Windows tests do not run" >&2
fi

# The FMI 3.0 libraries of the other platforms: crates/fmu/tests/fmi3/ on the Windows DLLs
# under Wine and on the aarch64 libraries under QEMU, each writing its trace, which the
# native run compares bit for bit.
traces3=()
if [ -d target/binaries3/x86_64-windows ]; then
    source scripts/windows/toolchain.sh
    echo "test.sh: Rust FMI 3.0 C-ABI tests for Windows, under Wine, on target/binaries3/x86_64-windows"
    rm -f "$WINDOWS_DIR/trace3.txt"
    # With the FMI 2.0 DLLs (windows_test names them) for the masters' zoo and the hand-overs.
    EWB_FMU3_LIBRARIES="$PWD/target/binaries3/x86_64-windows" EWB_TRACE3_WRITE="$WINDOWS_DIR/trace3.txt" \
        windows_test --quiet -p ewb-fmu --test fmi3 --test masters --test promises
    traces3+=("$WINDOWS_DIR/trace3.txt")
else
    echo "test.sh: WARNING: the FMI 3.0 FMUs carry no x86_64-windows binaries: their tests do not run" >&2
fi
if [ -d target/binaries3/aarch64-linux ]; then
    source scripts/aarch64/toolchain.sh
    echo "test.sh: Rust FMI 3.0 C-ABI tests for aarch64, under QEMU, on target/binaries3/aarch64-linux"
    rm -f "$AARCH64_DIR/trace3.txt"
    # The masters' zoo on the FMI 3.0 libraries (aarch64 ships no FMI 2.0 ones).
    EWB_TRACE3_WRITE="$AARCH64_DIR/trace3.txt" aarch64_test --quiet -p ewb-fmu --test fmi3 --test masters
    traces3+=("$AARCH64_DIR/trace3.txt")
else
    echo "test.sh: WARNING: the FMI 3.0 FMUs carry no aarch64-linux binaries: their tests do not run" >&2
fi
export EWB_FMU3_LIBRARIES="$PWD/target/binaries3/x86_64-linux"
if [ ${#traces3[@]} -gt 0 ]; then
    EWB_TRACE3_COMPARE="$(IFS=:; echo "${traces3[*]}")"
    export EWB_TRACE3_COMPARE
fi

# The C-ABI tests load the libraries the FMUs carry; crates/fmu/tests/portable_build.rs compares them
# with the native build, bit for bit.
export EWB_FMU_LIBRARIES="$PWD/target/binaries/linux64"
echo "test.sh: Rust tests (on the shipped libraries in $EWB_FMU_LIBRARIES)"
cargo build --release --quiet -p ewb-fmu --examples
cargo test --release

# fmi-export as a crate for others (its README's example is a doctest of the run above).
echo "test.sh: fmi-export's documentation without a warning, and cargo publish --dry-run"
RUSTDOCFLAGS="-D warnings" cargo doc --quiet -p fmi-export --no-deps
cargo publish --dry-run --quiet -p fmi-export --allow-dirty

# fmusim, the Reference-FMUs' simulator, from its sources (tests/python/test_fmusim.py runs
# the FMI 3.0 FMUs with it; without the sources those tests are skipped and say why).
status=0
scripts/fmusim.sh || status=$?
if [ "$status" = 2 ]; then
    echo "test.sh: WARNING: no Reference-FMUs sources for fmusim (REFERENCE_FMUS_GIT): test_fmusim.py is skipped" >&2
elif [ "$status" != 0 ]; then
    exit "$status"
fi

echo "test.sh: Python tests"
.venv/bin/python -m pytest -q tests/python

echo "test.sh: valgrind memcheck of ${EWB_CYCLES:-200} life cycles per brake and a fifth as many of the vehicle (EWB_CYCLES sets the count)"
scripts/memcheck.sh
