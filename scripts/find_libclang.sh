#!/usr/bin/env bash
# Prints the libclang shared library that bindgen (through clang-sys 1.x, with its runtime
# loading) would load, and exits 1 when there is none. It searches as clang-sys does:
# LIBCLANG_PATH alone when it is set; otherwise the lib directories of `llvm-config --prefix`,
# LD_LIBRARY_PATH, LIBRARY_PATH and the system directories /usr/local/llvm*/lib*,
# /usr/local/lib*/*/*, /usr/local/lib*/*, /usr/local/lib*, /usr/lib*/*/*, /usr/lib*/*,
# /usr/lib*, for the files libclang.so, libclang-*.so, libclang.so.* and libclang-*.so.*
# that are 64-bit ELF libraries. libclang-cpp (the C++ library, a different one, which Debian
# installs without libclang) is not libclang, even though the patterns match its name.
#
# Usage: scripts/find_libclang.sh [ROOT]   (ROOT prefixes the system directories; for tests)
set -uo pipefail
shopt -s nullglob
root=${1:-}

# The libclang files in one directory, one a line.
libraries_in() {
    local f
    for f in "$1"/libclang.so "$1"/libclang-*.so "$1"/libclang.so.* "$1"/libclang-*.so.*; do
        case ${f##*/} in *-cpp.*) continue ;; esac
        # A regular file (or a link to one) whose ELF class byte says 64-bit.
        [ -f "$f" ] && [ "$(od -An -tx1 -j4 -N1 "$f" 2>/dev/null | tr -d ' \n')" = 02 ] && echo "$f"
    done
    return 0
}

first_found() {
    local d hit
    for d in "$@"; do
        [ -d "$d" ] || continue
        hit=$(libraries_in "$d" | head -n 1)
        [ -n "$hit" ] && { echo "$hit"; return 0; }
    done
    return 1
}

if [ -n "${LIBCLANG_PATH:-}" ]; then
    if [ -f "$LIBCLANG_PATH" ]; then
        libraries_in "$(dirname "$LIBCLANG_PATH")" | grep -Fx -- "$(dirname "$LIBCLANG_PATH")/$(basename "$LIBCLANG_PATH")" && exit 0
        exit 1
    fi
    first_found "$LIBCLANG_PATH" && exit 0
    exit 1
fi

dirs=()
if prefix=$("${LLVM_CONFIG_PATH:-llvm-config}" --prefix 2>/dev/null) && [ -n "$prefix" ]; then
    dirs+=("$prefix/bin" "$prefix/lib" "$prefix/lib64")
fi
IFS=: read -r -a from_env <<< "${LD_LIBRARY_PATH:-}:${LIBRARY_PATH:-}"
dirs+=("${from_env[@]}")
for pattern in '/usr/local/llvm*/lib*' '/usr/local/lib*/*/*' '/usr/local/lib*/*' '/usr/local/lib*' \
    '/usr/lib*/*/*' '/usr/lib*/*' '/usr/lib*'; do
    dirs+=("$root"$pattern)
done
first_found "${dirs[@]}"
