#!/usr/bin/env python3
"""A braking manoeuvre in co-simulation: one brake FMU and the QuarterVehicle FMU.

The vehicle FMU (a quarter vehicle with Burckhardt's tyre, wheel lock and standstill, and
the driver's request, a ramp to --force over --rise) commands the brake by a force request;
the brake FMU runs in force-request mode (its ECU's sampled controller drives the motor) and
returns its torque T_b. Three engines run the same system, Jacobi-coupled at a fixed step:
  fmpy      this script's own master (fmpy's FMU2Slave), the brake in control = force;
  libcosim  the Open Simulation Platform's libcosim (libcosimpy), from the OSP system
            structure target/systems/osp/OspSystemStructure.xml;
  ssp       fmpy's simulate_ssp on the SSP package target/systems/Braking.ssp.
libcosim ignores Enumeration variables, so the system files select force-request mode by
the Boolean force_control; fmpy's simulate_ssp ignores the SSD's ParameterBindings, so the
road's parameter set (.ssv) and force_control are passed explicitly. Running it with each of
the seven FMUs shows what a simpler brake model costs in stopping distance. Writes braking.json (the summary and
the time traces) and braking.png into --out.

    .venv/bin/python scripts/braking.py --out target/braking --engines fmpy,libcosim,ssp
"""
import argparse
import json
import math
import os
import re
import shutil
import sys
import tempfile
import time
from ctypes import byref

import numpy as np

from cli_checks import names, writable_folder
from ewb_catalog import MODELS, ROOT

SYSTEMS = os.path.join(ROOT, "target", "systems")
ENGINES = ("fmpy", "libcosim", "ssp")
# The roads' parameter sets, shared with the SSP package (one source for both).
ROAD_FILES = {road: os.path.join(ROOT, "scripts", "systems", f"{road}.ssv")
              for road in ("dry", "wet")}
TRACE = ("t", "v", "omega_wheel", "slip", "F_req", "F_c", "T_b", "V_drive")
# The brake's outputs the traces take, and the vehicle's.
BRAKE_OUT = ("F_c", "T_b", "V_drive")
VEHICLE_OUT = ("v", "omega_wheel", "slip", "F_req", "distance", "t_stop")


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


def road_parameters(road):
    """The vehicle's tyre parameters of a road, from its parameter set (.ssv, bound to the
    vehicle component: the names are the vehicle's own)."""
    from fmpy.ssp.ssd import read_ssv
    return {p.name: float(p.value) for p in read_ssv(ROAD_FILES[road]).parameters}


def vehicle_parameters(args, road):
    return dict(road_parameters(road), v0=args.speed / 3.6, F_peak=args.force, t_rise=args.rise,
                v_stop=args.stop_speed)


def brake_parameters(args, design):
    """The brake's parameters: the design, and the ECU's gains."""
    return dict(design, Kp=args.kp, Ki=args.ki, Kw=args.kw)


def setter(fmu, variables):
    """Sets start values by name with the call of each variable's type (FMI 2.0's or 3.0's)."""
    def set_values(values):
        for name, value in values.items():
            v = variables[name]
            if v.type in ("Real", "Float64"):
                (fmu.setFloat64 if v.type == "Float64" else fmu.setReal)([v.valueReference], [float(value)])
            elif v.type == "Boolean":
                fmu.setBoolean([v.valueReference], [bool(value)])
            elif v.type == "Enumeration" and hasattr(fmu, "setInt64"):
                fmu.setInt64([v.valueReference], [int(value)])
            elif hasattr(fmu, "setInt32"):
                fmu.setInt32([v.valueReference], [int(value)])
            else:
                fmu.setInteger([v.valueReference], [int(value)])
    return set_values


