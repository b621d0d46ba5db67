#!/usr/bin/env python3
"""A braking manoeuvre in co-simulation: one brake FMU in a quarter-vehicle model.

A co-simulation master (fmpy's FMU2Slave API) couples the brake FMU with a longitudinal
quarter-vehicle: vehicle mass, wheel inertia, a tyre force from slip by Burckhardt's curve,
the FMU's brake torque T_b, and a PI clamping-force controller with anti-windup and a
+/-12 V voltage limit that tracks a requested force profile. Running it with each of the
seven FMUs (the same code for all) shows what a simpler brake model costs in stopping
distance. The FMUs' unilateral contact law holds: the pads push, never pull (F_c >= 0, and
the brake torque T_b >= 0 acts against the wheel's rotation). Writes braking.json (the
summary and the time traces) and braking.png into --out.

    .venv/bin/python scripts/braking.py --out target/braking
"""
import argparse
import json
import math
import os
import shutil
import sys
import time
from ctypes import byref

import numpy as np

from ewb_catalog import MODELS, ROOT

G = 9.81
# Burckhardt's tyre-road friction curve mu(s) = c1 (1 - exp(-c2 s)) - c3 s (M. Burckhardt,
# Fahrwerktechnik: Radschlupf-Regelsysteme, Vogel 1993; as tabulated in U. Kiencke and
# L. Nielsen, Automotive Control Systems, Springer 2005). Dry asphalt also as in the paper's
# co-author's script (earasteh/ElectronicWedgeBrake, scripts/parameters_chehasan.m).
ROADS = {
    "dry": (1.2801, 23.99, 0.52),
    "wet": (0.857, 33.822, 0.347),
}


class UsageError(Exception):
    pass


# fmpy's logger proxy (fmpy.logging) formats the FMU's printf arguments in C and calls the
# Python logger registered last, for every instance of the process. So the logger of a run
# is kept alive after it, and fmpy's own printer is registered again when the run ends.
_LOGGERS = []


def _restore_fmpy_printer():
    from fmpy.fmi2 import fmi2CallbackFunctions, fmi2CallbackLoggerTYPE, printLogMessage
    from fmpy.logging import addLoggerProxy
    callbacks = fmi2CallbackFunctions()
    callbacks.logger = fmi2CallbackLoggerTYPE(printLogMessage)
    _LOGGERS.append(callbacks)
    addLoggerProxy(byref(callbacks))


class Vehicle:
    """A quarter vehicle: dv/dt = -F_x / m, dw/dt = (F_x R - T_b) / J, F_x = mu(slip) m g.

    Defaults from the same script as the brake design: quarter mass 400 kg, wheel inertia
    1.17 kg m^2, rolling radius 0.3 m."""

    def __init__(self, road, mass=400.0, inertia=1.17, radius=0.3):
        self.c1, self.c2, self.c3 = ROADS[road]
        self.m, self.J, self.R = mass, inertia, radius

    def friction(self, slip):
        return self.c1 * (1 - math.exp(-self.c2 * slip)) - self.c3 * slip

    def slip(self, v, w):
        return 0.0 if v <= 0 else min(max((v - w * self.R) / v, 0.0), 1.0)

    def rates(self, v, w, torque):
        fx = self.friction(self.slip(v, w)) * self.m * G if v > 0 else 0.0
        dv = -fx / self.m
        dw = (fx * self.R - torque) / self.J
        return dv, dw

    def advance(self, v, w, torque, h, substeps):
        """RK4 over h with the brake torque held, the wheel clamped at w >= 0 (a locked wheel
        stays locked while the brake holds it). Returns (v, w, distance travelled)."""
        dt = h / substeps
        distance = 0.0
        for _ in range(substeps):
            def f(state):
                dv, dw = self.rates(max(state[0], 0.0), max(state[1], 0.0), torque)
                return (dv, dw, max(state[0], 0.0))
            s0 = (v, w, 0.0)
            k1 = f(s0)
            k2 = f(tuple(a + 0.5 * dt * b for a, b in zip(s0, k1)))
            k3 = f(tuple(a + 0.5 * dt * b for a, b in zip(s0, k2)))
            k4 = f(tuple(a + dt * b for a, b in zip(s0, k3)))
            v, w, d = (a + dt / 6 * (b + 2 * c + 2 * e + g)
                       for a, b, c, e, g in zip(s0, k1, k2, k3, k4))
            v, w = max(v, 0.0), max(w, 0.0)
            distance += d
        return v, w, distance


def requested_force(t, peak, rise):
    """The driver's request: a ramp to `peak` over `rise` seconds, then held."""
    return peak * min(t / rise, 1.0) if rise > 0 else peak


