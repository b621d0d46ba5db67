#!/usr/bin/env python3
"""ROM accuracy report: the paper's time- and frequency-domain comparison (its Figs. 2-5 and
Table 2) for any design, run on the seven FMUs themselves.

Steps all seven FMUs with fmpy under the same input, compares each ROM's clamping force with
the benchmark's (RMSE over every output sample, t = 0 included), computes each model's exact
frequency response F_c/V_m = C (jwI - A)^-1 B + D from `ewb matrices`, and recommends the
lowest-order ROM that is accurate enough. Writes report.json, report.csv and three PNG plots.

Run it with the project's .venv Python after ./build_fmu.sh, e.g.
    .venv/bin/python scripts/compare_roms.py --out target/report --set mu=0.3
"""
import argparse
import csv
import json
import math
import os
import subprocess
import sys
import time
import tomllib

import numpy as np

from cli_checks import names, writable_folder
from ewb_catalog import MODELS, NEGLECTS, ORDER, ROOT
# The FMUs' F_c is exact to within 5e-15 of its peak (crates/models/tests/accuracy.rs, test_fmus.py); the
# difference of two models is resolved to twice that. A smaller RMSE cannot be told from 0.
RESOLUTION = 1e-14
# The frequency grid's ends [rad/s], as in ewb compare.
FREQUENCY_RANGE = (1e-2, 1e6)


class UsageError(Exception):
    pass


def parse_args(argv):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--out", default=os.path.join(ROOT, "target", "report"),
                    help="output folder (default target/report)")
    ap.add_argument("--design", help="TOML design file: parameters by their FMU names")
    ap.add_argument("--set", action="append", default=[], metavar="NAME=VALUE",
                    help="override one parameter (after --design); repeatable; "
                         "actuation=tangential|optimised")
    ap.add_argument("--voltage", type=float, default=12.0, help="input amplitude [V] (12)")
    ap.add_argument("--duration", type=float, default=2.0, help="simulated time [s] (2)")
    ap.add_argument("--step", type=float, default=1e-3, help="communication step [s] (1e-3)")
    ap.add_argument("--input", choices=["step", "chirp", "random"], default="step",
                    help="step: V from t = 0; chirp: V sin, 0.1 to 20 Hz; "
                         "random: levels in [-V, V] held 0.1 s each (SplitMix64, --seed)")
    ap.add_argument("--seed", type=int, default=1,
                    help="seed of the random input, 0 to 2^64 - 1 (1)")
    ap.add_argument("--tolerance-pct", type=float, default=1.0,
                    help="largest acceptable RMSE of F_c, in %% of the benchmark's peak (1)")
    ap.add_argument("--bandwidth", type=float, default=1e3,
                    help="frequency [rad/s] up to which the Bode magnitude must stay "
                         "within 1 dB of the benchmark's (1e3)")
    ap.add_argument("--models", default=",".join(MODELS),
                    help="comma-separated models to compare (all seven); the benchmark, the "
                         "reference, is always included")
    ap.add_argument("--fmu-dir", default=os.path.join(ROOT, "target", "fmu"),
                    help="where the FMUs are (target/fmu)")
    ap.add_argument("--no-plots", action="store_true", help="skip the PNG plots")
    a = ap.parse_args(argv)
    for name in ("voltage", "duration", "step", "tolerance_pct", "bandwidth"):
        v = getattr(a, name)
        if not math.isfinite(v) or (v <= 0 and name != "voltage"):
            ap.error(f"--{name.replace('_', '-')} = {v} is not allowed: it must be a finite "
                     f"number{'' if name == 'voltage' else ' > 0'}")
    if not 0 <= a.seed < 2 ** 64:
        ap.error(f"--seed = {a.seed} is not allowed: it must be an integer from 0 to {2 ** 64 - 1}")
    if a.step > a.duration:
        ap.error(f"--step = {a.step} s is longer than --duration = {a.duration} s")
    if a.duration / a.step > 1e7:
        ap.error(f"--duration / --step = {a.duration / a.step:.3g} steps: at most 1e7")
    # The deviation is checked on the frequency grid: a bandwidth beyond it is never checked.
    if not FREQUENCY_RANGE[0] <= a.bandwidth <= FREQUENCY_RANGE[1]:
        ap.error(f"--bandwidth = {a.bandwidth:g} rad/s is not allowed: it must lie within the "
                 f"frequency grid, {FREQUENCY_RANGE[0]:g} to {FREQUENCY_RANGE[1]:g} rad/s")
    chosen = names(ap, "--models", a.models, MODELS, "model")
    # The catalog's order, the benchmark first: it is the reference of every comparison.
    a.models = [m for m in MODELS if m == MODELS[0] or m in chosen]
    if len(a.models) < 2:
        ap.error("--models names no model to compare with the benchmark: give one or more of "
                 "EwbRom1 ... EwbRom6 (or leave --models out for all)")
    why = writable_folder(a.out)
    if why:
        ap.error(why)
    return a