def run_fmpy(brake_path, road, args, design):
    """This script's master: both FMUs stepped from the same point (Jacobi), then the
    outputs exchanged, until the vehicle has stopped or --max-time. With --fmi-version 3 the
    same master on fmpy's FMU3Slave (no Event Mode: the steps are the ECU's period)."""
    from fmpy import extract, read_model_description
    from fmpy.fmi2 import FMU2Slave, defaultCallbacks, fmi2CallbackFunctions, fmi2CallbackLoggerTYPE
    from fmpy.fmi3 import FMU3Slave
    from fmpy.logging import addLoggerProxy
    messages = []
    fmi3 = args.fmi_version == 3

    def log(env, name, status, category, message):
        messages.append((status, message.decode("utf-8", "replace")))

    def log3(env, status, category, message):
        messages.append((status, message.decode("utf-8", "replace")))

    callbacks = fmi2CallbackFunctions()
    callbacks.logger = fmi2CallbackLoggerTYPE(log)
    callbacks.allocateMemory = defaultCallbacks.allocateMemory
    callbacks.freeMemory = defaultCallbacks.freeMemory
    _LOGGERS.append(callbacks)
    if not fmi3:
        addLoggerProxy(byref(callbacks))
    units = []
    try:
        for path, name in ((brake_path, "brake"), (os.path.join(args.fmu_dir, "QuarterVehicle.fmu"), "vehicle")):
            md = read_model_description(path)
            unzipped = extract(path)
            kind = FMU3Slave if fmi3 else FMU2Slave
            fmu = kind(guid=md.guid, unzipDirectory=unzipped,
                       modelIdentifier=md.coSimulation.modelIdentifier, instanceName=name)
            units.append((fmu, {v.name: v for v in md.modelVariables}, unzipped))
        (brake, bv, _), (car, cv, _) = units
        for fmu in (brake, car):
            if fmi3:
                fmu.instantiate(logMessage=log3)
            else:
                fmu.instantiate(callbacks=callbacks)
        get = (lambda fmu, vrs: fmu.getFloat64(vrs)) if fmi3 else (lambda fmu, vrs: fmu.getReal(vrs))
        put = (lambda fmu, vrs, x: fmu.setFloat64(vrs, x)) if fmi3 else (lambda fmu, vrs, x: fmu.setReal(vrs, x))
        # control = force: the Enumeration, as fmpy can set it (the system files use the
        # Boolean force_control instead; the two are the same mode).
        setter(brake, bv)(dict(brake_parameters(args, design), control=2))
        setter(car, cv)(vehicle_parameters(args, road))
        for fmu in (brake, car):
            if fmi3:
                fmu.enterInitializationMode(startTime=0.0)
            else:
                fmu.setupExperiment(startTime=0.0)
                fmu.enterInitializationMode()
            fmu.exitInitializationMode()
        vr = lambda table, names: [table[n].valueReference for n in names]
        brake_out, car_out = vr(bv, BRAKE_OUT), vr(cv, VEHICLE_OUT)
        stopped = [cv["stopped"].valueReference]
        trace = {k: [] for k in TRACE}
        t, h, k = 0.0, args.step, 0
        while True:
            f_c, t_b, v_drive = get(brake, brake_out)
            v, w, slip, f_req, distance, t_stop = get(car, car_out)
            for key, val in zip(TRACE, (t, v, w, slip, f_req, f_c, t_b, v_drive)):
                trace[key].append(val)
            if car.getBoolean(stopped)[0] or t >= args.max_time - 0.5 * h:
                break
            put(brake, vr(bv, ["F_req"]), [f_req])
            put(car, vr(cv, ["T_b"]), [t_b])
            brake.doStep(currentCommunicationPoint=t, communicationStepSize=h)
            car.doStep(currentCommunicationPoint=t, communicationStepSize=h)
            k += 1
            t = k * h
        result = dict(distance=distance, t_stop=t_stop, stopped=bool(car.getBoolean(stopped)[0]))
        for fmu in (brake, car):
            fmu.terminate()
    except Exception as e:
        why = "; ".join(m for st, m in messages if st >= 3) or str(e)
        raise UsageError(f"the fmpy run refused: {why}")
    finally:
        for fmu, _, unzipped in units:
            fmu.freeInstance()
            shutil.rmtree(unzipped, ignore_errors=True)
        _restore_fmpy_printer()
    result["warnings"] = [m for st, m in messages if st == 1]
    return result, trace


