"""The FMI 3.0 FMUs (target/fmu3) through fmpy: validation, the terminals, Co-Simulation with
and without Event Mode against the same 40-digit references as the FMI 2.0 tests (the hybrid
system of reference.hybrid_simulate, the sampled-data loop of reference.ecu_simulate), the
early returns at the reference's switch times, serialised states continuing bit for bit, and
Model Exchange with CVODE against Co-Simulation."""
import ctypes
import os
import shutil
import zipfile
import xml.etree.ElementTree as ET

import numpy as np
import pytest
from fmpy import extract, read_model_description, simulate_fmu
from fmpy.fmi3 import FMU3Model, FMU3Slave
from fmpy.validation import validate_fmu

import reference as ref
import test_force
from test_contact import APPLY_RETRACT, DESIGNS, OUTPUTS
from test_fmus import ROOT, fmu, input_at, signal, worst_relative_error

FMU3_DIR = os.path.join(ROOT, "target", "fmu3")
ALL = ref.MODELS + ["QuarterVehicle"]


def fmu3(model):
    path = os.path.join(FMU3_DIR, model + ".fmu")
    assert os.path.exists(path), f"{path} is missing: run ./build_fmu.sh first"
    return path


@pytest.mark.parametrize("model", ALL)
def test_validate_fmu_finds_no_problem(model):
    assert validate_fmu(fmu3(model)) == []
    md = read_model_description(fmu3(model))
    assert md.fmiVersion == "3.0"
    # The same variables as the FMI 2.0 FMU, and time; the brakes' event indicator too.
    names2 = [v.name for v in read_model_description(fmu(model)).modelVariables]
    names3 = [v.name for v in md.modelVariables]
    extra = ["time"] + ([] if model == "QuarterVehicle" else ["contact_indicator"])
    assert names3 == names2 + extra


@pytest.mark.parametrize("model", ALL)
def test_the_archive_has_the_three_platforms_and_the_terminal(model):
    names = set(zipfile.ZipFile(fmu3(model)).namelist())
    for platform, suffix in [("x86_64-linux", "so"), ("x86_64-windows", "dll"),
                             ("aarch64-linux", "so")]:
        assert f"binaries/{platform}/{model}.{suffix}" in names, sorted(names)
    assert {"terminalsAndIcons/terminalsAndIcons.xml", "terminalsAndIcons/icon.png",
            "documentation/index.html"} <= names
    root = ET.fromstring(zipfile.ZipFile(fmu3(model)).read("terminalsAndIcons/terminalsAndIcons.xml"))
    (terminal,) = root.iter("Terminal")
    members = {m.get("memberName"): m.get("variableName") for m in terminal.iter("TerminalMemberVariable")}
    assert terminal.get("terminalKind") == "ewb.BrakeVehicle" and members == {"F_req": "F_req", "T_b": "T_b"}
    causality = {v.name: v.causality for v in read_model_description(fmu3(model)).modelVariables}
    # The brake takes the request and gives the torque; the vehicle the other way round.
    want = {"F_req": "output", "T_b": "input"} if model == "QuarterVehicle" else {"F_req": "input", "T_b": "output"}
    assert {n: causality[n] for n in members} == want


def run3(model, changes, **kw):
    return simulate_fmu(fmu3(model), stop_time=1.0, output_interval=1e-3,
                        input=signal(*APPLY_RETRACT), output=OUTPUTS, start_values=changes, **kw)


@pytest.mark.parametrize("design", DESIGNS)
@pytest.mark.parametrize("model", ref.MODELS)
def test_co_simulation_without_event_mode_matches_the_hybrid_reference(model, design):
    values, changes = DESIGNS[design]
    result = run3(model, changes)
    times = result["time"]
    expected = ref.hybrid_simulate(model, values, times, input_at(times, *APPLY_RETRACT))
    errors = worst_relative_error(result, expected, OUTPUTS)
    assert max(errors.values()) <= 1e-9, errors
    assert expected["switches"] >= 1


