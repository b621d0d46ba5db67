"""scripts/braking.py: the vehicle model against an analytic stop, and the swap run."""
import os
import subprocess
import sys

import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(ROOT, "scripts"))
import braking  # noqa: E402


@pytest.mark.parametrize("road", ["dry", "wet"])
def test_constant_torque_stop_matches_the_stopping_distance_formula(road):
    """Under a constant brake torque T below the friction limit the wheel rolls with a small,
    steady slip, so the vehicle decelerates at a = T / (R (m + J / R^2)) and stops after
    v0^2 / (2 a) (the wheel's inertia adds J / R^2 to the mass)."""
    car = braking.Vehicle(road)
    torque, v0 = 500.0, 20.0
    v, w, distance, h = v0, v0 / car.R, 0.0, 1e-3
    while v > 0:
        a_now = -car.rates(v, w, torque)[0]
        if a_now > 0 and v - a_now * h <= 0:
            distance += v * v / (2 * a_now)  # the last fraction of a step, at constant a
            break
        v, w, d = car.advance(v, w, torque, h, 4)
        distance += d
    a = torque / (car.R * (car.m + car.J / car.R ** 2))
    assert abs(distance - v0 ** 2 / (2 * a)) <= 3e-3 * v0 ** 2 / (2 * a), distance


def test_benchmark_stop_is_reproducible_to_the_last_digit(tmp_path):
    args = ["--out", str(tmp_path), "--models", "EwbBenchmark", "--roads", "wet",
            "--speed", "60", "--no-plot"]
    a, b = braking.main(args), braking.main(args)
    for key in ("stopping_distance_m", "stopping_time_s", "peak_slip", "force_rms_error_N"):
        assert a[0][key] == b[0][key], key


def test_all_seven_fmus_run_through_the_same_script(tmp_path):
    runs = braking.main(["--out", str(tmp_path), "--roads", "dry", "--speed", "60"])
    by = {r["model"]: r for r in runs}
    assert set(by) == set(braking.MODELS) and all(r["stopped"] for r in runs)
    # ROMs 2, 3, 5 brake like the benchmark; neglecting L_m (ROMs 1, 4, 6) changes the force
    # transient and with it the stop.
    for m in ("EwbRom2", "EwbRom3", "EwbRom5"):
        assert abs(by[m]["distance_diff_m"]) < 1e-3, by[m]
    for m in ("EwbRom1", "EwbRom4", "EwbRom6"):
        assert abs(by[m]["distance_diff_m"]) > 1e-2, by[m]
    assert os.path.getsize(tmp_path / "braking.png") > 1000
    assert (tmp_path / "braking.json").exists()


@pytest.mark.parametrize("args, message", [
    (["--roads", "ice"], "unknown road 'ice'"),
    (["--models", "EwbRom9"], "unknown model 'EwbRom9'"),
    (["--speed", "-1"], "--speed = -1.0 is not allowed"),
    (["--set", "K_a=-1"], "K_a = -1.0 is not allowed: it must be a finite number > 0"),
])
def test_bad_options_get_clear_messages(tmp_path, args, message):
    p = subprocess.run([sys.executable, os.path.join(ROOT, "scripts", "braking.py"),
                        "--out", str(tmp_path), "--no-plot", "--models", "EwbRom6", *args],
                       capture_output=True, text=True)
    assert p.returncode == 2, p.stdout + p.stderr
    assert message in p.stderr, p.stderr


def test_the_brake_never_pulls_and_the_traces_are_written(tmp_path):
    """The unilateral law: F_c >= 0 and T_b >= 0 in every run, also when the PI controller
    undershoots on release (it drove F_c to -1.9 kN under the linear law); braking.json
    holds the traces."""
    import json
    runs = braking.main(["--out", str(tmp_path), "--roads", "dry,wet", "--speed", "60",
                         "--models", "EwbBenchmark,EwbRom6", "--no-plot"])
    assert all(r["min_F_c_N"] >= 0.0 for r in runs), runs
    data = json.loads((tmp_path / "braking.json").read_text())
    assert data["contact_law"] == "unilateral"
    assert len(data["traces"]) == 4
    for tr in data["traces"]:
        assert set(tr) >= {"t", "v", "omega_wheel", "slip", "F_req", "F_c", "T_b", "V_drive"}
        assert min(tr["F_c"]) >= 0.0 and min(tr["T_b"]) >= 0.0
        assert max(abs(v) for v in tr["V_drive"]) <= 12.0


def test_the_peak_slip_does_not_depend_on_the_step_size(tmp_path):
    """Counted above 2 m/s, the wet road's peak slip is a property of the manoeuvre; the last
    steps before standstill (where the slip of one step says little) do not count."""
    peaks = []
    for step in ("1e-3", "5e-4"):
        run = braking.main(["--out", str(tmp_path), "--roads", "wet", "--speed", "60",
                            "--models", "EwbBenchmark", "--no-plot", "--step", step])[0]
        peaks.append(run["peak_slip"])
    assert abs(peaks[0] - peaks[1]) <= 0.02 * peaks[0], peaks
    assert 0.03 < peaks[0] < 0.06, peaks