def fmu_path(fmu_dir, model):
    path = os.path.join(fmu_dir, model + ".fmu")
    if not os.path.exists(path):
        raise UsageError(f"{path} is missing: build the FMUs with ./build_fmu.sh")
    return path


def enumeration_items(variable):
    """Item name -> value of an Enumeration variable, from the modelDescription."""
    return {item.name: int(item.value) for item in variable.declaredType.items}


def item_name(variable, value):
    """The name of an Enumeration variable's item of the given value."""
    return {i: n for n, i in enumeration_items(variable).items()}[int(value)]


# Parameters of the simulation, not of the design: how the FMUs are stepped.
SIMULATION_SETTINGS = ("prepared_step_size",)

def read_design(args, variables):
    """The design as {FMU parameter name: value}, from --design and --set, checked against the
    FMU's parameters."""
    parameters = {v.name: v for v in variables
                  if v.causality == "parameter" and v.name not in SIMULATION_SETTINGS}
    raw = {}
    if args.design:
        try:
            with open(args.design, "rb") as f:
                raw.update(tomllib.load(f))
        except OSError as e:
            raise UsageError(f"cannot read design file {args.design}: {e.strerror}")
        except tomllib.TOMLDecodeError as e:
            raise UsageError(f"design file {args.design} is not valid TOML: {e}")
        except UnicodeDecodeError as e:
            raise UsageError(f"design file {args.design} is not UTF-8 text (byte {e.start}): "
                             f"TOML files are UTF-8")
    for s in args.set:
        if "=" not in s:
            raise UsageError(f"--set takes NAME=VALUE, got {s!r}")
        k, v = (x.strip() for x in s.split("=", 1))
        raw[k] = v
    design = {}
    for k, v in raw.items():
        if k not in parameters:
            raise UsageError(f"unknown parameter {k!r}: the parameters are "
                             f"{', '.join(parameters)}")
        if parameters[k].type == "Enumeration":
            items = enumeration_items(parameters[k])
            if isinstance(v, str) and v in items:
                design[k] = items[v]
            elif not isinstance(v, bool) and v in items.values():
                design[k] = int(v)
            else:
                allowed = " or ".join(f"{n} ({i})" for n, i in items.items())
                raise UsageError(f"{k} = {v!r} is not allowed: it must be {allowed}")
            continue
        if parameters[k].type == "Boolean":
            if isinstance(v, bool) or v in ("true", "false"):
                design[k] = v if isinstance(v, bool) else v == "true"
                continue
            raise UsageError(f"{k} = {v!r} is not allowed: it must be true or false")
        try:
            x = float(v) if parameters[k].type == "Real" else int(v)
        except (TypeError, ValueError):
            raise UsageError(f"{k} = {v!r} is not a number")
        if isinstance(v, bool):
            raise UsageError(f"{k} = {v!r} is not a number")
        design[k] = x
    if design.get("control") == enumeration_items(parameters["control"])["force"] \
            or design.get("force_control") is True:
        raise UsageError("control = force is not allowed here: the report drives the motor "
                         "voltage V_m (control = voltage)")
    full = {}
    for name, var in parameters.items():
        start = design.get(name, var.start)
        if isinstance(start, str):
            start = {"Real": float, "Boolean": lambda x: x == "true"}.get(var.type, int)(start)
        full[name] = start
    return design, full


