#!/usr/bin/env bash
# The runner of x86_64-pc-windows-gnu test executables (cargo's target runner): Wine's 64-bit
# loader, in the prefix scripts/windows/toolchain.sh made (WINEPREFIX, with the stand-in
# bcryptprimitives.dll), quiet.
set -euo pipefail
export WINEDEBUG="${WINEDEBUG:--all}"
exec /usr/lib/wine/wine64 "$@"
