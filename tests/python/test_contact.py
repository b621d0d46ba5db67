"""Unilateral contact, clearance and the supply limit: the seven FMUs through fmpy against an
independent 40-digit reference of the hybrid system (reference.hybrid_simulate), which
finds every lift-off and re-contact on its own."""
import numpy as np
import pytest
from fmpy import simulate_fmu

import reference as ref
from test_fmus import fmu, input_at, signal, worst_relative_error

OUTPUTS = ["F_c", "T_b", "X_w", "V_w", "theta_m", "omega_m", "I_m", "V_drive"]
# A design nobody tuned to (as in test_fmus.py).
OTHER = dict(ref.PAPER, K_a=5e8, mu=0.3, D_a=20.0, L_m=5e-3, actuation=1, n_faces=4, r_eff=0.15)
OTHER_CHANGES = {k: OTHER[k] for k in ("K_a", "mu", "D_a", "L_m", "actuation", "n_faces", "r_eff")}
DESIGNS = {"paper": (ref.PAPER, {}), "other": (OTHER, OTHER_CHANGES)}
# Apply, retract, apply again: the pads leave the disc and touch it again within 1 s.
APPLY_RETRACT = ([0.0, 0.1, 0.35], [12.0, -12.0, 12.0])
SWITCHES = []


def worst(result, expected):
    """Per output (V_drive included): the largest deviation, relative to the output's peak."""
    return worst_relative_error(result, expected, OUTPUTS)


def run(model, jumps, values, stop, interval, start_values=None, **kw):
    return simulate_fmu(fmu(model), stop_time=stop, output_interval=interval,
                        input=signal(jumps, values), output=OUTPUTS,
                        start_values=start_values or {}, **kw)


def check(model, result, design, jumps, values, **kw):
    times = result["time"]
    expected = ref.hybrid_simulate(model, design, times, input_at(times, jumps, values), **kw)
    errors = worst(result, expected)
    assert max(errors.values()) <= 1e-9, errors
    assert np.min(result["F_c"]) >= 0.0 and np.min(result["T_b"]) >= 0.0
    SWITCHES.append(expected["switches"])
    return expected


@pytest.mark.parametrize("design", DESIGNS)
@pytest.mark.parametrize("model", ref.MODELS)
def test_lift_off_and_re_contact_match_the_hybrid_reference(model, design):
    values, changes = DESIGNS[design]
    result = run(model, *APPLY_RETRACT, 1.0, 1e-3, changes)
    expected = check(model, result, values, *APPLY_RETRACT)
    assert expected["switches"] >= (2 if design == "paper" else 1), expected["switches"]
    # Lifted, the caliper exerts no force: F_c is exactly 0 where X_w < 0.
    lifted = np.asarray(result["X_w"]) < 0
    assert lifted.any() and np.all(np.asarray(result["F_c"])[lifted] == 0.0)


@pytest.mark.parametrize("start", [{"X_w": 1e-7, "V_w": 0.05}, {"X_w": 2e-6, "V_w": -0.05}])
@pytest.mark.parametrize("model", ["EwbBenchmark", "EwbRom1", "EwbRom2", "EwbRom4"])
def test_a_bouncing_wedge_switches_many_times_within_each_step(model, start):
    """Started just on the disc with a fast wedge, the barely damped 50,000 rad/s wedge mode
    bounces the pads on and off the disc about 16 times per 1 ms step: every switch counts."""
    result = run(model, [0.0], [0.0], 0.01, 1e-3, start)
    times = result["time"]
    expected = ref.hybrid_simulate(model, ref.PAPER, times, [0.0] * len(times), start=start)
    errors = worst(result, expected)
    assert max(errors.values()) <= 1e-9, errors
    assert expected["switches"] >= 10 * (len(times) - 1), expected["switches"]
    assert np.min(result["F_c"]) >= 0.0
    SWITCHES.append(expected["switches"])


@pytest.mark.parametrize("model", ref.MODELS)
def test_random_voltage_at_random_step_sizes_across_contact(model):
    """Random voltages held over random spans, read at a random output interval: partial
    steps at every jump, lift-off whenever the voltage turns negative from rest."""
    rng = np.random.default_rng(sum(map(ord, model)))
    jumps = list(np.concatenate([[0.0], np.sort(rng.uniform(0.0, 0.6, 12))]))
    values = list(rng.uniform(-12.0, 12.0, len(jumps)))
    interval = float(rng.uniform(0.5e-3, 3e-3))
    result = run(model, jumps, values, 0.6, interval)
    steps = np.diff(result["time"])
    assert steps.min() < 0.5 * steps.max(), "the jumps must force partial steps"
    check(model, result, ref.PAPER, jumps, values)