class PI:
    """PI controller of the clamping force, voltage limited to +/-limit, with anti-windup
    (the integrator stops while the output saturates in the direction of the error), and
    motor-speed damping -kw omega_m: the brake's slowest mode (about 0.4 rad/s, damping ratio
    0.1, the motor inertia against the wedge's stiffness) rings under force feedback alone,
    so, as usual for electromechanical brakes, an inner speed loop damps it."""

    def __init__(self, kp, ki, kw, limit=12.0):
        self.kp, self.ki, self.kw, self.limit, self.integral = kp, ki, kw, limit, 0.0

    def __call__(self, error, omega, h):
        u = self.kp * error + self.ki * self.integral - self.kw * omega
        saturated = abs(u) >= self.limit and math.copysign(1, u) == math.copysign(1, error)
        if not saturated:
            self.integral += error * h
            u = self.kp * error + self.ki * self.integral - self.kw * omega
        return max(-self.limit, min(self.limit, u))


def run(fmu_path, road, speed_kmh, args, start_values):
    """One stop with one brake FMU. Returns the summary and the traces."""
    from fmpy import extract, read_model_description
    from fmpy.fmi2 import FMU2Slave, defaultCallbacks, fmi2CallbackFunctions, fmi2CallbackLoggerTYPE

    md = read_model_description(fmu_path)
    vr = {v.name: v.valueReference for v in md.modelVariables}
    unzipped = extract(fmu_path)
    fmu = FMU2Slave(guid=md.guid, unzipDirectory=unzipped,
                    modelIdentifier=md.coSimulation.modelIdentifier, instanceName="brake")
    messages = []

    def log(env, name, status, category, message):
        messages.append((status, message.decode("utf-8", "replace")))

    from fmpy.logging import addLoggerProxy
    callbacks = fmi2CallbackFunctions()
    callbacks.logger = fmi2CallbackLoggerTYPE(log)
    callbacks.allocateMemory = defaultCallbacks.allocateMemory
    callbacks.freeMemory = defaultCallbacks.freeMemory
    # fmpy's proxy formats the logger's printf arguments in C before calling `log` (ctypes
    # callbacks cannot read C varargs).
    _LOGGERS.append(callbacks)
    addLoggerProxy(byref(callbacks))
    wall = time.perf_counter()
    try:
        fmu.instantiate(callbacks=callbacks)
        for name, value in start_values.items():
            if name not in vr:
                raise UsageError(f"unknown parameter {name!r}")
            if isinstance(value, int):
                fmu.setInteger([vr[name]], [value])
            else:
                fmu.setReal([vr[name]], [float(value)])
        fmu.setupExperiment(startTime=0.0)
        fmu.enterInitializationMode()
        fmu.exitInitializationMode()
        car = Vehicle(road)
        v = speed_kmh / 3.6
        w = v / car.R
        pi = PI(args.kp, args.ki, args.kw)
        t, distance, h = 0.0, 0.0, args.step
        trace = {k: [] for k in ("t", "v", "omega_wheel", "slip", "F_req", "F_c", "T_b",
                                 "V_drive")}
        peak_slip, sq_error, n = 0.0, 0.0, 0
        u = 0.0
        while v > args.stop_speed and t < args.max_time:
            f_c, t_b, omega, v_drive = fmu.getReal(
                [vr["F_c"], vr["T_b"], vr["omega_m"], vr["V_drive"]])
            f_req = requested_force(t, args.force, args.rise)
            slip = car.slip(v, w)
            for key, val in zip(trace, (t, v, w, slip, f_req, f_c, t_b, v_drive)):
                trace[key].append(val)
            # The slip of the last steps before standstill is an artefact of the steps (it
            # changes with the step size): the peak counts above --slip-speed only.
            if v > args.slip_speed:
                peak_slip = max(peak_slip, slip)
            sq_error += (f_c - f_req) ** 2
            n += 1
            u = pi(f_req - f_c, omega, h)
            fmu.setReal([vr["V_m"]], [u])
            # Variable steps near the event: shorten the step that would bring the vehicle to
            # a stop, so that the stop is resolved to a fraction of a step.
            dv, _ = car.rates(v, w, t_b)
            step = h
            if dv < 0 and v + dv * h < args.stop_speed:
                step = max((v - args.stop_speed) / -dv, h * 1e-3)
            fmu.doStep(currentCommunicationPoint=t, communicationStepSize=step)
            v, w, d = car.advance(v, w, t_b, step, args.substeps)
            distance += d
            t += step
        fmu.terminate()
    except Exception as e:
        if isinstance(e, UsageError):
            raise
        why = "; ".join(m for st, m in messages if st >= 3) or str(e)
        raise UsageError(f"{md.coSimulation.modelIdentifier} refused the run: {why}")
    finally:
        fmu.freeInstance()
        shutil.rmtree(unzipped, ignore_errors=True)
        _restore_fmpy_printer()
    for status, message in messages:
        if status == 1:
            print(f"\n    warning from {md.coSimulation.modelIdentifier}: {message}", end="")
    return {
        "model": md.coSimulation.modelIdentifier,
        "road": road,
        "stopping_distance_m": distance,
        "stopping_time_s": t,
        "peak_slip": peak_slip,
        "force_rms_error_N": math.sqrt(sq_error / max(n, 1)),
        "min_F_c_N": min(trace["F_c"]),
        "wall_s": time.perf_counter() - wall,
        "stopped": v <= args.stop_speed,
        "warnings": [m for st, m in messages if st == 1],
    }, trace


