#!/usr/bin/env bash
# The archiver of the aarch64-linux build (fmi-sys's C logger): Zig's.
set -euo pipefail
here="$(cd "$(dirname "$0")/../.." && pwd)"
exec "$here/target/toolchain/bin/python" -m ziglang ar "$@"