def run_libcosim(brake_path, road, args, design):
    """libcosim's fixed-step algorithm on the OSP system structure, with the brake swapped
    by its source attribute; the values of this run (road, design, gains) set by name."""
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
    from libcosimpy.CosimObserver import CosimObserver
    log_output_level(CosimLogLevel.ERROR)
    osp = os.path.join(SYSTEMS, "osp")
    if not os.path.exists(os.path.join(osp, "OspSystemStructure.xml")):
        raise UsageError(f"{osp} is missing: build it with ./build_fmu.sh")
    model = os.path.basename(brake_path)
    with open(os.path.join(osp, "OspSystemStructure.xml")) as f:
        xml, swaps = re.subn(r'(<Simulator name="brake" source=")[^"]*"', rf'\g<1>{model}"',
                             f.read())
    if swaps != 1:
        raise UsageError(f"{osp}/OspSystemStructure.xml has no Simulator named brake")
    # Swapping the brake is one attribute; the file is read where its FMUs are.
    handle, config = tempfile.mkstemp(suffix=".xml", prefix=".braking-", dir=osp)
    with os.fdopen(handle, "w") as f:
        f.write(xml)
    try:
        execution = CosimExecution.from_osp_config_file(osp_path=config)
    finally:
        os.remove(config)
    if execution is None:
        raise UsageError(f"libcosim could not load the system with {model}")
    slaves = {s.name.decode(): s.index for s in execution.slave_infos()}
    names = {k: {v.name.decode(): v for v in execution.slave_variables(i)}
             for k, i in slaves.items()}

    def initial(slave, values):
        for name, value in values.items():
            v = names[slave].get(name)
            if v is None:
                raise UsageError(f"libcosim cannot set {slave} parameter {name!r} (it ignores "
                                 f"Enumeration variables): use the fmpy or ssp engine")
            if isinstance(value, bool):
                execution.boolean_initial_value(slaves[slave], v.reference, value)
            elif isinstance(value, int) and not isinstance(value, bool) and v.type.value == 1:
                execution.integer_initial_value(slaves[slave], v.reference, value)
            else:
                execution.real_initial_value(slaves[slave], v.reference, float(value))

    initial("brake", brake_parameters(args, design))
    initial("vehicle", vehicle_parameters(args, road))
    observer = CosimObserver.create_last_value()
    execution.add_observer(observer=observer)
    ref = lambda slave, outs: [names[slave][n].reference for n in outs]
    brake_out, car_out = ref("brake", BRAKE_OUT), ref("vehicle", VEHICLE_OUT)
    stopped = ref("vehicle", ["stopped"])
    trace = {k: [] for k in TRACE}
    k, h = 0, args.step
    # The first step initialises the execution; its values are those of t = 0.
    while True:
        if not execution.step():
            raise UsageError(f"libcosim failed in the step from {k * h} s")
        f_c, t_b, v_drive = observer.last_real_values(slaves["brake"], brake_out)
        v, w, slip, f_req, distance, t_stop = observer.last_real_values(slaves["vehicle"], car_out)
        k += 1
        for key, val in zip(TRACE, ((k) * h, v, w, slip, f_req, f_c, t_b, v_drive)):
            trace[key].append(val)
        done = observer.last_boolean_values(slaves["vehicle"], stopped)[0]
        if done or k * h >= args.max_time - 0.5 * h:
            break
    return dict(distance=distance, t_stop=t_stop, stopped=bool(done), warnings=[]), trace


