"""A second, independent importer: the Open Simulation Platform's libcosim (libcosimpy from
PyPI, built on FMI Library; it passes a NULL resource location) steps all seven FMUs, and
its results are compared with fmpy's."""
import numpy as np
import pytest
from fmpy import read_model_description, simulate_fmu
from libcosimpy.CosimExecution import CosimExecution
from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
from libcosimpy.CosimManipulator import CosimManipulator
from libcosimpy.CosimObserver import CosimObserver
from libcosimpy.CosimSlave import CosimLocalSlave

import reference as ref
from test_fmus import fmu, signal

log_output_level(CosimLogLevel.ERROR)


def libcosim_run(path, steps=1000):
    """F_c after each 1 ms step, with V_m = 12 V, then -6 V from 0.5 s (set by an override
    manipulator between steps)."""
    execution = CosimExecution.from_step_size(step_size=1_000_000)  # nanoseconds
    index = execution.add_local_slave(local_slave=CosimLocalSlave(fmu_path=path, instance_name="brake"))
    observer = CosimObserver.create_last_value()
    execution.add_observer(observer=observer)
    manipulator = CosimManipulator.create_override()
    execution.add_manipulator(manipulator=manipulator)
    vr = {v.name: v.valueReference for v in read_model_description(path).modelVariables}
    execution.real_initial_value(index, vr["V_m"], 12.0)
    execution.real_initial_value(index, vr["mu"], 0.3)  # set before initialisation
    out = []
    for k in range(steps):
        if k == steps // 2:
            manipulator.slave_real_values(index, [vr["V_m"]], [-6.0])
        assert execution.step()
        out.append(observer.last_real_values(index, [vr["F_c"]])[0])
    return np.array(out)


@pytest.mark.parametrize("model", ref.MODELS)
def test_libcosim_agrees_with_fmpy(model):
    ours = libcosim_run(fmu(model))
    r = simulate_fmu(fmu(model), stop_time=1.0, output_interval=1e-3, start_values={"mu": 0.3},
                     input=signal([0.0, 0.5], [12.0, -6.0]), output=["F_c"])
    theirs = r["F_c"][1:]
    assert len(ours) == len(theirs) == 1000
    peak = np.max(np.abs(theirs))
    # The two masters compute the communication points differently (libcosim in integer
    # nanoseconds), so the step sizes may differ in their last bits.
    assert np.max(np.abs(ours - theirs)) <= 1e-12 * peak


def ssp_stop(road, steps=20_000):
    """The braking SSP package in libcosim's SSP importer (CosimExecution.from_ssp_file), the
    vehicle bound to the road's parameter set: the distance at standstill."""
    import os
    import tempfile
    import zipfile
    root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    with tempfile.TemporaryDirectory() as d:
        zipfile.ZipFile(os.path.join(root, "target", "systems", "Braking.ssp")).extractall(d)
        ssd = os.path.join(d, "SystemStructure.ssd")
        with open(ssd) as f:
            text = f.read()
        with open(ssd, "w") as f:
            f.write(text.replace("resources/dry.ssv", f"resources/{road}.ssv"))
        execution = CosimExecution.from_ssp_file(ssp_path=d, step_size=1_000_000)
        assert execution is not None
        observer = CosimObserver.create_last_value()
        execution.add_observer(observer=observer)
        car = {s.name.decode(): s.index for s in execution.slave_infos()}["vehicle"]
        vr = {v.name.decode(): v.reference for v in execution.slave_variables(car)}
        for _ in range(steps):
            assert execution.step()
            if observer.last_boolean_values(car, [vr["stopped"]])[0]:
                return observer.last_real_values(car, [vr["distance"]])[0]
    raise AssertionError(f"no stop on the {road} road within {steps} steps")


@pytest.mark.parametrize("road", ["dry", "wet"])
def test_libcosims_ssp_importer_reads_the_component_bindings(road):
    """libcosim reads only component-level parameter bindings: with the brake's
    force_control and the vehicle's road bound there, the SSP package stops the car where
    the OSP route does (87.0932 m with the benchmark on dry asphalt; with the bindings at
    the system level the brake stayed in voltage mode and the car never stopped)."""
    import os
    import sys
    root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    sys.path.insert(0, os.path.join(root, "scripts"))
    import braking
    args = braking.parse_args([])
    osp, _ = braking.run_libcosim(fmu("EwbBenchmark"), road, args, {})
    distance = ssp_stop(road)
    assert abs(distance - osp["distance"]) <= 1e-9, (distance, osp["distance"])
    if road == "dry":
        assert abs(distance - 87.0932) < 1e-4, distance
