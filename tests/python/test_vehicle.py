"""The QuarterVehicle FMU through fmpy: against an independent solution of its equations
(scipy's Radau at 1e-10 with the stop as an event), the analytic stop under a constant
torque, wheel lock, and the FMI checks."""
import math

import numpy as np
import pytest
from fmpy import simulate_fmu
from fmpy.validation import validate_fmu
from scipy.integrate import solve_ivp

from test_fmus import fmu

G = 9.81
DRY = dict(c1=1.2801, c2=23.99, c3=0.52)
WET = dict(c1=0.857, c2=33.822, c3=0.347)
CAR = dict(m=400.0, J_w=1.17, R_w=0.3)


def vehicle(stop, torque, interval=1e-3, **params):
    """The FMU with a constant brake torque (no request coupling)."""
    return simulate_fmu(fmu("QuarterVehicle"), stop_time=stop, output_interval=interval,
                        start_values=params,
                        input=np.array([(0.0, torque), (stop, torque)],
                                       dtype=[("time", float), ("T_b", float)]),
                        output=["v", "omega_wheel", "slip", "distance", "t_stop", "stopped"])


def reference(v0, torque, road, v_stop=0.1):
    """The same equations solved by scipy (Radau, rtol 1e-10): distance and time to v_stop."""
    c1, c2, c3 = road["c1"], road["c2"], road["c3"]
    m, J, R = CAR["m"], CAR["J_w"], CAR["R_w"]

    def f(t, x):
        v, w = x[0], max(x[1], 0.0)
        s = min(max((v - w * R) / v, 0.0), 1.0)
        fx = (c1 * (1 - math.exp(-c2 * s)) - c3 * s) * m * G
        dw = (fx * R - torque) / J
        if w <= 0 and dw < 0:
            dw = 0.0
        return [-fx / m, dw, v]

    stop = lambda t, x: x[0] - v_stop
    stop.terminal, stop.direction = True, -1
    # Locked at 1e-6 rad/s (the implicit solver cannot step onto the kink at 0; the last
    # 1e-6 rad/s take about 1e-10 s).
    lock = lambda t, x: x[1] - 1e-6
    lock.terminal, lock.direction = True, -1
    sol = solve_ivp(f, (0, 60), [v0, v0 / R, 0.0], method="Radau", rtol=1e-10, atol=1e-12,
                    events=[stop, lock])
    if len(sol.t_events[0]):
        return sol.y_events[0][0][2], sol.t_events[0][0]
    # The wheel locked (and stays locked: the torque exceeds the tyre's): the vehicle slides
    # at mu(1) g, in closed form.
    t, (v, _, d) = sol.t_events[1][0], sol.y_events[1][0]
    a = (c1 * (1 - math.exp(-c2)) - c3) * G
    return d + (v * v - v_stop * v_stop) / (2 * a), t + (v - v_stop) / a


def test_validate_fmu_finds_no_problem():
    assert validate_fmu(fmu("QuarterVehicle")) == []


@pytest.mark.parametrize("road", ["dry", "wet"])
@pytest.mark.parametrize("torque", [300.0, 900.0])
def test_the_stop_matches_an_independent_solution(road, torque):
    """Below the friction limit the wheel rolls with a small slip; the distance to v_stop and
    the stop time against scipy's Radau: within 1e-6 m and 1e-6 s."""
    params = dict(DRY if road == "dry" else WET, v0=20.0, F_peak=0.0)
    r = vehicle(20.0, torque, **params)
    distance, when = reference(20.0, torque, DRY if road == "dry" else WET)
    assert r["stopped"][-1] and r["v"][-1] == 0.0
    assert abs(r["distance"][-1] - distance) < 1e-6, (r["distance"][-1], distance)
    assert abs(r["t_stop"][-1] - when) < 1e-6, (r["t_stop"][-1], when)
    # The physics: at a steady small slip the deceleration is T / (R (m + J / R^2)).
    a = torque / (CAR["R_w"] * (CAR["m"] + CAR["J_w"] / CAR["R_w"] ** 2))
    assert abs(distance - (20.0 ** 2 - 0.1 ** 2) / (2 * a)) < 3e-3 * distance


def test_a_locked_wheel_slides_at_the_friction_of_full_slip():
    r = vehicle(3.0, 5e3, v0=10.0, F_peak=0.0)
    moving = np.asarray(r["v"]) > 0.5
    assert np.all(np.asarray(r["slip"])[moving][50:] == 1.0)
    mu = DRY["c1"] * (1 - math.exp(-DRY["c2"])) - DRY["c3"]
    distance, when = reference(10.0, 5e3, DRY)
    assert abs(r["distance"][-1] - distance) < 1e-6, (r["distance"][-1], distance)
    assert abs(r["t_stop"][-1] - when) < 1e-6, (r["t_stop"][-1], when)
    # Sliding most of the way at mu(1) g: about v0^2 / (2 mu(1) g).
    assert abs(distance - 100 / (2 * mu * G)) < 0.05 * distance


def test_the_integration_error_is_below_a_micrometre():
    """dt_max 1e-4 s (the default) against 1/16 of it, through a whole 100 km/h stop."""
    coarse = vehicle(10.0, 800.0, v0=27.0, F_peak=0.0)
    fine = vehicle(10.0, 800.0, v0=27.0, F_peak=0.0, dt_max=1e-4 / 16)
    assert abs(coarse["distance"][-1] - fine["distance"][-1]) < 1e-6


def test_the_request_is_a_ramp_and_hold():
    r = simulate_fmu(fmu("QuarterVehicle"), stop_time=1.0, output_interval=1e-2,
                     start_values=dict(F_peak=5e3, t_brake=0.2, t_rise=0.4), output=["F_req"])
    want = [5e3 * min(max((t - 0.2) / 0.4, 0.0), 1.0) for t in r["time"]]
    assert np.allclose(r["F_req"], want, rtol=0, atol=1e-9)


def test_the_description_offers_co_simulation_only():
    """The library's refusal of a Model Exchange instance is tested in crates/fmu/tests/vehicle.rs."""
    from fmpy import read_model_description
    with pytest.raises(Exception, match="not supported by the FMU"):
        simulate_fmu(fmu("QuarterVehicle"), fmi_type="ModelExchange", stop_time=0.1)
    assert read_model_description(fmu("QuarterVehicle")).modelExchange is None