@pytest.mark.parametrize("design", DESIGNS)
@pytest.mark.parametrize("model", ref.MODELS)
def test_event_mode_returns_early_at_each_switch_of_the_reference(model, design):
    """With Event Mode and early return, fmpy's master stops where the pads touch or leave
    the disc: the early returns are the reference's switch times to 1e-9 s, and every output
    at every point reached (communication points and switches) is within 1e-9 of its peak."""
    values, changes = DESIGNS[design]
    result = run3(model, changes, use_event_mode=True, early_return_allowed=True)
    times, first = np.unique(np.asarray(result["time"]), return_index=True)
    rows = {name: np.asarray(result[name])[first] for name in OUTPUTS}
    grid = np.round(times / 1e-3) * 1e-3
    at_switch = np.abs(times - grid) > 1e-12
    expected = ref.hybrid_simulate(model, values, times, input_at(times, *APPLY_RETRACT))
    compare_with_switches(model, values, dict(rows, time=times), at_switch, expected)
    switches = np.asarray(expected["switch_times"])
    inside = switches[np.abs(switches - np.round(switches / 1e-3) * 1e-3) > 1e-12]
    early = times[at_switch]
    assert len(early) == len(inside) >= 1, (early, switches)
    assert np.max(np.abs(early - inside)) <= 1e-9, (early, inside)


def compare_with_switches(model, design, rows, at_switch, expected):
    """Every row within 1e-9 of each output's peak (on the regular points): at regular points
    against the reference there; at an early return at a switch against the reference an
    instant after its own switch, in the new mode. There an output may deviate further by what
    the state's deviation explains through the output map, sum_j |C_ij| |x_j - x_ref,j| (the
    40-digit C of the new mode): ROM 3's V_w, whose massless wedge follows the contact force
    at 8e12 1/s, is 8e12 m/s per m of X_w, and X_w at the nearest double time to a root is
    some 1e-20 m off 0 (V_w times an ulp of t), which is up to 1e-6 of V_w's peak."""
    # Each early return against the reference's switch nearest to it (the tests assert the
    # times agree to 1e-9 s), in the mode the reference switched to.
    inside = np.asarray(expected["switch_times"])
    times = np.asarray(rows["time"])[at_switch]
    nearest = [int(np.argmin(np.abs(inside - t))) for t in times]
    assert all(abs(inside[k] - t) <= 1e-9 for k, t in zip(nearest, times)), (times, inside)
    states = ref.model_states(model)
    after = {name: np.asarray(expected["at_switch"][name])[nearest] for name in OUTPUTS}
    lifted_after = [expected["lifted_after"][k] for k in nearest]
    C = {flag: ref.matrices(model, design, lifted=flag)[2] for flag in (False, True)}
    deviation = np.array([[abs(rows[x][at_switch][k] - after[x][k]) for x in states]
                          for k in range(len(times))])
    errors = {}
    for name in OUTPUTS:
        got = np.asarray(rows[name])
        want = np.asarray(expected[name])
        peak = np.max(np.abs(want[~at_switch]))
        at_points = np.abs(got[~at_switch] - want[~at_switch]) / peak
        if name in ("T_b", "V_drive"):
            explained = np.zeros(len(times))
        else:
            i = ref.OUTPUTS.index(name)
            explained = np.array([
                sum(abs(float(C[bool(f)][i, j])) * deviation[k][j] for j in range(len(states)))
                for k, f in enumerate(lifted_after)])
        at_events = np.maximum(np.abs(got[at_switch] - after[name]) - explained, 0.0) / peak
        errors[name] = max(np.max(at_points), np.max(at_events, initial=0.0))
    assert max(errors.values()) <= 1e-9, errors


def slave3(model, name, **instantiate):
    path = fmu3(model)
    md = read_model_description(path)
    unzipped = extract(path)
    slave = FMU3Slave(guid=md.guid, unzipDirectory=unzipped,
                      modelIdentifier=md.coSimulation.modelIdentifier, instanceName=name)
    slave.instantiate(**instantiate)
    vr = {v.name: v.valueReference for v in md.modelVariables}
    return slave, vr, unzipped


