"""Force-request mode (control = force): the brake ECU's sampled controller inside the seven
FMUs, stepped by fmpy with three communication steps, against an independent 40-digit
reference of the sampled-data loop (reference.ecu_simulate)."""
import math
import shutil

import mpmath as mp
import numpy as np
import pytest
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave

import reference as ref
from test_fmus import fmu, worst_relative_error

OUTPUTS = ["F_c", "T_b", "X_w", "V_w", "theta_m", "omega_m", "I_m", "V_drive"]
T_CTRL = ref.GAINS["T_ctrl"]
# A faster motor (a tenth of the inertia, a fifth of the inductance) with a clearance of
# 0.1 mm and less speed damping (Kw = 0.5): on release the pads lift off the disc and the ECU
# holds the motor at its rest angle; then they close the gap again.
FAST = dict(ref.PAPER, J_m=7.094e-4, L_m=4.6e-3)
DESIGNS = {
    "paper": (ref.PAPER, {}, 0.0, ref.GAINS),
    "fast motor, clearance": (FAST, {"J_m": 7.094e-4, "L_m": 4.6e-3, "x_gap": 1e-4, "Kw": 0.5},
                              1e-4, dict(ref.GAINS, Kw=0.5)),
}
# The request: a ramp to 4 kN in 0.2 s, held, released at 0.8 s, 1.5 kN from 1 s. Every
# change lies on a multiple of 4 T_ctrl, so each communication step lies in one segment.
SEGMENTS = [(0.0, 0.0, 4000 / 0.2), (0.2, 4000.0, 0.0), (0.8, 0.0, 0.0), (1.0, 1500.0, 0.0)]
STOP = 1.4


def segment(t):
    return next(s for s in reversed(SEGMENTS) if t >= s[0] - 1e-12)


def request(t):
    start, value, slope = segment(float(t))
    return mp.mpf(value) + mp.mpf(slope) * (t - mp.mpf(start))


def cosim(model, h, values):
    """A fixed-step master: F_req and its slope set before each step; outputs after it."""
    path = fmu(model)
    md = read_model_description(path)
    vr = {v.name: v.valueReference for v in md.modelVariables}
    unzipped = extract(path)
    slave = FMU2Slave(guid=md.guid, unzipDirectory=unzipped,
                      modelIdentifier=md.coSimulation.modelIdentifier, instanceName="ecu")
    try:
        slave.instantiate()
        slave.setInteger([vr["control"]], [2])
        for name, value in values.items():
            slave.setReal([vr[name]], [value])
        slave.setupExperiment(startTime=0.0)
        slave.enterInitializationMode()
        slave.setReal([vr["F_req"]], [0.0])
        slave.exitInitializationMode()
        names = [vr[n] for n in OUTPUTS]
        rows = [slave.getReal(names)]
        n = round(STOP / h)
        for j in range(n):
            t = j * h
            start, value, slope = segment(t)
            slave.setReal([vr["F_req"]], [value + slope * (t - start)])
            slave.setRealInputDerivatives([vr["F_req"]], [1], [slope])
            slave.doStep(t, h)  # fmpy raises on an error
            rows.append(slave.getReal(names))
        slave.terminate()
    finally:
        slave.freeInstance()
        shutil.rmtree(unzipped, ignore_errors=True)
    out = np.array(rows)
    result = {name: out[:, i] for i, name in enumerate(OUTPUTS)}
    result["time"] = np.arange(n + 1) * h
    return result


REFERENCES = {}


def reference(model, design):
    """The reference on the finest grid (T_ctrl/4); the coarser grids are subsets of it."""
    if (model, design) not in REFERENCES:
        values, _, x_gap, gains = DESIGNS[design]
        times = np.arange(round(STOP / (T_CTRL / 4)) + 1) * (T_CTRL / 4)
        REFERENCES[(model, design)] = ref.ecu_simulate(model, values, times, request, gains,
                                                       x_gap=x_gap)
    return REFERENCES[(model, design)]


@pytest.mark.parametrize("steps", [1, 4, 16], ids=["T_ctrl/4", "T_ctrl", "4 T_ctrl"])
@pytest.mark.parametrize("design", DESIGNS)
@pytest.mark.parametrize("model", ref.MODELS)
def test_force_mode_matches_the_sampled_data_reference(model, design, steps):
    """Within 1e-9 of each output's peak for h = T_ctrl/4, T_ctrl and 4 T_ctrl: the result does
    not depend on how the master cuts time."""
    h = steps * T_CTRL / 4
    result = cosim(model, h, DESIGNS[design][1])
    full = reference(model, design)
    expected = {k: v[::steps] for k, v in full.items() if isinstance(v, list)}
    errors = worst_relative_error(result, expected, OUTPUTS)
    assert max(errors.values()) <= 1e-9, errors
    # The request is tracked, the brake never pulls, and with a clearance the pads lift on
    # release and close the gap on the next request.
    f_c = result["F_c"]
    assert abs(f_c[round(0.8 / h)] - 4000) < 0.1 * 4000, f_c[round(0.8 / h)]
    assert np.min(f_c) >= 0.0 and np.max(np.abs(result["V_drive"])) <= 12.0
    if DESIGNS[design][2]:
        assert full["switches"] >= 2 and f_c[round(1.1 / h)] == 0.0 and f_c[-1] > 100.0


# Model Exchange: the request's jumps lie between instants (a solver's input at a jump is
# its own choice), and the solver is told nothing but the FMU's next time event.
ME_REQUEST = np.array([(0.0, 0.0), (0.2, 4000.0), (0.8005, 4000.0), (0.8005, 0.0),
                       (1.0005, 0.0), (1.0005, 1500.0), (STOP, 1500.0)],
                      dtype=[("time", np.float64), ("F_req", np.float64)])


def me_request(t):
    times, values = ME_REQUEST["time"], ME_REQUEST["F_req"]
    k = max(i for i in range(len(times)) if times[i] <= t)
    if k + 1 < len(times) and times[k + 1] > times[k]:
        a, b = mp.mpf(float(times[k])), mp.mpf(float(times[k + 1]))
        return values[k] + (values[k + 1] - values[k]) * (t - a) / (b - a)
    return mp.mpf(float(values[k]))


@pytest.mark.parametrize("model", ["EwbBenchmark", "EwbRom5"])
def test_model_exchange_samples_at_time_events(model):
    """fmpy's CVODE stops at each instant because the FMU reports it as the next time event
    (fmi2EventInfo.nextEventTime); in Event Mode the ECU samples. Against the reference to
    the solver's tolerance: an instant missed or moved would change the held voltage by volts."""
    from fmpy import simulate_fmu
    values, changes, x_gap, gains = DESIGNS["fast motor, clearance"]
    me = simulate_fmu(fmu(model), fmi_type="ModelExchange", stop_time=STOP, output_interval=1e-3,
                      relative_tolerance=1e-10, input=ME_REQUEST, output=OUTPUTS,
                      start_values=dict(changes, control=2), record_events=False)
    expected = ref.ecu_simulate(model, values, me["time"], me_request, gains, x_gap=x_gap)
    errors = worst_relative_error(me, expected, ["F_c", "X_w", "theta_m", "omega_m"])
    assert max(errors.values()) <= 1e-5, errors
    assert expected["switches"] >= 2 and np.min(me["F_c"]) >= 0.0