MASK64 = 2 ** 64 - 1


def splitmix64_units(seed, count):
    """`count` numbers uniform in [0, 1) from SplitMix64 (Steele, Lea and Flood 2014) seeded
    with `seed`: the top 53 bits of each output. `ewb compare` draws the same numbers."""
    state, units = seed & MASK64, []
    for _ in range(count):
        state = (state + 0x9E3779B97F4A7C15) & MASK64
        z = state
        z = ((z ^ (z >> 30)) * 0xBF58476D1CE4E5B9) & MASK64
        z = ((z ^ (z >> 27)) * 0x94D049BB133111EB) & MASK64
        z ^= z >> 31
        units.append((z >> 11) * 2.0 ** -53)
    return units


def input_signal(args):
    """The input as (times, values) for fmpy, and a function giving the value held over the
    step that starts at t."""
    t_end = args.duration
    if args.input == "step":
        times, values = [0.0, t_end], [args.voltage, args.voltage]
    elif args.input == "chirp":
        n = int(round(t_end / args.step))
        times = [k * args.step for k in range(n + 1)]
        f0, f1 = 0.1, 20.0
        values = [args.voltage * math.sin(2 * math.pi * (f0 * t + (f1 - f0) * t * t / (2 * t_end)))
                  for t in times]
    else:
        edges = np.arange(0.0, t_end, 0.1)
        a = abs(args.voltage)
        levels = [-a + 2 * a * u for u in splitmix64_units(args.seed, len(edges))]
        times, values = [], []
        for k, (t, v) in enumerate(zip(edges, levels)):
            if k > 0:
                times.append(float(t))
                values.append(float(levels[k - 1]))
            times.append(float(t))
            values.append(float(v))
        times.append(t_end)
        values.append(float(levels[-1]))
    # The report drives V_m; F_req (force-request mode's input) is 0.
    signal = np.array([(t, v, 0.0) for t, v in zip(times, values)],
                      dtype=[("time", np.float64), ("V_m", np.float64), ("F_req", np.float64)])
    return signal


class LogCapture:
    def __init__(self):
        self.messages = []

    def __call__(self, component, instance, status, category, message):
        self.messages.append((status, message.decode("utf-8", "replace")))


def simulate(path, args, signal, start_values, progress):
    from fmpy import simulate_fmu
    log = LogCapture()
    n = int(round(args.duration / args.step))
    marks = {int(n * k / 10) for k in range(1, 10)}
    steps = [0]

    def step_finished(t, recorder):
        steps[0] += 1
        if steps[0] in marks:
            progress(steps[0] / n)
        return True

    try:
        result = simulate_fmu(path, stop_time=args.duration, output_interval=args.step,
                              input=signal, output=["F_c"], start_values=start_values,
                              logger=log, step_finished=step_finished)
    except Exception as e:
        why = "; ".join(m for s, m in log.messages if s >= 3) or str(e)
        raise UsageError(f"{os.path.basename(path)} refused the run: {why}")
    warnings = sorted({m for s, m in log.messages if s == 1})
    return result["time"], result["F_c"], warnings


# FMU parameters the matrices of the pads in contact do not depend on: r_eff and n_faces
# scale T_b; the contact law, the clearance and the supply limit shape the nonlinear brake,
# while the frequency response is that of the paper's linear model (the pads on the disc);
# the ECU's settings belong to force-request mode, which the report (driven by V_m) does not
# use.
NOT_IN_MATRICES = ("r_eff", "n_faces", "contact", "x_gap", "V_max", "control", "force_control",
                   "Kp", "Ki", "Kw", "K_theta", "T_ctrl")


