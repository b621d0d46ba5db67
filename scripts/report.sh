#!/usr/bin/env bash
# The main job: builds the seven FMI 2.0 FMUs for this machine alone (target/fmu/; the report
# needs no other platform or version: ./build_fmu.sh with no option builds those) and runs the
# ROM accuracy report for the paper design on them (target/report/). Extra arguments go to
# scripts/compare_roms.py.
set -euo pipefail
cd "$(dirname "$0")/.."
./build_fmu.sh --platforms native --fmi 2
source scripts/venv.sh
.venv/bin/python scripts/compare_roms.py --out target/report "$@"
