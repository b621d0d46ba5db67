"""scripts/braking.py: the seven brakes in force-request mode with the QuarterVehicle FMU, on
three engines (this script's fmpy master, libcosim from the OSP system structure, fmpy's
simulate_ssp from the SSP package), which must agree."""
import json
import os
import subprocess
import sys

import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(ROOT, "scripts"))
import braking  # noqa: E402


@pytest.fixture(scope="module")
def all_engines(tmp_path_factory):
    """All seven brakes, dry and wet, on all three engines, from 100 km/h."""
    out = tmp_path_factory.mktemp("braking")
    runs = braking.main(["--out", str(out), "--roads", "dry,wet",
                         "--engines", "fmpy,libcosim,ssp"])
    return runs, out


def test_the_engines_agree_on_every_stopping_distance_to_a_millimetre(all_engines):
    runs, _ = all_engines
    assert len(runs) == 7 * 2 * 3 and all(r["stopped"] for r in runs)
    for model in braking.MODELS:
        for road in ("dry", "wet"):
            mine = [r for r in runs if r["model"] == model and r["road"] == road]
            distances = [r["stopping_distance_m"] for r in mine]
            assert {r["engine"] for r in mine} == set(braking.ENGINES)
            assert max(distances) - min(distances) < 1e-3, (model, road, distances)


def test_neglecting_the_inductance_changes_the_stop(all_engines):
    """ROMs 2, 3, 5 brake like the benchmark; neglecting L_m (ROMs 1, 4, 6) changes the
    force transient under the ECU and with it the stop."""
    by = {(r["model"], r["road"]): r for r in all_engines[0] if r["engine"] == "fmpy"}
    for road in ("dry", "wet"):
        for m in ("EwbRom2", "EwbRom3", "EwbRom5"):
            assert abs(by[(m, road)]["distance_diff_m"]) < 1e-3, by[(m, road)]
        for m in ("EwbRom1", "EwbRom4", "EwbRom6"):
            assert abs(by[(m, road)]["distance_diff_m"]) > 1e-2, by[(m, road)]


def test_the_brake_never_pulls_and_the_traces_are_written(all_engines):
    runs, out = all_engines
    assert all(r["min_F_c_N"] >= 0.0 for r in runs)
    data = json.loads((out / "braking.json").read_text())
    assert data["contact_law"] == "unilateral" and data["engines"] == list(braking.ENGINES)
    assert len(data["traces"]) == 14
    for tr in data["traces"]:
        assert set(tr) >= set(braking.TRACE)
        assert min(tr["F_c"]) >= 0.0 and min(tr["T_b"]) >= 0.0
        assert max(abs(v) for v in tr["V_drive"]) <= 12.0
        # The ECU tracks the request once the slow brake has caught up.
        assert abs(tr["F_c"][-1] - data["requested_force_N"]) < 0.01 * data["requested_force_N"]
    assert os.path.getsize(out / "braking.png") > 1000


def test_benchmark_stop_is_reproducible_to_the_last_digit(tmp_path):
    args = ["--out", str(tmp_path), "--models", "EwbBenchmark", "--roads", "wet",
            "--speed", "60", "--no-plot"]
    a, b = braking.main(args), braking.main(args)
    for key in ("stopping_distance_m", "stopping_time_s", "peak_slip", "force_rms_error_N"):
        assert a[0][key] == b[0][key], key


def test_the_peak_slip_does_not_depend_on_the_step_size(tmp_path):
    """Counted above 2 m/s, the wet road's peak slip is a property of the manoeuvre."""
    peaks = []
    for step in ("1e-3", "5e-4"):
        run = braking.main(["--out", str(tmp_path), "--roads", "wet", "--speed", "60",
                            "--models", "EwbBenchmark", "--no-plot", "--step", step])[0]
        peaks.append(run["peak_slip"])
    assert abs(peaks[0] - peaks[1]) <= 0.02 * peaks[0], peaks
    assert 0.03 < peaks[0] < 0.06, peaks


@pytest.mark.parametrize("args, message", [
    (["--roads", "ice"], "unknown road 'ice'"),
    (["--models", "EwbRom9"], "unknown model 'EwbRom9'"),
    (["--engines", "dymola"], "unknown engine 'dymola'"),
    (["--speed", "-1"], "--speed = -1.0 is not allowed"),
    (["--set", "K_a=-1"], "K_a = -1.0 is not allowed: it must be a finite number > 0"),
    (["--engines", "libcosim", "--set", "actuation=tangential"],
     "libcosim cannot set brake parameter 'actuation' (it ignores Enumeration variables)"),
])
def test_bad_options_get_clear_messages(tmp_path, args, message):
    p = subprocess.run([sys.executable, os.path.join(ROOT, "scripts", "braking.py"),
                        "--out", str(tmp_path), "--no-plot", "--models", "EwbRom6", *args],
                       capture_output=True, text=True)
    assert p.returncode == 2, p.stdout + p.stderr
    assert message in p.stderr, p.stderr


def test_the_fmi3_fmus_stop_where_the_fmi2_fmus_do(all_engines, tmp_path):
    """scripts/braking.py --fmi-version 3: the FMI 3.0 FMUs on fmpy's FMU3Slave, the same
    master; every stopping distance equals the FMI 2.0 one on fmpy to 1e-9 m."""
    runs2, _ = all_engines
    runs3 = braking.main(["--out", str(tmp_path), "--roads", "dry,wet", "--fmi-version", "3",
                          "--no-plot"])
    assert len(runs3) == 7 * 2 and all(r["stopped"] for r in runs3)
    for r in runs3:
        (two,) = [b for b in runs2 if b["engine"] == "fmpy" and b["model"] == r["model"]
                  and b["road"] == r["road"]]
        assert abs(r["stopping_distance_m"] - two["stopping_distance_m"]) <= 1e-9, (r, two)
        assert abs(r["stopping_time_s"] - two["stopping_time_s"]) <= 1e-9


def test_fmi3_runs_on_fmpy_only():
    with pytest.raises(SystemExit):
        braking.parse_args(["--fmi-version", "3", "--engines", "fmpy,libcosim"])