def contact_law(full_design, variables):
    """The name of the contact law the time-domain runs used (the FMUs' `contact`)."""
    parameters = {v.name: v for v in variables}
    return item_name(parameters["contact"], full_design["contact"])


def ewb_matrices(model, full_design, variables):
    exe = os.path.join(ROOT, "target", "release", "ewb")
    if not os.path.exists(exe):
        raise UsageError(f"{exe} is missing: build it with ./build_fmu.sh")
    cmd = [exe, "matrices", "--model", model]
    parameters = {v.name: v for v in variables}
    for k, v in full_design.items():
        if k in NOT_IN_MATRICES:
            continue
        if parameters[k].type == "Enumeration":
            value = item_name(parameters[k], v)
        else:
            value = repr(float(v))
        cmd += ["--set", f"{k}={value}"]
    p = subprocess.run(cmd, capture_output=True, text=True)
    if p.returncode != 0:
        raise UsageError(p.stderr.strip())
    m = json.loads(p.stdout)
    return tuple(np.array(m[k], dtype=float) for k in ("A", "B", "C", "D"))


def ewb_reduction(args, full_design, variables, models):
    """Balanced truncation and residualisation of the benchmark, from `ewb compare` (the
    reduction is in double-double arithmetic, in Rust): its "reduction" JSON and the lines it
    prints below the recommendation."""
    exe = os.path.join(ROOT, "target", "release", "ewb")
    if not os.path.exists(exe):
        raise UsageError(f"{exe} is missing: build it with ./build_fmu.sh")
    parameters = {v.name: v for v in variables}
    cmd = [exe, "compare"]
    for k, v in full_design.items():
        kind = parameters[k].type
        if kind == "Enumeration":
            value = item_name(parameters[k], v)
        elif kind == "Integer":
            value = str(int(v))
        elif kind == "Boolean":
            value = "true" if v else "false"
        else:
            value = repr(float(v))
        cmd += ["--set", f"{k}={value}"]
    cmd += ["--input", args.input, "--voltage", repr(args.voltage), "--duration", repr(args.duration),
            "--step", repr(args.step), "--seed", str(args.seed),
            "--tolerance-pct", repr(args.tolerance_pct), "--bandwidth", repr(args.bandwidth),
            "--models", ",".join(models)]
    table = subprocess.run(cmd, capture_output=True, text=True)
    data = subprocess.run(cmd + ["--json"], capture_output=True, text=True)
    if table.returncode != 0 or data.returncode != 0:
        raise UsageError((table.stderr or data.stderr).strip())
    lines = table.stdout.rstrip("\n").splitlines()
    start = next(k for k, line in enumerate(lines) if line.startswith("recommended: ")) + 3
    return json.loads(data.stdout)["reduction"], lines[start:]


def frequency_response(abcd, w):
    """F_c / V_m at the frequencies w [rad/s]: C (jwI - A)^-1 B + D, first output row.

    Solved in 30-digit arithmetic (mpmath): above 1e4 rad/s |F_c / V_m| falls like w^-4 or
    faster while the motor current's share of the solution does not, and a double-precision
    solve loses F_c there (numpy.linalg.solve: more than 1e-6 from 1.8e5 rad/s on, up to 1.6e-3
    near 1e6 rad/s on the paper design)."""
    import mpmath as mp
    A, B, C, D = abcd
    with mp.workdps(30):
        Am, Bm, Cm = mp.matrix(A.tolist()), mp.matrix(B.tolist()), mp.matrix(C[:1].tolist())
        eye = mp.eye(A.shape[0])
        return np.array([complex((Cm * mp.lu_solve(mp.mpc(0, x) * eye - Am, Bm))[0, 0])
                         + D[0, 0] for x in w])


