"""`ewb compare` (the comparison in Rust, no FMI) against scripts/compare_roms.py (the seven
FMUs stepped by fmpy, Bode curves from 30-digit mpmath solves): the same numbers for several
designs and inputs; and its double-double frequency responses against the 30-digit solves
where double precision fails."""
import json
import os
import subprocess
import sys

import numpy as np
import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(ROOT, "scripts"))
import compare_roms  # noqa: E402

EWB = os.path.join(ROOT, "target", "release", "ewb")
DESIGNS = os.path.join(ROOT, "scripts", "designs")


def compare_roms_report(args):
    """compare_roms.py's report.json, run in a process of its own: its fmpy logger (a
    logger of its own, to capture the FMUs' messages) stays registered in fmpy's native
    logger proxy after the run, and a later simulation in this process with fmpy's default
    logger would call it after it is freed (fmpy 0.3.32)."""
    p = subprocess.run([sys.executable, os.path.join(ROOT, "scripts", "compare_roms.py"), *args],
                       capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    out = args[args.index("--out") + 1]
    with open(os.path.join(out, "report.json")) as f:
        return json.load(f)


def ewb_compare(args):
    """The JSON `ewb compare --json` prints ({} when it writes report.json: --out)."""
    p = subprocess.run([EWB, "compare", "--json", *args], capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    return {} if p.stdout.startswith("ewb compare: wrote ") else json.loads(p.stdout)


# Designs and inputs: the paper's step; a fast motor (ROM 6 suffices); the tangential wedge
# with mu = 0.3 under the chirp; a 0.1 mm clearance (the pads travel before they touch, and
# lift again) under the random input with a step that does not divide its 0.1 s levels (fmpy
# cuts those steps); linear contact with a high supply limit and a 20 V input.
CASES = {
    "paper-step": [],
    "fast-motor-step": ["--design", os.path.join(DESIGNS, "fast-motor.toml")],
    "tangential-chirp": ["--set", "actuation=tangential", "--set", "mu=0.3",
                         "--input", "chirp", "--duration", "1"],
    "clearance-random": ["--set", "x_gap=3e-5", "--set", "J_m=7e-4", "--input", "random",
                         "--seed", "1", "--duration", "1.05", "--step", "3e-3"],
    "linear-overvoltage": ["--set", "contact=linear", "--set", "V_max=24", "--voltage", "20",
                           "--set", "K_a=2e8", "--duration", "0.5"],
}


def close(a, b, rel, floor=0.0):
    return abs(a - b) <= rel * max(abs(a), abs(b)) + floor


@pytest.mark.parametrize("case", CASES)
def test_ewb_compare_equals_compare_roms(tmp_path, case):
    # The same command line for both: ewb compare takes compare_roms.py's options.
    args = ["--out", str(tmp_path), "--no-plots", *CASES[case]]
    report = compare_roms_report(args)
    os.remove(tmp_path / "report.json")
    assert ewb_compare(args) == {} and (tmp_path / "report.json").exists()
    rust = json.load(open(tmp_path / "report.json"))
    assert set(rust) == set(report)
    for key in ("design", "contact_law", "input", "tolerance_pct", "bandwidth_rad_s",
                "recommended", "reason"):
        assert rust[key] == report[key], key
    peak = report["benchmark_peak_F_c_N"]
    assert close(rust["benchmark_peak_F_c_N"], peak, 1e-12)
    # Below the resolution an RMSE is rounding noise of either side.
    resolution = 10 * report["rmse_resolution_N"]
    resolved = 0
    for r, p in zip(rust["models"], report["models"]):
        assert set(r) == set(p)
        assert (r["id"], r["order"], r["neglects"]) == (p["id"], p["order"], p["neglects"])
        if p["rmse_resolved"]:
            resolved += 1
            # Each side is exact to 5e-15 of the peak, the FMUs composing a new step length
            # from their design's exact steps of 2^k s where the library discretises it
            # (issue 33): two RMSEs agree to 1e-9 of themselves or to that resolution.
            assert close(r["rmse_N"], p["rmse_N"], 1e-9, resolution), \
                (r["id"], r["rmse_N"], p["rmse_N"])
            assert close(r["rmse_pct"], p["rmse_pct"], 1e-9, 100 * resolution / peak)
        else:
            assert r["rmse_N"] <= resolution and p["rmse_N"] <= resolution
        assert close(r["max_abs_err_N"], p["max_abs_err_N"], 1e-9, resolution)
        # The Bode figures: both from curves accurate to double precision; their ratio in dB
        # and degrees is resolved to about 1e-13 absolute.
        assert close(r["bode_max_dev_dB"], p["bode_max_dev_dB"], 1e-9, 1e-11), r["id"]
        assert close(r["bode_max_phase_dev_deg"], p["bode_max_phase_dev_deg"], 1e-9, 1e-9)
        assert close(r["dc_gain_N_per_V"], p["dc_gain_N_per_V"], 1e-12)
        if p["bode_departs_1dB_rad_s"] is None:
            assert r["bode_departs_1dB_rad_s"] is None
        else:
            assert close(r["bode_departs_1dB_rad_s"], p["bode_departs_1dB_rad_s"], 1e-14)
    assert resolved >= 3


def test_frequency_responses_equal_30_digit_solves():
    """On the paper design and a fast motor, every model's F_c/V_m at the report's 641
    frequencies, against compare_roms.py's 30-digit mpmath solves: within 1e-13 relative
    everywhere, up to 1e6 rad/s, where a double-precision solve is wrong by up to 50 %."""
    from fmpy import read_model_description
    variables = read_model_description(
        os.path.join(ROOT, "target", "fmu", "EwbBenchmark.fmu")).modelVariables
    from types import SimpleNamespace
    worst_double = 0.0
    for design in (None, os.path.join(DESIGNS, "fast-motor.toml")):
        args = ["--design", design] if design else []
        rust = ewb_compare([*args, "--responses"])["frequency_response"]
        w = np.array(rust["w_rad_s"])
        assert np.allclose(w, np.logspace(-2, 6, 641), rtol=1e-15, atol=0)
        _, full = compare_roms.read_design(SimpleNamespace(design=design, set=[]), variables)
        for model in compare_roms.MODELS:
            abcd = compare_roms.ewb_matrices(model, full, variables)
            exact = compare_roms.frequency_response(abcd, w)
            h = np.array(rust[model]["re"]) + 1j * np.array(rust[model]["im"])
            err = np.max(np.abs(h - exact) / np.abs(exact))
            assert err <= 1e-13, (design, model, err)
            A, B, C, D = abcd
            double = np.array([(C[:1] @ np.linalg.solve(1j * x * np.eye(len(A)) - A, B))[0, 0]
                               for x in w])
            worst_double = max(worst_double, np.max(np.abs(double - exact) / np.abs(exact)))
    # The test discriminates: plain double precision misses this bound by far.
    assert worst_double > 1e-6, worst_double


@pytest.mark.parametrize("case", ["paper-step", "fast-motor-step", "tangential-chirp"])
def test_ewb_compare_prints_the_table_of_the_report(tmp_path, case):
    """`ewb compare` without --json prints the table scripts/report.sh prints (compare_roms.py,
    from the seven FMUs under fmpy), line for line, with the recommendation and its reason."""
    p = subprocess.run([sys.executable, os.path.join(ROOT, "scripts", "compare_roms.py"),
                        "--out", str(tmp_path), "--no-plots", *CASES[case]],
                       capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    lines = p.stdout.splitlines()
    start = next(k for k, line in enumerate(lines) if line.startswith("model "))
    # To the end of the table: the recommendation and the balanced reduction below it.
    end = next(k for k, line in enumerate(lines) if line.startswith("compare_roms: wrote"))
    ours = subprocess.run([EWB, "compare", *CASES[case]], capture_output=True, text=True)
    assert ours.returncode == 0, ours.stderr
    ours = ours.stdout.rstrip("\n").splitlines()
    theirs = lines[start:end]
    assert len(ours) == len(theirs) and ours[0] == theirs[0]
    # The rows column by column: names exactly, numbers to the 4 digits printed, and
    # rounding noise (a model against itself, 1e-15 dB) as zero.
    columns = [(0, 13), (14, 19), (20, 32), (33, 43), (44, 54), (55, 66), (67, 80), (81, 99)]
    for a, b in zip(ours[1:], theirs[1:]):
        if not a.startswith("Ewb"):
            assert a == b
            continue
        assert len(a) == len(b) == len(ours[0]), (a, b)
        for lo, hi in columns:
            x, y = a[lo:hi].strip(), b[lo:hi].strip()
            try:
                assert close(float(x), float(y), 1.5e-3, floor=1e-9), (a, b)
            except ValueError:
                assert x == y, (a, b)


@pytest.mark.parametrize("args, message", [
    (["compare", "--set", "Q=1"], 'unknown parameter "Q"'),
    (["compare", "--set", "mu"], "--set takes NAME=VALUE"),
    (["compare", "--set", "mu=abc"], 'mu = "abc" is not a number'),
    (["compare", "--set", "contact=sticky"], "it must be linear (1) or unilateral (2)"),
    (["compare", "--set", "K_a=-1"], "K_a = -1.0 is not allowed: it must be a finite number > 0"),
    (["compare", "--set", "D_a=0"], "EwbRom3: parameter D_a = 0.0 is not allowed: it must be > 0"),
    (["compare", "--set", "control=force"], "control = force is not allowed here"),
    (["compare", "--step", "0"], "--step = 0.0 is not allowed"),
    (["compare", "--input", "sine"], '--input = "sine" is not allowed'),
    (["compare", "--seed", "-1"], '--seed = "-1" is not allowed'),
    (["compare", "--design", "/nonexistent.toml"], "cannot read design file"),
    (["compare", "--models", "EwbRom5,EwbRom9"], "EwbRom9"),
    (["compare", "--set", "x_gap=1e-4", "--set", "contact=linear"], "not allowed with contact = linear"),
    (["compare", "--set", "x_gap=1e-4", "--set", "J_m=7e-4", "--input", "random", "--seed", "7",
      "--duration", "1.05"], "the pads never touch the disc"),
    (["sweep", "--vary", "L_m=1:2:lin:2", "--vary", "mu=0:1:lin:2", "--vary", "J_m=1:2:lin:2"],
     "a sweep varies one or two parameters (--vary), not 3"),
    (["sweep", "--vary", "L_m=1:2:lin:2", "--vary", "L_m=1:3:lin:2"], "--vary L_m is given twice"),
    (["sweep", "--vary", "L_m=1:2:lin:2", "--rows", "0:3"], '--rows = "0:3" is not allowed'),
    (["sweep", "--vary", "L_m=1:2:lin:2", "--threads", "0"], '--threads = "0" is not allowed'),
    (["sweep", "--vary", "L_m=1:2:lin:400", "--vary", "mu=0:1:lin:400"], "at most 100000"),
    (["sweep", "--vary", "actuation=1:2:lin:2"], "it is not a numeric parameter"),
    (["sweep", "--set", "mu=0.3"], "a sweep varies one or two parameters (--vary), not 0"),
])
def test_bad_options_get_clear_messages(args, message):
    """`ewb compare` and `ewb sweep` name the offending value and what is allowed."""
    p = subprocess.run([EWB, *args], capture_output=True, text=True)
    assert p.returncode in (1, 2), p.stdout
    assert message in p.stderr, p.stderr


def test_compare_roms_refuses_force_mode(tmp_path):
    p = subprocess.run([sys.executable, os.path.join(ROOT, "scripts", "compare_roms.py"),
                        "--out", str(tmp_path), "--no-plots", "--set", "force_control=true"],
                       capture_output=True, text=True)
    assert p.returncode == 2 and "control = force is not allowed here" in p.stderr, p.stderr