def thin(trace, every):
    """Every `every`-th sample of a trace (and the last), to 7 significant digits: the traces
    in braking.json are for plots and checks, the summary keeps full precision."""
    n = len(trace["t"])
    keep = sorted(set(range(0, n, every)) | {n - 1}) if n else []
    return {k: [float(f"{v[i]:.7g}") for i in keep] for k, v in trace.items()}


def parse_args(argv):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--out", default=os.path.join(ROOT, "target", "braking"))
    ap.add_argument("--models", default=",".join(MODELS),
                    help="comma-separated FMU identifiers (all seven)")
    ap.add_argument("--roads", default="dry,wet", help="dry, wet or both (dry,wet)")
    ap.add_argument("--speed", type=float, default=100.0, help="initial speed [km/h] (100)")
    ap.add_argument("--force", type=float, default=8e3,
                    help="requested clamping force [N] after the ramp (8000)")
    ap.add_argument("--rise", type=float, default=0.3, help="ramp time of the request [s] (0.3)")
    ap.add_argument("--step", type=float, default=1e-3, help="communication step [s] (1e-3)")
    ap.add_argument("--substeps", type=int, default=4, help="RK4 sub-steps of the vehicle per step (4)")
    ap.add_argument("--kp", type=float, default=2e-2, help="PI gain [V/N] (2e-2)")
    ap.add_argument("--ki", type=float, default=2e-3, help="PI integral gain [V/(N s)] (2e-3)")
    ap.add_argument("--kw", type=float, default=2.0, help="motor-speed damping [V/(rad/s)] (2)")
    ap.add_argument("--stop-speed", type=float, default=0.1, help="speed taken as stopped [m/s] (0.1)")
    ap.add_argument("--trace-every", type=int, default=5,
                    help="braking.json keeps every N-th sample of the traces (5)")
    ap.add_argument("--slip-speed", type=float, default=2.0,
                    help="the peak slip counts above this speed [m/s] (2)")
    ap.add_argument("--max-time", type=float, default=20.0, help="give up after [s] (20)")
    ap.add_argument("--set", action="append", default=[], metavar="NAME=VALUE",
                    help="brake parameter (FMU name); repeatable; actuation=tangential|optimised")
    ap.add_argument("--design", help="TOML design file with brake parameters by FMU name")
    ap.add_argument("--fmu-dir", default=os.path.join(ROOT, "target", "fmu"))
    ap.add_argument("--no-plot", action="store_true")
    a = ap.parse_args(argv)
    for name in ("speed", "force", "rise", "step", "stop_speed", "max_time", "kp", "slip_speed"):
        v = getattr(a, name)
        if not (math.isfinite(v) and (v > 0 or (name == "rise" and v == 0))):
            ap.error(f"--{name.replace('_', '-')} = {v} is not allowed: it must be a finite number > 0")
    if a.substeps < 1:
        ap.error(f"--substeps = {a.substeps} is not allowed: it must be >= 1")
    if a.trace_every < 1:
        ap.error(f"--trace-every = {a.trace_every} is not allowed: it must be >= 1")
    a.models = [m.strip() for m in a.models.split(",") if m.strip()]
    for m in a.models:
        if m not in MODELS:
            ap.error(f"unknown model {m!r}: the models are {', '.join(MODELS)}")
    a.roads = [r.strip() for r in a.roads.split(",") if r.strip()]
    for r in a.roads:
        if r not in ROADS:
            ap.error(f"unknown road {r!r}: the roads are {', '.join(ROADS)}")
    return a