def recommend(rows, tolerance_pct, bandwidth):
    ok = [r for r in rows[1:]
          if r["rmse_pct"] <= tolerance_pct and r["bode_max_dev_dB"] <= 1.0]
    if not ok:
        worst = ", ".join(f"{r['id']} ({r['rmse_pct']:.3g} %, {r['bode_max_dev_dB']:.3g} dB)"
                          for r in rows[1:])
        return "EwbBenchmark", (f"no ROM keeps its F_c RMSE within {tolerance_pct} % and its "
                                f"Bode magnitude within 1 dB up to {bandwidth:g} rad/s: {worst}")
    best = min(ok, key=lambda r: (r["order"], r["rmse_pct"]))
    simpler = [r for r in rows[1:] if r["order"] < best["order"]]
    why_not = "; ".join(
        f"{r['id']} (order {r['order']}) fails: "
        + ", ".join(x for x in [
            f"RMSE {r['rmse_pct']:.3g} % > {tolerance_pct} %" if r["rmse_pct"] > tolerance_pct else "",
            f"Bode deviation {r['bode_max_dev_dB']:.3g} dB > 1 dB" if r["bode_max_dev_dB"] > 1 else "",
        ] if x)
        for r in sorted(simpler, key=lambda r: r["order"]))
    reason = (f"{best['id']} is the lowest-order model (order {best['order']}, neglecting "
              f"{' and '.join(best['neglects'])}) whose F_c RMSE ({best['rmse_pct']:.3g} % of the "
              f"benchmark's peak) is within {tolerance_pct} % and whose Bode magnitude stays within "
              f"{best['bode_max_dev_dB']:.2g} dB (<= 1 dB) of the benchmark's up to {bandwidth:g} rad/s"
              + (f". Simpler: {why_not}" if why_not else ""))
    return best["id"], reason


def fmt(x, resolved=True):
    return f"{x:.4g}" if resolved else f"< {x:.1g}"


