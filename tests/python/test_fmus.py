"""The seven FMUs through fmpy: validation, and simulate_fmu against an independent
extended-precision reference (reference.py)."""
import os

import conftest
import numpy as np
import pytest
from fmpy import simulate_fmu
from fmpy.validation import validate_fmu

import reference as ref

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
FMU_DIR = os.path.join(ROOT, "target", "fmu")
ALL_OUTPUTS = ["F_c", "T_b", "X_w", "V_w", "theta_m", "omega_m", "I_m"]


def fmu(model):
    path = os.path.join(FMU_DIR, model + ".fmu")
    assert os.path.exists(path), f"{path} is missing: run ./build_fmu.sh first"
    return path


def signal(times, values):
    """A piecewise-constant input for fmpy: value[k] from times[k] on (repeated time
    entries make fmpy step exactly to each jump)."""
    rows = [(times[0], values[0])]
    for t, v_before, v in zip(times[1:], values[:-1], values[1:]):
        rows += [(t, v_before), (t, v)]
    rows.append((1e9, values[-1]))
    return np.array(rows, dtype=[("time", np.float64), ("V_m", np.float64)])


def worst_relative_error(result, expected, names=ALL_OUTPUTS):
    """Per output: the largest deviation over all samples, relative to the output's peak."""
    errors = {}
    for name in names:
        got = np.asarray(result[name])
        want = np.asarray(expected[name])
        peak = np.max(np.abs(want))
        errors[name] = np.max(np.abs(got - want)) / peak if peak > 0 else np.max(np.abs(got))
    # The figure of the run, for target/measured/accuracy.md (conftest.py).
    conftest.record(max(errors.values()))
    return errors


def input_at(times, jump_times, values):
    """The input held over each [times[k], times[k+1]]: the value in force just after times[k]."""
    idx = np.searchsorted(np.asarray(jump_times), np.asarray(times), side="right") - 1
    return [values[i] for i in idx]


@pytest.mark.parametrize("model", ref.MODELS)
def test_validate_fmu_finds_no_problem(model):
    assert validate_fmu(fmu(model)) == []


@pytest.mark.parametrize("model", ref.MODELS)
def test_12_v_step_matches_the_reference(model):
    result = simulate_fmu(fmu(model), stop_time=2.0, output_interval=1e-3,
                          input=signal([0.0], [12.0]), output=ALL_OUTPUTS)
    times = result["time"]
    assert len(times) == 2001 and times[-1] == 2.0
    expected = ref.simulate(model, ref.PAPER, times, [12.0] * len(times))
    errors = worst_relative_error(result, expected)
    assert max(errors.values()) <= 1e-9, errors


@pytest.mark.parametrize("model", ref.MODELS)
def test_random_voltage_at_random_step_sizes(model):
    rng = np.random.default_rng(sum(map(ord, model)))
    jumps = np.concatenate([[0.0], np.sort(rng.uniform(0.0, 0.6, 12))])
    values = list(rng.uniform(-12.0, 12.0, len(jumps)))
    interval = float(rng.uniform(0.5e-3, 3e-3))
    # The paper's linear law (the unilateral one, which lifts the pads here, is
    # test_contact.py's).
    result = simulate_fmu(fmu(model), stop_time=0.6, output_interval=interval,
                          input=signal(list(jumps), values), output=ALL_OUTPUTS,
                          start_values={"contact": 1})
    times = result["time"]
    steps = np.diff(times)
    assert steps.min() < 0.5 * steps.max(), "the jumps must force partial steps"
    expected = ref.simulate(model, ref.PAPER, times, input_at(times, jumps, values))
    errors = worst_relative_error(result, expected)
    assert max(errors.values()) <= 1e-9, errors


@pytest.mark.parametrize("model", ref.MODELS)
def test_start_values_change_the_design(model):
    design = dict(ref.PAPER, K_a=5e8, mu=0.3, D_a=20.0, L_m=5e-3, actuation=1,
                  n_faces=4, r_eff=0.15)
    changes = {k: design[k] for k in ("K_a", "mu", "D_a", "L_m", "actuation", "n_faces", "r_eff")}
    result = simulate_fmu(fmu(model), stop_time=1.0, output_interval=1e-3,
                          input=signal([0.0], [12.0]), output=ALL_OUTPUTS,
                          start_values=changes)
    times = result["time"]
    expected = ref.simulate(model, design, times, [12.0] * len(times))
    errors = worst_relative_error(result, expected)
    assert max(errors.values()) <= 1e-9, errors
    paper = ref.simulate(model, ref.PAPER, times, [12.0] * len(times))
    assert abs(expected["F_c"][-1] - paper["F_c"][-1]) > 0.01 * abs(paper["F_c"][-1])


@pytest.mark.parametrize("rom, full", [("EwbRom2", "EwbBenchmark"), ("EwbRom4", "EwbRom1")])
def test_a_rom_equals_its_parent_without_axial_damping(rom, full):
    """ROM 2 ignores D_a, so it equals the benchmark run with D_a = 0 on every output;
    likewise ROM 4 and ROM 1."""
    kwargs = dict(stop_time=1.0, output_interval=1e-3, input=signal([0.0, 0.5], [12.0, -6.0]),
                  output=ALL_OUTPUTS)
    a = simulate_fmu(fmu(rom), start_values={"D_a": 50.0}, **kwargs)
    b = simulate_fmu(fmu(full), start_values={"D_a": 0.0}, **kwargs)
    for name in ALL_OUTPUTS:
        scale = np.max(np.abs(b[name]))
        assert np.max(np.abs(a[name] - b[name])) <= 1e-12 * scale, name
