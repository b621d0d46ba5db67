#!/usr/bin/env bash
# The main job: builds the seven FMUs (target/fmu/) and runs the ROM accuracy report for the
# paper design on them (target/report/). Extra arguments go to scripts/compare_roms.py.
set -euo pipefail
cd "$(dirname "$0")/.."
./build_fmu.sh
source scripts/venv.sh
.venv/bin/python scripts/compare_roms.py --out target/report "$@"
