"""The same FMUs as Model Exchange: fmpy's simulate_fmu with CVODE (BDF, its own step
control) agrees with the exact Co-Simulation result to the solver's tolerance."""
import numpy as np
import pytest
from fmpy import simulate_fmu

import reference as ref
from test_fmus import fmu, signal


@pytest.mark.parametrize("model", ref.MODELS)
@pytest.mark.parametrize("rtol", [1e-6, 1e-9])
def test_cvode_agrees_with_co_simulation(model, rtol):
    kwargs = dict(stop_time=2.0, output_interval=1e-3, input=signal([0.0, 1.0], [12.0, -4.0]),
                  output=["F_c", "T_b", "theta_m", "omega_m"], start_values={"mu": 0.3})
    me = simulate_fmu(fmu(model), fmi_type="ModelExchange", relative_tolerance=rtol,
                      record_events=False, **kwargs)
    cs = simulate_fmu(fmu(model), **kwargs)
    for name in ("F_c", "T_b", "theta_m", "omega_m"):
        peak = np.max(np.abs(cs[name]))
        err = np.max(np.abs(me[name] - cs[name])) / peak
        # CVODE controls the local error to rtol; the global error over 2 s measured at most
        # 25 times that (ROM 4 at rtol = 1e-9, whose 5e4 rad/s wedge mode is undamped).
        assert err <= 100 * rtol, (name, err)


@pytest.mark.parametrize("model", ref.MODELS)
@pytest.mark.parametrize("contact", [1, 2])
def test_leaving_rest_into_the_disc_is_no_event(model, contact):
    """From rest (X_w = 0, the pads touching) under 12 V the pads press into the disc: no
    mode changes, so CVODE meets no event under either law (fmi2EnterEventMode is never
    called after initialization)."""
    calls = []
    result = simulate_fmu(fmu(model), fmi_type="ModelExchange", stop_time=0.05,
                          output_interval=1e-3, input=signal([0.0], [12.0]), output=["F_c"],
                          start_values={"contact": contact}, record_events=True,
                          fmi_call_logger=lambda *call: calls.append(" ".join(map(str, call))))
    assert not [c for c in calls if c.startswith("fmi2EnterEventMode")]
    assert np.min(result["F_c"]) >= 0.0 and result["F_c"][-1] > 0.0
