"""fmusim, the Reference-FMUs' simulator (v0.0.39, built from its sources by scripts/fmusim.sh),
runs each FMI 3.0 FMU in Co-Simulation, in Co-Simulation with Event Mode and early return,
and in Model Exchange with CVODE: no warning, no error; in Co-Simulation the brakes' results
meet the 40-digit hybrid reference within 1e-9 of each output's peak at the communication
points, and CVODE agrees with Co-Simulation.

fmusim's Model Exchange master restarts CVODE only where an FMU reports changed states or
nominals, not after an event that changes the right-hand side alone: an input jump or a
contact switch (FMI 3.0 forbids reporting changed states that did not change). Across such
events CVODE then fails its error test for some models and tolerances (measured, a clearance
of 0.1 mm closed at 12 V: the benchmark and ROM 2 at 1e-5 and 1e-6, ROMs 1 and 4 at 1e-4, all
seven completing at none of the three tolerances together; after the voltage jumps of the
Co-Simulation case, the benchmark at 1e-6 and 1e-8). So fmusim's CVODE run is the 12 V
application from rest at 1e-8, which meets no event; the comparison across switches is
fmpy's, which restarts CVODE at every event (test_fmi3.py, within 1e-6 of peak)."""
import csv
import os
import subprocess

import numpy as np
import pytest

import reference as ref
from test_contact import APPLY_RETRACT
from test_fmi3 import fmu3
from test_fmus import ROOT, input_at, worst_relative_error

FMUSIM = os.path.join(ROOT, "target", "fmusim", "fmusim")
OUTPUTS = ["F_c", "T_b", "X_w", "V_w", "theta_m", "omega_m", "I_m", "V_drive"]
MODES = {
    "cs": ["--interface-type", "cs"],
    "cs-events": ["--interface-type", "cs", "--event-mode-used", "--early-return-allowed"],
    "me-cvode": ["--interface-type", "me", "--solver", "cvode"],
}


@pytest.fixture(scope="module")
def fmusim():
    if not os.path.exists(FMUSIM):
        pytest.skip(f"{FMUSIM} is missing: scripts/fmusim.sh builds it from the Reference-FMUs' "
                    "sources (REFERENCE_FMUS_GIT)")
    return FMUSIM


def simulate(fmusim, tmp_path, model, mode, outputs, inputs=None, extra=()):
    out, log = tmp_path / f"{model}-{mode}.csv", tmp_path / f"{model}-{mode}.log"
    args = [fmusim, *MODES[mode], "--stop-time", "1", "--output-interval", "1e-3",
            "--log-level", "warning", "--log-file", str(log), "--output-file", str(out)]
    for name in outputs:
        args += ["--output-variable", name]
    if inputs:
        args += ["--input-file", inputs]
    args += list(extra)
    done = subprocess.run(args + [fmu3(model)], capture_output=True, text=True, timeout=300)
    logged = log.read_text() if log.exists() else ""
    assert done.returncode == 0, (done.stdout, done.stderr, logged)
    assert not logged.strip() and not done.stderr.strip(), (logged, done.stderr)
    with open(out) as f:
        rows = list(csv.reader(f))
    names = rows[0]
    data = np.array([[float(x) for x in r] for r in rows[1:]])
    return {name: data[:, i] for i, name in enumerate(names)}


@pytest.fixture(scope="module")
def voltage_input(tmp_path_factory):
    """APPLY_RETRACT as fmusim reads an input: a repeated time is a jump."""
    path = tmp_path_factory.mktemp("fmusim") / "V_m.csv"
    times, values = APPLY_RETRACT
    rows = [(times[0], values[0])]
    for t, before, v in zip(times[1:], values[:-1], values[1:]):
        rows += [(t, before), (t, v)]
    rows.append((1.0, values[-1]))
    path.write_text("time,V_m\n" + "".join(f"{t!r},{v!r}\n" for t, v in rows))
    return str(path)


@pytest.mark.parametrize("mode", ["cs", "cs-events"])
@pytest.mark.parametrize("model", ref.MODELS)
def test_fmusim_runs_each_brake_and_meets_the_reference(fmusim, tmp_path, voltage_input, model, mode):
    result = simulate(fmusim, tmp_path, model, mode, OUTPUTS, voltage_input)
    times = result["time"]
    grid = np.abs(times - np.round(times / 1e-3) * 1e-3) <= 1e-12
    # One row per communication point (event rows of the same time after it dropped).
    _, first = np.unique(times[grid], return_index=True)
    rows = {name: result[name][grid][first] for name in OUTPUTS}
    points = times[grid][first]
    assert len(points) == 1001
    expected = ref.hybrid_simulate(model, ref.PAPER, points, input_at(points, *APPLY_RETRACT))
    errors = worst_relative_error(rows, expected, OUTPUTS)
    assert max(errors.values()) <= 1e-9, errors
    if mode == "cs-events":
        # fmusim recorded the early returns: the switches inside the steps.
        assert np.sum(~grid) >= expected["switches"], (np.sum(~grid), expected["switches"])


@pytest.mark.parametrize("model", ref.MODELS)
def test_fmusim_cvode_agrees_with_co_simulation(fmusim, tmp_path, model):
    """12 V from rest, CVODE at 1e-8: within 1e-6 of F_c's peak (measured at most 1.2e-7)."""
    start = ["--start-value", "V_m", "12"]
    me = simulate(fmusim, tmp_path, model, "me-cvode", ["F_c", "X_w"],
                  extra=start + ["--tolerance", "1e-8"])
    cs = simulate(fmusim, tmp_path, model, "cs", ["F_c", "X_w"], extra=start)
    pick = lambda r: dict(zip(np.round(r["time"], 9)[::-1], r["F_c"][::-1]))
    me_at, cs_at = pick(me), pick(cs)
    assert len(cs_at) == 1001 and set(cs_at) <= set(me_at)
    peak = max(abs(v) for v in cs_at.values())
    worst = max(abs(me_at[t] - cs_at[t]) for t in cs_at) / peak
    assert worst <= 1e-6, worst


@pytest.mark.parametrize("mode", ["cs", "cs-events"])
def test_fmusim_runs_the_vehicle(fmusim, tmp_path, mode):
    result = simulate(fmusim, tmp_path, "QuarterVehicle", mode, ["v", "distance"])
    assert result["v"][0] > 0 and np.all(np.diff(result["distance"]) >= 0)