def main(argv=None):
    args = parse_args(argv if argv is not None else sys.argv[1:])
    from fmpy import read_model_description
    models = args.models
    paths = {m: fmu_path(args.fmu_dir, m) for m in models}
    md = read_model_description(paths["EwbBenchmark"])
    changes, full = read_design(args, md.modelVariables)
    signal = input_signal(args)
    os.makedirs(args.out, exist_ok=True)

    print(f"compare_roms: {len(models)} FMUs, {args.input} input {args.voltage:g} V, "
          f"{args.duration:g} s at {args.step:g} s, {contact_law(full, md.modelVariables)} "
          f"contact")
    runs, warnings = {}, set()
    for k, model in enumerate(models, 1):
        t0 = time.perf_counter()
        label = f"  [{k}/{len(models)}] {model:13}"
        def progress(frac, label=label):
            if sys.stdout.isatty():
                print(f"\r{label} {100 * frac:3.0f} %", end="", flush=True)
        times, f_c, w = simulate(paths[model], args, signal, changes, progress)
        warnings.update(w)
        runs[model] = (np.asarray(times), np.asarray(f_c))
        print(f"\r{label} done in {time.perf_counter() - t0:.2f} s", flush=True)
    for w in sorted(warnings):
        print(f"compare_roms: warning from the FMUs: {w}")

    t, bench = runs["EwbBenchmark"]
    peak = float(np.max(np.abs(bench)))
    if peak == 0.0:
        raise UsageError("the benchmark's F_c stays 0 under this input (the pads never touch "
                         f"the disc): there is nothing to compare; touch the disc (a smaller "
                         f"x_gap = {full['x_gap']!r} m, a longer --duration, a larger --voltage)")
    w = np.logspace(-2, 6, 641)
    print("compare_roms: frequency responses (30-digit solves)", flush=True)
    responses = {m: frequency_response(ewb_matrices(m, full, md.modelVariables), w)
                 for m in models}
    in_band = w <= args.bandwidth
    rows = []
    for model in models:
        err = runs[model][1] - bench
        rmse = float(np.sqrt(np.mean(err ** 2)))
        dev = 20 * np.log10(np.abs(responses[model] / responses["EwbBenchmark"]))
        phase = np.degrees(np.angle(responses[model] / responses["EwbBenchmark"]))
        departs = w[np.abs(dev) > 1.0]
        rows.append({
            "id": model,
            "order": ORDER[model],
            "neglects": NEGLECTS[model],
            "rmse_N": rmse,
            "rmse_pct": 100 * rmse / peak,
            "rmse_resolved": rmse > 10 * RESOLUTION * peak,
            "max_abs_err_N": float(np.max(np.abs(err))),
            "bode_max_dev_dB": float(np.max(np.abs(dev[in_band]))),
            "bode_max_phase_dev_deg": float(np.max(np.abs(phase[in_band]))),
            "bode_departs_1dB_rad_s": float(departs[0]) if len(departs) else None,
            "dc_gain_N_per_V": float(np.abs(responses[model][0])),
        })
    recommended, reason = recommend(rows, args.tolerance_pct, args.bandwidth)
    law = contact_law(full, md.modelVariables)
    reduction, reduction_lines = ewb_reduction(args, full, md.modelVariables, models)
    report = {
        "design": full,
        "contact_law": law,
        "input": {"kind": args.input, "voltage_V": args.voltage, "duration_s": args.duration,
                  "step_s": args.step, "samples": len(t),
                  **({"seed": args.seed} if args.input == "random" else {})},
        "benchmark_peak_F_c_N": peak,
        "rmse_resolution_N": RESOLUTION * peak,
        "tolerance_pct": args.tolerance_pct,
        "bandwidth_rad_s": args.bandwidth,
        "models": rows,
        "recommended": recommended,
        "reason": reason,
        "plots": [] if args.no_plots else plot_names(args),
        "reduction": reduction,
    }
    with open(os.path.join(args.out, "report.json"), "w") as f:
        json.dump(report, f, indent=2)
    columns = ["id", "order", "neglects", "rmse_N", "rmse_pct", "max_abs_err_N",
               "bode_max_dev_dB", "bode_departs_1dB_rad_s"]
    with open(os.path.join(args.out, "report.csv"), "w", newline="") as f:
        wr = csv.writer(f)
        wr.writerow(columns)
        for r in rows:
            wr.writerow([" ".join(r[c]) if c == "neglects" else r[c] for c in columns])

    print()
    print(f"{'model':13} {'order':>5} {'neglects':12} {'RMSE [N]':>10} {'RMSE [%]':>10} "
          f"{'max err [N]':>11} {'Bode dev [dB]':>13} {'departs at [rad/s]':>18}")
    for r in rows:
        res = r["rmse_resolved"] or r["id"] == "EwbBenchmark"
        res_n = RESOLUTION * peak * 10
        dep = r["bode_departs_1dB_rad_s"]
        print(f"{r['id']:13} {r['order']:5d} {','.join(r['neglects']) or '-':12} "
              f"{fmt(r['rmse_N'] if res else res_n, res):>10} "
              f"{fmt(r['rmse_pct'] if res else 100 * res_n / peak, res):>10} "
              f"{r['max_abs_err_N']:11.4g} {r['bode_max_dev_dB']:13.3g} "
              f"{(f'{dep:.3g}' if dep else '-'):>18}")
    print(f"\nbenchmark peak F_c {peak:.6g} N; RMSE below {10 * RESOLUTION * peak:.1g} N is below "
          "double-precision resolution")
    print(f"recommended: {recommended}\n  {reason}")
    print()
    print("\n".join(reduction_lines))
    plots = [] if args.no_plots else plot(args, runs, signal, w, responses, peak, reduction)
    print(f"compare_roms: wrote {', '.join(['report.json', 'report.csv'] + plots)} in {args.out}")
    return report


