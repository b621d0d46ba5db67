#!/usr/bin/env bash
# Runs every test of the project: builds the FMUs, then the Rust tests (library, CLI, the
# FMUs through the C ABI and the `fmi` crate, call-sequence fuzzing, threads, long runs), the
# Python tests (fmpy, the report, the braking manoeuvre) and valgrind memcheck.
# On a fresh machine it installs what it needs: libclang (build_fmu.sh does, with apt-get)
# and a Python virtual environment in .venv with the packages of scripts/requirements.txt.
set -euo pipefail
cd "$(dirname "$0")/.."

./build_fmu.sh

source scripts/venv.sh

echo "test.sh: Rust tests"
cargo test --release

echo "test.sh: Python tests"
.venv/bin/python -m pytest -q tests/python

echo "test.sh: valgrind memcheck of 7,000 FMU life cycles (about 80 s)"
scripts/memcheck.sh
