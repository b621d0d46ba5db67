"""What a release build's binaries must be, checked on the archives themselves: the Windows
DLLs hold no build time (the PE header's TimeDateStamp is 0: the linker's
--no-insert-timestamp, and symbols stripped by the linker; MinGW's strip, which build_fmu.sh
ran after linking, wrote the current time there, so two builds of the same sources differed in
4 bytes and the checksum over them), and no Linux library of either FMI version needs a glibc
newer than 2.17."""
import glob
import os
import struct
import zipfile

import pytest

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.join(HERE, "..", "..")


def archives(version):
    return sorted(glob.glob(os.path.join(ROOT, "target", version, "*.fmu")))


def release_build(version):
    """Whether target/<version> holds a release build (./build_fmu.sh with no option): every
    archive carries Windows DLLs. scripts/report.sh leaves a --platforms native build of FMI
    2.0 there, against this machine's glibc, which these checks are not for."""
    found = archives(version)
    return bool(found) and all(
        any(n.endswith(".dll") for n in zipfile.ZipFile(p).namelist()) for p in found)


def releases():
    built = [v for v in ("fmu", "fmu3") if release_build(v)]
    if not built:
        pytest.skip("target/fmu and target/fmu3 hold no release build: run ./build_fmu.sh")
    return built


def dlls():
    for version in releases():
        for path in archives(version):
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
    assert len(found) == 8 * len(releases()), [name for name, _ in found]
    stamped = {name: pe_timestamp(data) for name, data in found if pe_timestamp(data) != 0}
    assert not stamped, stamped


PLATFORMS = {"fmu": ("linux64",), "fmu3": ("x86_64-linux", "aarch64-linux")}


def linux_libraries():
    for version in releases():
        platforms = PLATFORMS[version]
        for path in archives(version):
            with zipfile.ZipFile(path) as z:
                for name in z.namelist():
                    if name.endswith(".so") and name.split("/")[1] in platforms:
                        yield f"{version}/{os.path.basename(path)}:{name}", z.read(name)


def test_every_linux_library_needs_at_most_glibc_2_17(tmp_path):
    """The portable baseline, checked here on the archives themselves for both FMI versions
    and both Linux platforms (build_fmu.sh checked FMI 2.0's x86_64 libraries alone)."""
    import re
    import shutil
    import subprocess
    if shutil.which("readelf") is None:
        pytest.skip("readelf (binutils) is not installed")
    found = list(linux_libraries())
    newer = {}
    for name, data in found:
        lib = tmp_path / "lib.so"
        lib.write_bytes(data)
        symbols = subprocess.run(["readelf", "-W", "--dyn-syms", str(lib)], capture_output=True,
                                 text=True, check=True).stdout
        versions = {tuple(int(x) for x in v.split(".")) for v in re.findall(r"GLIBC_([0-9.]+)", symbols)}
        if not versions:
            continue
        if max(versions) > (2, 17):
            newer[name] = max(versions)
    assert len(found) == sum(8 * len(PLATFORMS[v]) for v in releases()), len(found)
    assert not newer, newer


@pytest.mark.parametrize("version", ["fmu", "fmu3"])
def test_every_archive_entry_carries_the_fixed_date(version):
    """The packager dates every entry 1980-01-01 00:00 (the zip format's earliest), so that
    packing the same files again gives the same archive: no build time inside the FMU."""
    found = archives(version)
    if not found:
        pytest.skip(f"target/{version} holds no FMUs: run ./build_fmu.sh")
    for path in found:
        with zipfile.ZipFile(path) as z:
            dated = {i.filename: i.date_time for i in z.infolist() if i.date_time != (1980, 1, 1, 0, 0, 0)}
            assert not dated, (path, dated)
