"""fmpy instances of each FMU on 8 Python threads (ctypes releases the GIL in the FMI calls):
the outputs are bit-identical to serial runs."""
import os
import shutil
import threading

import pytest
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave

import reference as ref
from test_fmus import fmu


def load(unzipped, md, k):
    # fmpy loads the library with a chdir into its folder, which is not thread-safe: load
    # on one thread, step on many.
    return FMU2Slave(guid=md.guid, unzipDirectory=unzipped,
                     modelIdentifier=md.coSimulation.modelIdentifier, instanceName=f"t{k}")


def run(s, md, k, steps=500):
    vr = {v.name: v.valueReference for v in md.modelVariables}
    s.instantiate()
    s.setReal([vr["K_a"]], [5e8 + 1e7 * k])
    s.setupExperiment(startTime=0.0)
    s.enterInitializationMode()
    s.exitInitializationMode()
    out = []
    for n in range(steps):
        s.setReal([vr["V_m"]], [12.0 if n < steps // 2 else -6.0])
        s.doStep(n * 1e-3, 1e-3)
        out.append(tuple(s.getReal([vr["F_c"], vr["I_m"], vr["V_w"]])))
    s.terminate()
    s.fmi2FreeInstance(s.component)
    return out


@pytest.mark.parametrize("model", ref.MODELS)
def test_eight_threads_equal_serial_runs(model):
    path = fmu(model)
    md = read_model_description(path)
    unzipped = extract(path)
    cwd = os.getcwd()
    try:
        serial = [run(load(unzipped, md, k), md, k) for k in range(8)]
        slaves = [load(unzipped, md, k) for k in range(8)]
        parallel = [None] * 8

        def work(k):
            parallel[k] = run(slaves[k], md, k)

        threads = [threading.Thread(target=work, args=(k,)) for k in range(8)]
        for t in threads:
            t.start()
        for t in threads:
            t.join()
        assert parallel == serial
        assert serial[0] != serial[1]
    finally:
        os.chdir(cwd)
        shutil.rmtree(unzipped, ignore_errors=True)
