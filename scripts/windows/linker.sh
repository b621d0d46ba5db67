#!/usr/bin/env bash
# The linker of the x86_64-pc-windows-gnu FMU libraries: MinGW's gcc, with two changes.
# - rustc hands the linker a .def file exporting every #[no_mangle] function of every linked
#   crate, fmi-sys's callback_log included (--exclude-symbols does not remove it): the DLL
#   is to export the FMI functions alone (fmi2* or fmi3*), so the .def file is cut to those.
# - No PE timestamp (--no-insert-timestamp), and the symbols stripped by the linker itself
#   (-s): the same sources give the same DLL. MinGW's strip, run afterwards, wrote the current
#   time into the PE header (and its checksum), so two builds differed in 4 bytes.
# build_fmu.sh sets it as CARGO_TARGET_X86_64_PC_WINDOWS_GNU_LINKER (scripts/windows/build.sh).
set -euo pipefail
args=()
for a in "$@"; do
    if [[ "$a" == -Wl,*.def && -f "${a#-Wl,}" ]]; then
        def="${a#-Wl,}"
        cut="${def%.def}.fmi.def"
        { echo "EXPORTS"; grep -E '^[[:space:]]*"?fmi[23][A-Za-z0-9]+"?[[:space:]]*$' "$def" || true; } > "$cut"
        args+=("-Wl,$cut")
    else
        args+=("$a")
    fi
done
exec x86_64-w64-mingw32-gcc "${args[@]}" -s -Wl,--no-insert-timestamp
