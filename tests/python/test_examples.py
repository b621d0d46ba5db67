"""fmi-export's example FMUs (crates/fmi-export/src/examples), target/examples/fmi2|fmi3 from
./build_fmu.sh, against their exact solutions: Dahlquist's x = e^(-t), BouncingBall's impacts
at t_1 = sqrt(2 h_0 / |g|) and every later flight 2 e^n v_1 / |g| long, its height the
parabola between them; in FMI 2.0 Co-Simulation, FMI 3.0 with and without Event Mode (early
return), and Model Exchange with fmpy's CVODE."""
import functools
import math
import os

import numpy as np
import pytest
from fmpy import simulate_fmu
from fmpy.validation import validate_fmu

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..")
G, E, H0, V_MIN = 9.81, 0.7, 1.0, 0.1


def example(version, name):
    path = os.path.join(ROOT, "target", "examples", f"fmi{version}", f"{name}.fmu")
    if not os.path.exists(path):
        pytest.fail(f"{path} is missing: run ./build_fmu.sh")
    return path


@functools.cache
def impacts():
    """The closed form: each impact's time and the rebound speed after it (0 at rest)."""
    v1 = math.sqrt(2 * G * H0)
    times, speeds = [math.sqrt(2 * H0 / G)], []
    n = 1
    while True:
        rebound = E**n * v1
        if rebound < V_MIN:
            speeds.append(0.0)
            return tuple(times), tuple(speeds)
        speeds.append(rebound)
        times.append(times[-1] + 2 * rebound / G)
        n += 1


def exact_height(t):
    times, speeds = impacts()
    if t < times[0]:
        return H0 - G * t * t / 2
    k = max(i for i, ti in enumerate(times) if ti <= t)
    s = t - times[k]
    return max(speeds[k] * s - G * s * s / 2, 0.0) if speeds[k] > 0 else 0.0


@pytest.mark.parametrize("version", [2, 3])
@pytest.mark.parametrize("name", ["Dahlquist", "BouncingBall"])
def test_the_examples_pass_fmpys_validation(version, name):
    assert validate_fmu(example(version, name)) == []


@pytest.mark.parametrize("version", [2, 3])
@pytest.mark.parametrize("step", [0.1, 1e-3])
def test_dahlquist_co_simulation_is_the_exponential(version, step):
    r = simulate_fmu(example(version, "Dahlquist"), stop_time=10, output_interval=step)
    t, x = r["time"], r["x"]
    assert len(t) == round(10 / step) + 1
    assert np.max(np.abs(x / np.exp(-t) - 1)) < 1e-13


@pytest.mark.parametrize("version", [2, 3])
def test_dahlquist_model_exchange_is_the_exponential_to_cvodes_tolerance(version):
    r = simulate_fmu(example(version, "Dahlquist"), fmi_type="ModelExchange", stop_time=10,
                     output_interval=0.1, relative_tolerance=1e-8)
    # CVODE's global error: within 100 tolerances (1.1e-7 measured; its absolute tolerance
    # dominates once x is small).
    assert np.max(np.abs(r["x"] - np.exp(-r["time"]))) < 100 * 1e-8


@pytest.mark.parametrize("version", [2, 3])
@pytest.mark.parametrize("step", [1e-2, 0.37])
def test_bouncing_ball_co_simulation_follows_the_parabola(version, step):
    """Every communication point on the parabola, and each impact time (found from the
    height and speed at the first point after it) within 1e-12 s."""
    r = simulate_fmu(example(version, "BouncingBall"), stop_time=3, output_interval=step)
    t, h, v = r["time"], r["h"], r["v"]
    worst = max(abs(hi - exact_height(ti)) for ti, hi in zip(t, h))
    assert worst < 1e-12, worst
    times, speeds = impacts()
    found = 0
    for k, t_n in enumerate(times[:-1]):
        after = [i for i, ti in enumerate(t) if t_n < ti < times[k + 1]]
        if not after:
            continue
        i = after[0]
        # After the impact, with s = t - t_n: v = v_n - |g| s and h = v_n s - |g| s^2/2,
        # so h = v s + |g| s^2/2.
        s = (math.sqrt(v[i] ** 2 + 2 * G * h[i]) - v[i]) / G
        assert abs(t[i] - s - t_n) < 1e-12, (k, t[i] - s, t_n)
        found += 1
    assert found >= (6 if step < 0.1 else 1)
    assert h[-1] == 0 and v[-1] == 0, "at rest after its last impact"


def test_bouncing_ball_fmi3_event_mode_returns_at_each_impact():
    r = simulate_fmu(example(3, "BouncingBall"), stop_time=3, output_interval=0.01,
                     early_return_allowed=True, use_event_mode=True)
    t, h = r["time"], r["h"]
    off_grid = sorted({ti for ti in t if abs(ti * 100 - round(ti * 100)) > 1e-6})
    times, _ = impacts()
    assert len(off_grid) == len(times)
    assert max(abs(a - b) for a, b in zip(off_grid, times)) < 1e-12
    assert max(abs(hi - exact_height(ti)) for ti, hi in zip(t, h)) < 1e-12


@pytest.mark.parametrize("version", [2, 3])
def test_bouncing_ball_model_exchange_to_cvodes_tolerance(version):
    r = simulate_fmu(example(version, "BouncingBall"), fmi_type="ModelExchange", stop_time=3,
                     output_interval=0.01, relative_tolerance=1e-8)
    t, h = r["time"], r["h"]
    assert max(abs(hi - exact_height(ti)) for ti, hi in zip(t, h)) < 1e-5
    assert abs(h[-1]) < 1e-12, "at rest on the floor"