@pytest.mark.parametrize("model", ref.MODELS)
def test_clearance_starts_lifted_and_closes(model):
    """x_gap = 20 um off the disc at rest: the pads travel the gap, then clamp."""
    result = run(model, [0.0], [12.0], 0.5, 1e-3, {"x_gap": 2e-5})
    expected = check(model, result, ref.PAPER, [0.0], [12.0], x_gap=2e-5)
    assert expected["switches"] == 1
    assert result["X_w"][0] == pytest.approx(-2e-5, rel=1e-15)
    assert result["F_c"][0] == 0.0 and result["F_c"][-1] > 100.0


@pytest.mark.parametrize("model", ref.MODELS)
def test_the_supply_limit_clamps_and_warns_once(model, capfd):
    # fmpy's default logger prints the FMU's messages (a logger of one's own is not used:
    # fmpy 0.3.32 keeps calling it after the simulation, through its logger proxy).
    jumps, values = [0.0, 0.2], [30.0, -1000.0]
    result = run(model, jumps, values, 0.4, 1e-3)
    check(model, result, ref.PAPER, jumps, values, v_max=12.0)
    assert set(np.asarray(result["V_drive"])) <= {12.0, -12.0}
    printed = capfd.readouterr().out
    warnings = [line for line in printed.splitlines() if "exceeds the supply limit" in line]
    assert len(warnings) == 1, printed
    assert warnings[0].startswith("[WARNING]") and "V_m = 30.0 V exceeds" in warnings[0]


@pytest.mark.parametrize("model", ref.MODELS)
def test_the_reports_step_input_never_lifts_the_pads(model):
    """The ROM accuracy report's 12 V step: no switch, so its numbers are the linear ones."""
    times = np.linspace(0.0, 2.0, 2001)
    expected = ref.hybrid_simulate(model, ref.PAPER, times, [12.0] * len(times))
    linear = ref.simulate(model, ref.PAPER, times, [12.0] * len(times))
    assert expected["switches"] == 0
    assert expected["F_c"] == linear["F_c"]


def test_linear_contact_is_the_papers_law():
    """contact = 1: the brake pulls (F_c < 0) as the paper's equations say."""
    result = run("EwbRom6", *APPLY_RETRACT, 1.0, 1e-3, {"contact": 1})
    times = result["time"]
    expected = ref.simulate("EwbRom6", ref.PAPER, times, input_at(times, *APPLY_RETRACT))
    assert np.min(result["F_c"]) < -100.0
    assert np.max(np.abs(result["F_c"] - np.asarray(expected["F_c"]))) <= 1e-9 * np.max(
        np.abs(expected["F_c"]))


@pytest.mark.parametrize("model", ref.MODELS)
def test_model_exchange_switches_at_its_events_and_agrees_with_co_simulation(model):
    """fmpy's CVODE locates X_w = 0 through the event indicator; the mode switches in Event
    Mode. Agreement with the exact Co-Simulation to the solver's tolerance."""
    cs = run(model, *APPLY_RETRACT, 1.0, 1e-3)
    me = simulate_fmu(fmu(model), fmi_type="ModelExchange", stop_time=1.0, output_interval=1e-3,
                      relative_tolerance=1e-10, input=signal(*APPLY_RETRACT), output=OUTPUTS,
                      record_events=False)
    assert len(me) == len(cs)
    peak = np.max(np.abs(cs["F_c"]))
    assert np.max(np.abs(me["F_c"] - cs["F_c"])) <= 1e-6 * peak
    assert np.min(me["F_c"]) >= 0.0
    lifted = np.asarray(me["X_w"]) < -1e-9
    assert lifted.any() and np.all(np.asarray(me["F_c"])[lifted] == 0.0)


def test_the_tests_saw_switches():
    """The number of lift-offs and re-contacts the hybrid tests above went through."""
    assert sum(SWITCHES) >= 1000, SWITCHES
    print(f"switches in the contact tests: {sum(SWITCHES)} over {len(SWITCHES)} runs")