def main(argv=None):
    args = parse_args(argv if argv is not None else sys.argv[1:])
    from fmpy import read_model_description
    from compare_roms import UsageError as DesignError, read_design
    first = os.path.join(args.fmu_dir, args.models[0] + ".fmu")
    if not os.path.exists(first):
        raise UsageError(f"{first} is missing: build the FMUs with ./build_fmu.sh")
    try:
        # The same design files and --set as the ROM report, checked against the FMU.
        variables = read_model_description(first).modelVariables
        values, full = read_design(args, variables)
    except DesignError as e:
        raise UsageError(str(e))
    from compare_roms import contact_law
    contact = contact_law(full, variables)
    print(f"braking: {contact} contact law, from {args.speed:g} km/h")
    os.makedirs(args.out, exist_ok=True)
    runs, traces = [], {}
    total = len(args.models) * len(args.roads)
    for road in args.roads:
        for model in args.models:
            path = os.path.join(args.fmu_dir, model + ".fmu")
            if not os.path.exists(path):
                raise UsageError(f"{path} is missing: build the FMUs with ./build_fmu.sh")
            print(f"  [{len(runs) + 1}/{total}] {model:13} {road:3} ...", end="", flush=True)
            try:
                summary, trace = run(path, road, args.speed, args, values)
            except UsageError:
                raise
            except Exception as e:
                raise UsageError(f"{model} refused the run: {e}")
            runs.append(summary)
            traces[(model, road)] = trace
            print(f" {summary['stopping_distance_m']:.3f} m in {summary['stopping_time_s']:.3f} s"
                  f" ({summary['wall_s']:.2f} s wall)", flush=True)
    for r in runs:
        base = next((b for b in runs if b["road"] == r["road"] and b["model"] == "EwbBenchmark"), None)
        if base:
            r["distance_diff_m"] = r["stopping_distance_m"] - base["stopping_distance_m"]
            r["time_diff_s"] = r["stopping_time_s"] - base["stopping_time_s"]
    with open(os.path.join(args.out, "braking.json"), "w") as f:
        json.dump({"speed_kmh": args.speed, "requested_force_N": args.force,
                   "peak_slip_above_m_s": args.slip_speed, "contact_law": contact,
                   "runs": runs, "trace_every": args.trace_every,
                   "traces": [{"model": m, "road": r, **thin(tr, args.trace_every)}
                              for (m, r), tr in traces.items()]},
                  f)
    print(f"\n{'model':13} {'road':4} {'distance [m]':>12} {'diff [m]':>10} {'time [s]':>9} "
          f"{'peak slip':>9} {'F_c RMS err [N]':>15} {'wall [s]':>8}")
    for r in runs:
        print(f"{r['model']:13} {r['road']:4} {r['stopping_distance_m']:12.3f} "
              f"{r.get('distance_diff_m', 0):10.3f} {r['stopping_time_s']:9.3f} "
              f"{r['peak_slip']:9.4f} {r['force_rms_error_N']:15.1f} {r['wall_s']:8.2f}")
    if not args.no_plot:
        plot(args, traces)
    print(f"wrote braking.json{'' if args.no_plot else ', braking.png'} in {args.out}")
    return runs


def plot(args, traces):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, axes = plt.subplots(4, len(args.roads), figsize=(6 * len(args.roads), 10), sharex="col",
                             squeeze=False)
    for col, road in enumerate(args.roads):
        for model in args.models:
            tr = traces[(model, road)]
            style = dict(lw=2.2, color="black") if model == "EwbBenchmark" else dict(lw=1, ls="--")
            axes[0][col].plot(tr["t"], np.array(tr["v"]) * 3.6, label=model, **style)
            axes[1][col].plot(tr["t"], tr["slip"], **style)
            axes[2][col].plot(tr["t"], np.array(tr["F_c"]) / 1e3, **style)
            axes[3][col].plot(tr["t"], tr["V_drive"], **style)
        axes[2][col].plot(tr["t"], np.array(tr["F_req"]) / 1e3, color="gray", lw=0.8,
                          label="requested")
        axes[2][col].legend(handles=axes[2][col].lines[-1:], fontsize=8, loc="lower right")
        axes[0][col].set_title(f"{road} road, from {args.speed:g} km/h")
        for ax, label in zip(axes[:, col], ["speed [km/h]", "wheel slip [1]", "clamping force [kN]",
                                            "motor voltage [V]"]):
            ax.set_ylabel(label)
            ax.grid(True, alpha=0.3)
        axes[3][col].set_xlabel("time [s]")
    axes[0][0].legend(handles=axes[0][0].lines, fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(args.out, "braking.png"), dpi=110)
    plt.close(fig)


if __name__ == "__main__":
    try:
        main()
    except UsageError as e:
        print(f"\nbraking: {e}", file=sys.stderr)
        sys.exit(2)
