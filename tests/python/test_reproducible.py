"""The Windows DLLs the FMUs carry hold no build time: the PE header's TimeDateStamp is 0
(the linker's --no-insert-timestamp, and symbols stripped by the linker). MinGW's strip,
which build_fmu.sh ran after linking, wrote the current time there, so two builds of the same
sources differed in 4 bytes (and the checksum computed over them)."""
import glob
import os
import struct
import zipfile

import pytest

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.join(HERE, "..", "..")


def dlls():
    for version in ("fmu", "fmu3"):
        for path in sorted(glob.glob(os.path.join(ROOT, "target", version, "*.fmu"))):
            with zipfile.ZipFile(path) as z:
                for name in z.namelist():
                    if name.endswith(".dll"):
                        yield f"{version}/{os.path.basename(path)}:{name}", z.read(name)


def pe_timestamp(data):
    """The COFF header's TimeDateStamp: the 'PE\\0\\0' signature at e_lfanew (0x3c), then
    Machine (2 bytes), NumberOfSections (2), TimeDateStamp (4)."""
    (pe,) = struct.unpack_from("<I", data, 0x3C)
    assert data[pe:pe + 4] == b"PE\0\0"
    (stamp,) = struct.unpack_from("<I", data, pe + 8)
    return stamp


def test_every_windows_dll_holds_no_build_time():
    found = list(dlls())
    if not found:
        pytest.skip("the FMUs carry no Windows DLLs (build_fmu.sh could not build them)")
    assert len(found) == 16, [name for name, _ in found]
    stamped = {name: pe_timestamp(data) for name, data in found if pe_timestamp(data) != 0}
    assert not stamped, stamped