# The reference model (the first of the catalog) bold and black; the ROMs in the catalog's
# order, each a colour and a dash pattern of its own.
_COLOURS = ["tab:red", "tab:blue", "tab:green", "tab:orange", "tab:purple", "tab:brown",
            "tab:pink", "tab:olive", "tab:cyan"]
_DASHES = ["--", ":", "-."]
STYLE = {m: (dict(color="black", lw=2.5) if k == 0 else
             dict(color=_COLOURS[(k - 1) % len(_COLOURS)], ls=_DASHES[(k - 1) % len(_DASHES)]))
         for k, m in enumerate(MODELS)}


def label(model):
    n = NEGLECTS[model]
    return f"{model} (order {ORDER[model]}{', no ' + ', '.join(n) if n else ''})"


def phase_deg(h):
    """Continuous phase [deg]. A lightly damped pole pair (the wedge/screw mode, Q ~ 1e8) turns
    the phase by -180 deg between two grid points, which plain unwrapping cannot tell from
    +180 deg: such a jump is taken as the pole pair's -180 deg."""
    step = np.angle(h[1:] / h[:-1])
    step = np.where(np.abs(step) > 0.99 * np.pi, -np.pi, step)
    return np.degrees(np.concatenate([[np.angle(h[0])], np.angle(h[0]) + np.cumsum(step)]))


# Curves closer than this fraction of their range cannot be told apart in the plots (about a
# pixel of a 5-inch axis at 120 dpi): the legend says they coincide.
COINCIDE = 2e-3


def coinciding(curves, span):
    """Groups of models (in order) whose curves differ by less than COINCIDE * span
    everywhere: each group is drawn once, its first model's style, all names in the legend."""
    groups = []
    for m, y in curves.items():
        for g in groups:
            if np.max(np.abs(y - curves[g[0]])) < COINCIDE * span:
                g.append(m)
                break
        else:
            groups.append([m])
    return groups


def group_label(group):
    if len(group) == 1:
        return label(group[0])
    return f"{label(group[0])} = {', '.join(group[1:])} (coincide)"


def plot_names(args):
    """The plots, named after the input: step_responses.png for a step, and so on."""
    return [f"{args.input}_responses.png", "errors.png", "bode.png", "reduction.png"]