def force_cosim(model, h, values, event_mode):
    """test_force's master for FMI 3.0: F_req set before each step (FMI 3.0 has no input
    derivatives: with event mode, set again in Event Mode at each ECU instant a step returns
    early at). Returns the outputs at every point reached."""
    slave, vr, unzipped = slave3(model, "ecu3", eventModeUsed=event_mode,
                                 earlyReturnAllowed=event_mode)
    request = lambda t: float(test_force.request(t))
    try:
        slave.setInt64([vr["control"]], [2])
        for name, value in values.items():
            if name == "x_gap" or name in ref.PAPER or name in ref.GAINS:
                slave.setFloat64([vr[name]], [value])
        slave.enterInitializationMode(startTime=0.0)
        slave.setFloat64([vr["F_req"]], [0.0])
        slave.exitInitializationMode()
        if event_mode:
            slave.updateDiscreteStates()
            slave.enterStepMode()
        names = [vr[n] for n in OUTPUTS]
        times, rows = [0.0], [slave.getFloat64(names)]
        n = round(test_force.STOP / h)
        t = 0.0
        for j in range(n):
            end = (j + 1) * h
            while True:
                slave.setFloat64([vr["F_req"]], [request(t)])
                event, _, early, last = slave.doStep(t, end - t)
                t = last if early else end
                times.append(t)
                rows.append(slave.getFloat64(names))
                if event:
                    slave.enterEventMode()
                    slave.setFloat64([vr["F_req"]], [request(t)])
                    slave.updateDiscreteStates()
                    slave.enterStepMode()
                if not early:
                    break
        slave.terminate()
    finally:
        slave.freeInstance()
        shutil.rmtree(unzipped, ignore_errors=True)
    out = np.array(rows)
    result = {name: out[:, i] for i, name in enumerate(OUTPUTS)}
    result["time"] = np.array(times)
    return result


@pytest.mark.parametrize("event_mode,steps", [(False, 1), (False, 4), (True, 16)],
                         ids=["T_ctrl/4", "T_ctrl", "4 T_ctrl, event mode"])
@pytest.mark.parametrize("design", test_force.DESIGNS)
@pytest.mark.parametrize("model", ref.MODELS)
def test_force_mode_matches_the_sampled_data_reference(model, design, event_mode, steps):
    """Within 1e-9 of each output's peak; with event mode, a step of 4 T_ctrl returns early at
    each ECU instant (and at each switch), exactly at the instant."""
    h = steps * test_force.T_CTRL / 4
    values, changes, x_gap, gains = test_force.DESIGNS[design]
    result = force_cosim(model, h, changes, event_mode)
    times = result["time"]
    expected = ref.ecu_simulate(model, values, times, test_force.request, gains, x_gap=x_gap)
    # Every row lies on the master's grid or an ECU instant, but for early returns at switches.
    period = min(h, test_force.T_CTRL)
    at_switch = np.abs(times - np.round(times / period) * period) > 1e-12
    compare_with_switches(model, values, result, at_switch, expected)
    if event_mode:
        instants = np.arange(round(test_force.STOP / test_force.T_CTRL) + 1) * test_force.T_CTRL
        assert set(np.round(instants, 12)) <= set(np.round(times, 12))


@pytest.mark.parametrize("model", ["EwbBenchmark", "EwbRom3", "EwbRom6"])
def test_a_serialised_state_continues_bit_for_bit(model):
    """Through fmi3SerializeFMUState and fmi3DeserializeFMUState, in Event Mode at an early
    return: the restored instance continues bit for bit like the original."""
    slave, vr, unzipped = slave3(model, "blob3", eventModeUsed=True, earlyReturnAllowed=True)
    names = [vr[n] for n in OUTPUTS]
    try:
        slave.enterInitializationMode(startTime=0.0)
        slave.exitInitializationMode()
        slave.updateDiscreteStates()
        slave.enterStepMode()
        t, voltage = 0.0, 12.0
        while True:
            slave.setFloat64([vr["V_m"]], [voltage])
            event, _, early, t = slave.doStep(t, 1e-3)
            voltage = -12.0 if t >= 0.1 else 12.0
            if event:
                break
        slave.enterEventMode()
        blob = slave.serializeFMUState(slave.getFMUState())

        def go_on():
            slave.updateDiscreteStates()
            slave.enterStepMode()
            trace, now = [], t
            for _ in range(300):
                slave.setFloat64([vr["V_m"]], [-12.0 if now < 0.35 else 12.0])
                event, _, early, now = slave.doStep(now, 1e-3)
                trace.append([now] + slave.getFloat64(names))
                if event:
                    slave.enterEventMode()
                    slave.updateDiscreteStates()
                    slave.enterStepMode()
            return np.array(trace)

        first = go_on()
        slave.setFMUState(slave.deserializeFMUState(blob))
        again = go_on()
        assert first.tobytes() == again.tobytes()
    finally:
        slave.freeInstance()
        shutil.rmtree(unzipped, ignore_errors=True)


