"""scripts/find_libclang.sh, which build_fmu.sh asks whether libclang must be installed, on fake
directory trees: it must find what clang-sys loads and not be fooled by libclang-cpp."""

import os
import pathlib
import subprocess

import pytest

SCRIPT = pathlib.Path(__file__).resolve().parents[2] / "scripts" / "find_libclang.sh"
ELF64 = b"\x7fELF\x02\x01\x01" + bytes(57)
ELF32 = b"\x7fELF\x01\x01\x01" + bytes(57)


def find(root, **env):
    # Nothing of this machine may leak in: no llvm-config, no library path variables.
    clean = {k: v for k, v in os.environ.items()
             if k not in ("LIBCLANG_PATH", "LD_LIBRARY_PATH", "LIBRARY_PATH")}
    clean["LLVM_CONFIG_PATH"] = "/nonexistent/llvm-config"
    clean.update(env)
    r = subprocess.run([str(SCRIPT), str(root)], capture_output=True, text=True, env=clean)
    return r.returncode, r.stdout.strip()


def put(root, relative, content=ELF64):
    path = root / relative
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_bytes(content)
    return path


@pytest.fixture
def stock(tmp_path):
    """The stock Debian image: libclang-cpp14 and LLVM, but no libclang."""
    put(tmp_path, "usr/lib/x86_64-linux-gnu/libclang-cpp.so.14")
    put(tmp_path, "usr/lib/llvm-14/lib/libclang-cpp.so.14")
    put(tmp_path, "usr/lib/llvm-14/lib/libLLVM-14.so.1")
    return tmp_path


def test_libclang_cpp_alone_is_not_libclang(stock):
    assert find(stock) == (1, "")


@pytest.mark.parametrize("relative", [
    "usr/lib/llvm-14/lib/libclang.so.1",            # libclang1-14
    "usr/lib/x86_64-linux-gnu/libclang-14.so.1",    # libclang1-14, multiarch name
    "usr/lib/llvm-14/lib/libclang.so",              # libclang-14-dev
    "usr/lib/x86_64-linux-gnu/libclang-14.so",
    "usr/local/llvm-18/lib/libclang.so.18",         # a hand-built LLVM
    "usr/lib64/libclang.so",                        # Fedora's layout
])
def test_each_name_clang_sys_loads_is_found(stock, relative):
    path = put(stock, relative)
    assert find(stock) == (0, str(path))


def test_a_link_to_libclang_counts_and_a_broken_one_does_not(stock):
    target = put(stock, "opt/elsewhere/clang-library.bin")  # no libclang name of its own
    link = stock / "usr/lib/x86_64-linux-gnu/libclang.so"
    link.symlink_to(stock / "missing.so")
    assert find(stock) == (1, "")
    link.unlink()
    link.symlink_to(target)
    code, found = find(stock)
    assert (code, found) == (0, str(link))


def test_a_32_bit_libclang_is_not_loadable(stock):
    put(stock, "usr/lib/i386-linux-gnu/libclang.so.1", ELF32)
    assert find(stock) == (1, "")


def test_libclang_path_is_the_only_place_searched(stock, tmp_path_factory):
    put(stock, "usr/lib/llvm-14/lib/libclang.so.1")
    elsewhere = tmp_path_factory.mktemp("elsewhere")
    assert find(stock, LIBCLANG_PATH=str(elsewhere)) == (1, "")
    library = put(elsewhere, "libclang-17.so")
    assert find(stock, LIBCLANG_PATH=str(elsewhere)) == (0, str(library))
    assert find(stock, LIBCLANG_PATH=str(library)) == (0, str(library))
    cpp = put(elsewhere, "libclang-cpp.so.17")
    assert find(stock, LIBCLANG_PATH=str(cpp)) == (1, "")


def test_llvm_config_and_ld_library_path_are_searched(stock, tmp_path_factory):
    prefix = tmp_path_factory.mktemp("llvm")
    library = put(prefix, "lib/libclang.so.1")
    tool = prefix / "bin" / "llvm-config"
    tool.parent.mkdir(exist_ok=True)
    tool.write_text(f"#!/bin/sh\necho {prefix}\n")
    tool.chmod(0o755)
    assert find(stock, LLVM_CONFIG_PATH=str(tool)) == (0, str(library))
    assert find(stock, LD_LIBRARY_PATH=f"/nowhere:{prefix / 'lib'}") == (0, str(library))