def plot_reduction(path, reduction):
    """The Hankel singular values of F_c/V_m, the a-priori bound of each order, the balanced
    models' H-infinity errors and the physical ROMs' at their orders."""
    import matplotlib.pyplot as plt
    hsv = reduction.get("hankel_singular_values")
    if not hsv:
        return
    fig, ax = plt.subplots(figsize=(8, 5.5))
    orders = np.arange(1, len(hsv) + 1)
    ax.semilogy(orders, hsv, "ko-", label="Hankel singular value sigma_k")
    fc = [m for m in reduction["models"] if m["outputs"] == ["F_c"]]
    bt = [m for m in fc if m["method"] == "bt"]
    ax.semilogy([m["order"] for m in bt], [m["bound"] for m in bt], "s--", color="tab:gray",
                label="a-priori bound 2 (sigma_{r+1} + ... + sigma_n) at order r")
    for method, marker, colour in (("bt", "v", "tab:blue"), ("spa", "^", "tab:green")):
        ms = [m for m in fc if m["method"] == method]
        ax.semilogy([m["order"] for m in ms], [m["hinf_error"] for m in ms], marker, color=colour,
                    ms=9, ls="none", label=f"{method.upper()}: H-infinity error at order r")
    for model, err in reduction.get("rom_hinf_errors", {}).items():
        if err is not None:
            ax.semilogy([ORDER[model]], [err], "D", color="tab:red", ms=7, ls="none")
            ax.annotate(model, (ORDER[model], err), textcoords="offset points", xytext=(6, 2),
                        fontsize=8, color="tab:red")
    ax.semilogy([], [], "D", color="tab:red", ls="none",
                label="the paper's ROMs: H-infinity error at their order")
    ax.set(xlabel="order k (or r)", ylabel="[N/V]", xticks=orders,
           title="F_c/V_m: Hankel singular values, bounds and errors")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def plot(args, runs, signal, w, responses, peak, reduction):
    """The responses below their input, the errors, the Bode plot and the reduction's
    Hankel singular values. Returns the names."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    names = plot_names(args)
    models = list(runs)

    title = f"{args.input} input, {args.voltage:g} V"
    fig, (top, ax) = plt.subplots(2, 1, figsize=(9, 7), sharex=True,
                                  gridspec_kw={"height_ratios": [1, 2.5]})
    top.plot(signal["time"], signal["V_m"], color="gray", lw=1)
    top.set(ylabel="input V_m [V]", title=f"Clamping force of the models ({title})")
    top.grid(True, alpha=0.3)
    for group in coinciding({m: runs[m][1] for m in models}, peak):
        t, f = runs[group[0]]
        ax.plot(t, f / 1e3, label=group_label(group), **STYLE[group[0]])
    ax.set(xlabel="time [s]", ylabel="clamping force F_c [kN]")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(args.out, names[0]), dpi=120)
    plt.close(fig)

    fig, ax = plt.subplots(figsize=(9, 5.5))
    floor = RESOLUTION * peak
    t, bench = runs[models[0]]
    for m in models[1:]:
        err = np.maximum(np.abs(runs[m][1] - bench), floor)
        ax.semilogy(t, err, label=label(m), **STYLE[m])
    ax.axhline(floor, color="gray", lw=0.8)
    ax.text(t[-1], floor * 1.5, "double-precision resolution", ha="right", va="bottom",
            fontsize=8, color="gray")
    ax.set(xlabel="time [s]", ylabel="|F_c - F_c of the benchmark| [N]",
           title=f"Error of each ROM against the benchmark ({title})")
    ax.grid(True, which="both", alpha=0.3)
    if len(models) > 1:
        ax.legend(fontsize=8, loc="center right")
    fig.tight_layout()
    fig.savefig(os.path.join(args.out, names[1]), dpi=120)
    plt.close(fig)

    fig, (a1, a2) = plt.subplots(2, 1, figsize=(9, 8), sharex=True)
    magnitude = {m: 20 * np.log10(np.abs(responses[m])) for m in models}
    phase = {m: phase_deg(responses[m]) for m in models}
    span = max(np.ptp(np.concatenate(list(magnitude.values()))), 1e-9)
    phase_span = max(np.ptp(np.concatenate(list(phase.values()))), 1e-9)
    # Coinciding in the Bode plot: in magnitude and in phase.
    groups = [g for g in coinciding(magnitude, span)]
    groups = [sub for g in groups for sub in coinciding({m: phase[m] for m in g}, phase_span)]
    for group in sorted(groups, key=lambda g: models.index(g[0])):
        m = group[0]
        a1.semilogx(w, magnitude[m], label=group_label(group), **STYLE[m])
        a2.semilogx(w, phase[m], **STYLE[m])
    for a in (a1, a2):
        a.axvline(args.bandwidth, color="gray", lw=0.8)
        a.grid(True, which="both", alpha=0.3)
    a1.text(args.bandwidth * 1.1, a1.get_ylim()[0], f"bandwidth {args.bandwidth:g} rad/s",
            fontsize=8, color="gray", va="bottom")
    a1.set(ylabel="|F_c / V_m| [dB re 1 N/V]",
           title="Frequency response F_c / V_m = C (jwI - A)^-1 B + D")
    a2.set(xlabel="angular frequency w [rad/s]", ylabel="phase [deg]")
    a1.legend(fontsize=8, loc="lower left")
    fig.tight_layout()
    fig.savefig(os.path.join(args.out, names[2]), dpi=120)
    plt.close(fig)
    plot_reduction(os.path.join(args.out, names[3]), reduction)
    return names


if __name__ == "__main__":
    try:
        main()
    except UsageError as e:
        print(f"compare_roms: {e}", file=sys.stderr)
        sys.exit(2)
