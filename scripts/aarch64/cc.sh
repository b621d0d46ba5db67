#!/usr/bin/env bash
# The C compiler and linker of the aarch64-linux build: Zig's clang for aarch64 with glibc
# 2.17 (the baseline of the x86_64-linux libraries), from the build's PyPI toolchain. With
# --bindgen-args it prints the clang arguments that give bindgen the same target and headers.
set -euo pipefail
here="$(cd "$(dirname "$0")/../.." && pwd)"
zig=("$here/target/toolchain/bin/python" -m ziglang)
target=aarch64-linux-gnu.2.17
if [ "${1:-}" = --bindgen-args ]; then
    lib="$("$here/target/toolchain/bin/python" -c 'import os, ziglang; print(os.path.dirname(ziglang.__file__))')/lib"
    echo "--target=aarch64-unknown-linux-gnu -isystem $lib/libc/include/aarch64-linux-gnu -isystem $lib/libc/include/generic-glibc -isystem $lib/libc/include/aarch64-linux-any -isystem $lib/libc/include/any-linux-any"
    exit 0
fi
# rustc passes the host's target triple flags of gcc that Zig does not take.
args=()
for a in "$@"; do
    case "$a" in
        --target=*|-m64) ;;
        *) args+=("$a") ;;
    esac
done
exec "${zig[@]}" cc -target "$target" "${args[@]}"