def run_ssp(brake_path, road, args, design):
    """fmpy's simulate_ssp on the SSP package, with the brake swapped by its source
    attribute and the road's parameter set passed explicitly (simulate_ssp ignores the SSD's
    ParameterBindings), extended by this run's values; to --max-time (it has no stop
    condition)."""
    import zipfile
    from fmpy.ssp.simulation import simulate_ssp
    from fmpy.ssp.ssd import Parameter, read_ssv
    package = os.path.join(SYSTEMS, "Braking.ssp")
    if not os.path.exists(package):
        raise UsageError(f"{package} is missing: build it with ./build_fmu.sh")
    model = os.path.basename(brake_path)
    handle, swapped = tempfile.mkstemp(suffix=".ssp", prefix="braking-")
    os.close(handle)
    try:
        with zipfile.ZipFile(package) as src, zipfile.ZipFile(swapped, "w") as dst:
            for item in src.infolist():
                data = src.read(item)
                if item.filename == "SystemStructure.ssd":
                    data, swaps = re.subn(rb'(<ssd:Component name="brake" source=")[^"]*"',
                                          rb'\g<1>resources/' + model.encode() + b'"', data)
                    if swaps != 1:
                        raise UsageError(f"{package} has no Component named brake")
                dst.writestr(item, data)
        # The road's set is the vehicle's (component-relative names); simulate_ssp takes
        # system-level names.
        with zipfile.ZipFile(package) as src:
            with tempfile.TemporaryDirectory() as d:
                src.extract(f"resources/{road}.ssv", d)
                parameters = read_ssv(os.path.join(d, "resources", f"{road}.ssv"))
        for p in parameters.parameters:
            p.name = f"vehicle.{p.name}"
        parameters.parameters.append(Parameter(name="brake.force_control", type="Boolean",
                                               value=True))
        for component, values in (("brake", brake_parameters(args, design)),
                                  ("vehicle", vehicle_parameters(args, road))):
            for name, value in values.items():
                kind = "Boolean" if isinstance(value, bool) else (
                    "Integer" if isinstance(value, int) else "Real")
                parameters.parameters.append(Parameter(name=f"{component}.{name}", type=kind,
                                                       value=value))
        result = simulate_ssp(swapped, stop_time=args.max_time, step_size=args.step,
                              parameter_set=parameters)
    finally:
        os.remove(swapped)
    # The rows are after each step (time is the step's start).
    t = result["time"] + args.step
    trace = {"t": list(t)}
    for key, (component, name) in {"v": ("vehicle", "v"), "omega_wheel": ("vehicle", "omega_wheel"),
                                   "slip": ("vehicle", "slip"), "F_req": ("vehicle", "F_req"),
                                   "F_c": ("brake", "F_c"), "T_b": ("brake", "T_b"),
                                   "V_drive": ("brake", "V_drive")}.items():
        trace[key] = list(result[f"{component}.{name}"])
    stopped = result["vehicle.stopped"]
    last = int(np.argmax(stopped)) if stopped.any() else len(t) - 1
    trace = {k: v[:last + 1] for k, v in trace.items()}
    return dict(distance=float(result["vehicle.distance"][-1]),
                t_stop=float(result["vehicle.t_stop"][-1]), stopped=bool(stopped.any()),
                warnings=[]), trace


RUNNERS = {"fmpy": run_fmpy, "libcosim": run_libcosim, "ssp": run_ssp}


