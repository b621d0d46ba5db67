"""The scripts' command lines: a bad option is answered with a message naming the value and
exit status 2 (argparse's), never a traceback, and before any long work; a braking run that
never stops is reported as such, in valid JSON."""
import json
import os
import subprocess
import sys

import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
SCRIPTS = os.path.join(ROOT, "scripts")


def script(name, *args, timeout=120):
    return subprocess.run([sys.executable, os.path.join(SCRIPTS, name), *args],
                          capture_output=True, text=True, timeout=timeout, cwd=ROOT)


@pytest.fixture(scope="module")
def not_utf8(tmp_path_factory):
    path = tmp_path_factory.mktemp("design") / "latin1.toml"
    path.write_bytes("K_a = 7.5e8 # Federsteifigkeit \u00e4\n".encode("latin-1"))
    return str(path)


@pytest.fixture(scope="module")
def a_file(tmp_path_factory):
    path = tmp_path_factory.mktemp("out") / "taken"
    path.write_text("a file, not a folder")
    return str(path)


CASES = [
    ("braking.py", ["--models", "", "--no-plot"], "--models = '' names none"),
    ("braking.py", ["--engines", "", "--no-plot"], "--engines = '' names none"),
    ("braking.py", ["--roads", "", "--no-plot"], "--roads = '' names none"),
    ("braking.py", ["--out", "/proc/ewb/out", "--no-plot"], "cannot be written"),
    ("braking.py", ["--out", "FILE", "--no-plot"], "is a file, not a folder"),
    ("compare_roms.py", ["--out", "/proc/ewb/out"], "cannot be written"),
    ("compare_roms.py", ["--models", ""], "--models = '' names none"),
    ("compare_roms.py", ["--models", "EwbBenchmark"], "names no model to compare"),
    ("compare_roms.py", ["--bandwidth", "1e300"], "must lie within the frequency grid"),
    ("compare_roms.py", ["--design", "LATIN1", "--no-plots", "--out", "OUTDIR"],
     "is not UTF-8 text"),
    ("design_map.py", ["--table", "/nonexistent/sweep.json"], "cannot read it"),
    ("design_map.py", ["--table", "README.md"], "is not a sweep.json"),
    ("design_map.py", ["--vary", "L_m=1e-3:1e-2:log:2", "--frequencies", "300000000",
                       "--no-plots", "--out", "OUTDIR"], "must be an integer from 2 to 100000"),
    ("design_map.py", ["--vary", "L_m=1e-3:1e-2:log:2", "--dask", "tcp://127.0.0.1:9",
                       "--out", "OUTDIR"], "no dask scheduler answers there"),
    ("design_map.py", ["--vary", "L_m=1e-3:1e-2:log:2", "--out", "/proc/ewb/out"],
     "cannot be written"),
]


@pytest.mark.parametrize("name, args, message", CASES)
def test_a_bad_option_gets_a_message_and_status_2(name, args, message, not_utf8, a_file,
                                                   tmp_path):
    args = [{"LATIN1": not_utf8, "FILE": a_file, "OUTDIR": str(tmp_path)}.get(a, a)
            for a in args]
    p = script(name, *args)
    assert p.returncode == 2, (p.returncode, p.stdout, p.stderr)
    assert message in p.stderr, p.stderr
    assert "Traceback" not in p.stderr, p.stderr


def test_a_run_that_never_stops_is_said_and_written_as_null(tmp_path):
    """1 s is too short to stop from 100 km/h: the table says so, braking.json is valid
    JSON (no bare NaN) with null distance and time."""
    p = script("braking.py", "--models", "EwbRom6", "--roads", "dry", "--max-time", "1",
               "--no-plot", "--out", str(tmp_path))
    assert p.returncode == 0, p.stderr
    assert "did not stop" in p.stdout, p.stdout
    with open(tmp_path / "braking.json") as f:
        report = json.load(f, parse_constant=lambda c: pytest.fail(f"{c} in braking.json"))
    (run,) = report["runs"]
    assert run["stopped"] is False
    assert run["stopping_distance_m"] is None and run["stopping_time_s"] is None


@pytest.mark.parametrize("args, says", [
    (["--fmi", "4"], "--fmi 4 is not allowed: it must be 2, 3 or all"),
    (["--platforms", "x86"], "'x86' is not allowed: the platforms are x86_64-linux"),
    (["--platforms"], "--platforms needs a value"),
    (["--bogus"], "unknown argument '--bogus'"),
])
def test_build_fmu_refuses_a_bad_option_before_building(args, says):
    r = subprocess.run([os.path.join(ROOT, "build_fmu.sh"), *args], capture_output=True,
                       text=True, timeout=30, cwd=ROOT)
    assert r.returncode == 2 and says in r.stderr, (r.returncode, r.stderr)
    assert "building" not in r.stdout


def test_build_fmu_explains_its_options():
    r = subprocess.run([os.path.join(ROOT, "build_fmu.sh"), "--help"], capture_output=True,
                       text=True, timeout=30, cwd=ROOT)
    assert r.returncode == 0
    for word in ("--platforms", "native", "aarch64-linux", "--fmi 2|3|all"):
        assert word in r.stdout, word