@pytest.mark.parametrize("model", ref.MODELS)
def test_model_exchange_with_cvode_agrees_with_co_simulation(model):
    """As the FMI 2.0 test does: CVODE locates the switches through the event indicator
    variable, within 1e-6 of the peak of the exact Co-Simulation."""
    cs = run3(model, {})
    me = simulate_fmu(fmu3(model), fmi_type="ModelExchange", stop_time=1.0, output_interval=1e-3,
                      relative_tolerance=1e-10, input=signal(*APPLY_RETRACT), output=OUTPUTS,
                      record_events=False)
    assert len(me) == len(cs)
    peak = np.max(np.abs(cs["F_c"]))
    assert np.max(np.abs(me["F_c"] - cs["F_c"])) <= 1e-6 * peak
    assert np.min(me["F_c"]) >= 0.0


@pytest.mark.parametrize("version", ["fmu", "fmu3"])
@pytest.mark.parametrize("model", ref.MODELS)
def test_model_exchange_runs_at_fmpys_defaults_in_both_versions(model, version):
    """An importer's default run: fmpy's CVODE at its default tolerance and output interval,
    12 V for 0.3 s then -12 V (lift-off) over 2 s, must finish in either version's FMU (issue
    32 found the FMI 3.0 FMUs of four models stopped with "mxstep steps taken" after the
    lift-off, where their FMI 2.0 FMUs, whose nominals are 1, passed; not reproduced on this
    machine's fmpy 0.3.32), and give the pads' physics: F_c >= 0, the pads off at the end."""
    rows = [(0.0, 12.0), (0.3, 12.0), (0.3, -12.0), (2.0, -12.0)]
    step = np.array(rows, dtype=[("time", float), ("V_m", float)])
    path = os.path.join(ROOT, "target", version, model + ".fmu")
    r = simulate_fmu(path, fmi_type="ModelExchange", stop_time=2.0, input=step,
                     output=["F_c", "X_w"])
    assert r["time"][-1] == pytest.approx(2.0)
    assert np.min(r["F_c"]) >= 0.0 and np.max(r["F_c"]) > 1e3
    assert r["F_c"][-1] == 0.0 and r["X_w"][-1] < 0.0


@pytest.mark.parametrize("model", ["EwbBenchmark", "EwbRom5"])
def test_the_states_nominals_are_declared_and_answered(model):
    md = read_model_description(fmu3(model))
    unzipped = extract(fmu3(model))
    m = FMU3Model(guid=md.guid, unzipDirectory=unzipped,
                  modelIdentifier=md.modelExchange.modelIdentifier, instanceName="nominals")
    try:
        m.instantiate()
        m.enterInitializationMode(startTime=0.0)
        m.exitInitializationMode()
        n = m.getNumberOfContinuousStates()
        buffer = (ctypes.c_double * n)()
        m.getNominalsOfContinuousStates(buffer, n)
        nominals = list(buffer)
    finally:
        m.freeInstance()
        shutil.rmtree(unzipped, ignore_errors=True)
    derivatives = [v for v in md.modelVariables if v.derivative is not None]
    want = [float(v.derivative.nominal) for v in derivatives]
    assert list(nominals) == want and 100.0 in want, (nominals, want)


@pytest.mark.parametrize("model", ["EwbBenchmark", "EwbRom5"])
def test_model_exchange_samples_at_time_events(model):
    """As test_force.py's FMI 2.0 test: fmpy's CVODE stops at each ECU instant, which the FMU
    gives as nextEventTime of fmi3UpdateDiscreteStates; in Event Mode the ECU samples.
    Against the sampled-data reference to the solver's tolerance (1e-5 of peak). At 1e-9, not
    FMI 2.0's 1e-10: fmpy's absolute tolerance is the nominal times the relative one, 1000
    times tighter on X_w than with FMI 2.0's nominal 1, and at 1e-10 CVODE reaches its step
    limit in the benchmark's bouncing re-contact (measured)."""
    values, changes, x_gap, gains = test_force.DESIGNS["fast motor, clearance"]
    me = simulate_fmu(fmu3(model), fmi_type="ModelExchange", stop_time=test_force.STOP,
                      output_interval=1e-3, relative_tolerance=1e-9, input=test_force.ME_REQUEST,
                      output=OUTPUTS, start_values=dict(changes, control=2), record_events=False)
    expected = ref.ecu_simulate(model, values, me["time"], test_force.me_request, gains,
                                x_gap=x_gap)
    errors = worst_relative_error(me, expected, ["F_c", "X_w", "theta_m", "omega_m"])
    assert max(errors.values()) <= 1e-5, errors
    assert expected["switches"] >= 2 and np.min(me["F_c"]) >= 0.0