def run(engine, brake_path, road, args, design):
    """One stop with one brake FMU on one engine. Returns the summary and the traces."""
    wall = time.perf_counter()
    result, trace = RUNNERS[engine](brake_path, road, args, design)
    wall = time.perf_counter() - wall
    moving = [i for i, v in enumerate(trace["v"]) if v > args.slip_speed]
    # The slip of the last steps before standstill is an artefact of the steps (it changes
    # with the step size): the peak counts above --slip-speed only.
    peak_slip = max((trace["slip"][i] for i in moving), default=0.0)
    errors = [(f - r) ** 2 for f, r, v in zip(trace["F_c"], trace["F_req"], trace["v"]) if v > 0]
    return {
        "model": os.path.basename(brake_path)[:-4],
        "engine": engine,
        "road": road,
        # A run that never stopped has no stopping distance or time (null in braking.json).
        "stopping_distance_m": result["distance"] if result["stopped"] else None,
        "stopping_time_s": result["t_stop"] if result["stopped"] else None,
        "peak_slip": peak_slip,
        "force_rms_error_N": math.sqrt(sum(errors) / max(len(errors), 1)),
        "min_F_c_N": min(trace["F_c"]),
        "wall_s": wall,
        "stopped": result["stopped"],
        "warnings": result["warnings"],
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
    ap.add_argument("--engines", default="fmpy",
                    help="comma-separated engines: fmpy, libcosim, ssp (fmpy)")
    ap.add_argument("--roads", default="dry,wet", help="dry, wet or both (dry,wet)")
    ap.add_argument("--speed", type=float, default=100.0, help="initial speed [km/h] (100)")
    ap.add_argument("--force", type=float, default=8e3,
                    help="requested clamping force [N] after the ramp (8000)")
    ap.add_argument("--rise", type=float, default=0.3, help="ramp time of the request [s] (0.3)")
    ap.add_argument("--step", type=float, default=1e-3, help="communication step [s] (1e-3)")
    ap.add_argument("--kp", type=float, default=2e-2, help="PI gain [V/N] (2e-2)")
    ap.add_argument("--ki", type=float, default=2e-3, help="PI integral gain [V/(N s)] (2e-3)")
    ap.add_argument("--kw", type=float, default=2.0, help="motor-speed damping [V/(rad/s)] (2)")
    ap.add_argument("--stop-speed", type=float, default=0.1, help="speed taken as stopped [m/s] (0.1)")
    ap.add_argument("--trace-every", type=int, default=5,
                    help="braking.json keeps every N-th sample of the traces (5)")
    ap.add_argument("--slip-speed", type=float, default=2.0,
                    help="the peak slip counts above this speed [m/s] (2)")
    ap.add_argument("--max-time", type=float, default=10.0,
                    help="give up after [s]; the ssp engine always runs this long (10)")
    ap.add_argument("--set", action="append", default=[], metavar="NAME=VALUE",
                    help="brake parameter (FMU name); repeatable; actuation=tangential|optimised "
                         "(not with libcosim, which cannot set Enumerations)")
    ap.add_argument("--design", help="TOML design file with brake parameters by FMU name")
    ap.add_argument("--fmi-version", type=int, choices=(2, 3), default=2,
                    help="the FMUs' FMI version (2); 3 takes target/fmu3 and the fmpy engine only")
    ap.add_argument("--fmu-dir", help="the FMUs' folder (target/fmu, target/fmu3 for --fmi-version 3)")
    ap.add_argument("--no-plot", action="store_true")
    a = ap.parse_args(argv)
    for name in ("speed", "force", "rise", "step", "stop_speed", "max_time", "kp", "slip_speed"):
        v = getattr(a, name)
        if not (math.isfinite(v) and (v > 0 or (name == "rise" and v == 0))):
            ap.error(f"--{name.replace('_', '-')} = {v} is not allowed: it must be a finite number > 0")
    if a.trace_every < 1:
        ap.error(f"--trace-every = {a.trace_every} is not allowed: it must be >= 1")
    a.models = names(ap, "--models", a.models, MODELS, "model")
    a.roads = names(ap, "--roads", a.roads, list(ROAD_FILES), "road")
    a.engines = names(ap, "--engines", a.engines, ENGINES, "engine")
    if a.fmi_version == 3 and a.engines != ["fmpy"]:
        ap.error(f"--engines {','.join(a.engines)} is not allowed with --fmi-version 3: libcosim "
                 "and the SSP tools import FMI 2.0 only; use --engines fmpy")
    if a.fmu_dir is None:
        a.fmu_dir = os.path.join(ROOT, "target", "fmu3" if a.fmi_version == 3 else "fmu")
    if a.max_time / a.step > 1e7:
        ap.error(f"--max-time / --step = {a.max_time / a.step:.3g} steps: at most 1e7")
    why = writable_folder(a.out)
    if why:
        ap.error(why)
    return a


def main(argv=None):
    args = parse_args(argv if argv is not None else sys.argv[1:])
    from fmpy import read_model_description
    from compare_roms import UsageError as DesignError, read_design
    for needed in (args.models[0], "QuarterVehicle"):
        path = os.path.join(args.fmu_dir, needed + ".fmu")
        if not os.path.exists(path):
            raise UsageError(f"{path} is missing: build the FMUs with ./build_fmu.sh")
    try:
        # The same design files and --set as the ROM report, checked against the FMU (the
        # FMI 2.0 one: both versions have the same variables, typed as the report reads them).
        described = os.path.join(ROOT, "target", "fmu", args.models[0] + ".fmu")
        if not os.path.exists(described):
            described = os.path.join(args.fmu_dir, args.models[0] + ".fmu")
        variables = read_model_description(described).modelVariables
        values, full = read_design(args, variables)
    except DesignError as e:
        raise UsageError(str(e))
    from compare_roms import contact_law
    contact = contact_law(full, variables)
    print(f"braking: {contact} contact law, from {args.speed:g} km/h, engines "
          f"{', '.join(args.engines)}")
    runs, traces = [], {}
    total = len(args.models) * len(args.roads) * len(args.engines)
    for road in args.roads:
        for model in args.models:
            path = os.path.join(args.fmu_dir, model + ".fmu")
            if not os.path.exists(path):
                raise UsageError(f"{path} is missing: build the FMUs with ./build_fmu.sh")
            for engine in args.engines:
                print(f"  [{len(runs) + 1}/{total}] {model:13} {road:3} {engine:8} ...", end="",
                      flush=True)
                try:
                    summary, trace = run(engine, path, road, args, values)
                except UsageError:
                    raise
                except Exception as e:
                    raise UsageError(f"{model} on {engine} refused the run: {e}")
                runs.append(summary)
                traces.setdefault((model, road), trace)
                if summary["stopped"]:
                    print(f" {summary['stopping_distance_m']:.4f} m in "
                          f"{summary['stopping_time_s']:.3f} s ({summary['wall_s']:.2f} s wall)",
                          flush=True)
                else:
                    print(f" did not stop within --max-time = {args.max_time:g} s "
                          f"({summary['wall_s']:.2f} s wall)", flush=True)
                for message in summary["warnings"]:
                    print(f"    warning from {model}: {message}")
    for r in runs:
        same = lambda b, **k: b["road"] == r["road"] and all(b[x] == y for x, y in k.items())
        diff = lambda a, b, key: None if a[key] is None or b[key] is None else a[key] - b[key]
        base = next((b for b in runs if same(b, model="EwbBenchmark", engine=r["engine"])), None)
        if base:
            r["distance_diff_m"] = diff(r, base, "stopping_distance_m")
            r["time_diff_s"] = diff(r, base, "stopping_time_s")
        first = next(b for b in runs if same(b, model=r["model"]))
        r["engine_diff_m"] = diff(r, first, "stopping_distance_m")
    with open(os.path.join(args.out, "braking.json"), "w") as f:
        json.dump({"speed_kmh": args.speed, "requested_force_N": args.force,
                   "peak_slip_above_m_s": args.slip_speed, "contact_law": contact,
                   "step_s": args.step, "engines": args.engines,
                   "runs": runs, "trace_every": args.trace_every,
                   "traces": [{"model": m, "road": r, **thin(tr, args.trace_every)}
                              for (m, r), tr in traces.items()]},
                  f, allow_nan=False)
    print(f"\n{'model':13} {'road':4} {'engine':8} {'distance [m]':>12} {'diff [m]':>9} "
          f"{'vs {0} [m]'.format(args.engines[0]):>14} {'time [s]':>8} {'peak slip':>9} "
          f"{'F_c RMS err [N]':>15} {'wall [s]':>8}")
    shown = lambda x, form, width: f"{'-':>{width}}" if x is None else f"{x:{width}{form}}"
    for r in runs:
        print(f"{r['model']:13} {r['road']:4} {r['engine']:8} "
              f"{shown(r['stopping_distance_m'], '.4f', 12)} "
              f"{shown(r.get('distance_diff_m', 0), '.3f', 9)} "
              f"{shown(r['engine_diff_m'], '.2e', 14)} "
              f"{shown(r['stopping_time_s'], '.3f', 8)} {r['peak_slip']:9.4f} "
              f"{r['force_rms_error_N']:15.1f} {r['wall_s']:8.2f}"
              f"{'' if r['stopped'] else '  did not stop'}")
    diffs = [abs(r["engine_diff_m"]) for r in runs if r["engine_diff_m"] is not None]
    if len(args.engines) > 1 and diffs:
        print(f"the engines agree on every stopping distance to {max(diffs):.2e} m")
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
