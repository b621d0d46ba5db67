"""scripts/compare_roms.py: the paper's ROM comparison, checked against what the paper found
and against an independent extended-precision computation of the RMSE."""
import json
import os
import subprocess
import sys

import mpmath as mp
import pytest

import reference as ref

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(ROOT, "scripts"))
import compare_roms  # noqa: E402


@pytest.fixture(scope="module")
def paper(tmp_path_factory):
    out = tmp_path_factory.mktemp("paper")
    report = compare_roms.main(["--out", str(out)])
    return out, report


def by_id(report):
    return {m["id"]: m for m in report["models"]}


def test_paper_design_reproduces_the_papers_findings(paper):
    out, report = paper
    m = by_id(report)
    # ROMs 1, 4 and 6 share one error: neglecting L_m dominates it.
    group_a = [m[k]["rmse_pct"] for k in ("EwbRom1", "EwbRom4", "EwbRom6")]
    assert max(group_a) - min(group_a) <= 1e-5 * max(group_a)
    assert 1.0 < min(group_a) < 5.0
    # ROM 2 is near zero (below the resolution of double precision).
    assert not m["EwbRom2"]["rmse_resolved"]
    assert m["EwbRom2"]["rmse_N"] <= 10 * report["rmse_resolution_N"]
    # ROMs 3 and 5 are far below 1 % and nearly equal.
    r3, r5 = m["EwbRom3"]["rmse_pct"], m["EwbRom5"]["rmse_pct"]
    assert r3 < 1e-4 and r5 < 1e-4
    assert abs(r3 - r5) <= 1e-3 * r3
    # The paper's choice: ROM 5, the simplest acceptable model (ROM 6 fails on accuracy).
    assert report["recommended"] == "EwbRom5"
    assert "EwbRom6 (order 2) fails" in report["reason"]
    # The FMUs' default law; its 12 V step never lifts the pads (test_contact.py), so the
    # numbers are those of the paper's linear equations.
    assert report["contact_law"] == "unilateral"
    # ROMs 3 and 5 leave the benchmark's Bode curve on the skirt of the wedge/screw
    # resonance near 5e4 rad/s (1 dB where the benchmark's 1/(1 - (w/wn)^2) reaches 1 dB).
    for k in ("EwbRom3", "EwbRom5"):
        assert 1e4 <= m[k]["bode_departs_1dB_rad_s"] <= 5e4, m[k]
        assert m[k]["bode_max_dev_dB"] < 0.01
    for name in ("report.json", "report.csv", "step_responses.png", "errors.png", "bode.png",
                 "reduction.png"):
        assert os.path.getsize(out / name) > 1000 or name.endswith(".csv")
    saved = json.load(open(out / "report.json"))
    assert saved["recommended"] == "EwbRom5"
    assert saved["plots"] == ["step_responses.png", "errors.png", "bode.png", "reduction.png"]


def test_rmse_equals_an_independent_extended_precision_computation(paper):
    _, report = paper
    times = [k * 1e-3 for k in range(2001)]
    bench = ref.simulate("EwbBenchmark", ref.PAPER, times, [12.0] * len(times))["F_c"]
    for model in ref.MODELS[1:]:
        # The same models in mpmath at 40 digits: differences taken before rounding to f64.
        A, B, C, D = ref.matrices(model, ref.PAPER)
        Ab, Bb, Cb, Db = ref.matrices("EwbBenchmark", ref.PAPER)
        step, stepb = ref.ExactStep(A, B), ref.ExactStep(Ab, Bb)
        Ad, Bd = step.matrices(1e-3)
        Abd, Bbd = stepb.matrices(1e-3)
        x, xb = mp.zeros(A.rows, 1), mp.zeros(Ab.rows, 1)
        total = ((C * x + D * 12)[0, 0] - (Cb * xb + Db * 12)[0, 0]) ** 2
        for _ in range(2000):
            x, xb = Ad * x + Bd * 12, Abd * xb + Bbd * 12
            total += ((C * x + D * 12)[0, 0] - (Cb * xb + Db * 12)[0, 0]) ** 2
        exact = float(mp.sqrt(total / 2001))
        got = by_id(report)[model]
        if got["rmse_resolved"]:
            assert abs(got["rmse_N"] - exact) <= 1e-6 * exact, (model, got["rmse_N"], exact)
        else:
            # Below resolution: both the report's value and the exact one are below it.
            assert exact < 10 * report["rmse_resolution_N"] and model == "EwbRom2"
    assert abs(report["benchmark_peak_F_c_N"] - max(abs(b) for b in bench)) < 1e-9 * 4e4


def test_a_fast_low_inductance_motor_changes_the_recommendation(tmp_path):
    """With L_m = 0.2 mH the motor's electrical time constant L_m/R_m is 0.4 ms, far below
    the brake's mechanical dynamics (poles near 0.4 rad/s), so neglecting the inductance
    costs only 0.02 % of F_c: ROM 6, the 2nd-order model that also neglects D_a and M_w,
    becomes acceptable, and it is the simplest. The paper's point: the best ROM depends on
    the design."""
    report = compare_roms.main(["--out", str(tmp_path), "--set", "L_m=2e-4", "--no-plots"])
    m = by_id(report)
    assert report["recommended"] == "EwbRom6"
    assert m["EwbRom6"]["rmse_pct"] < 0.1
    assert m["EwbRom6"]["bode_max_dev_dB"] <= 1.0
    assert report["design"]["L_m"] == 2e-4


@pytest.mark.parametrize("args, message", [
    (["--set", "Q=1"], "unknown parameter 'Q'"),
    (["--set", "mu"], "--set takes NAME=VALUE"),
    (["--set", "mu=abc"], "mu = 'abc' is not a number"),
    (["--set", "actuation=diagonal"], "actuation = 'diagonal' is not allowed"),
    (["--set", "K_a=-1"], "K_a = -1.0 is not allowed: it must be a finite number > 0"),
    (["--set", "D_a=0"], "D_a = 0.0 is not allowed: it must be > 0 for EwbRom3"),
    (["--step", "0"], "--step = 0.0 is not allowed"),
    (["--input", "sine"], "invalid choice: 'sine'"),
    (["--design", "/nonexistent.toml"], "cannot read design file"),
    (["--models", "EwbRom5,EwbRom9"], "unknown model 'EwbRom9'"),
])
def test_bad_options_get_clear_messages(tmp_path, args, message):
    p = subprocess.run([sys.executable, os.path.join(ROOT, "scripts", "compare_roms.py"),
                        "--out", str(tmp_path), "--no-plots", *args],
                       capture_output=True, text=True)
    assert p.returncode == 2, p.stdout + p.stderr
    assert message in p.stderr, p.stderr


def test_design_files_and_other_inputs(tmp_path):
    design = tmp_path / "design.toml"
    design.write_text('actuation = "tangential"\nmu = 0.3\nr_eff = 0.15\n')
    for kind in ("chirp", "random"):
        report = compare_roms.main(["--out", str(tmp_path), "--design", str(design),
                                    "--input", kind, "--duration", "0.5", "--no-plots"])
        assert report["design"]["actuation"] == 1 and report["design"]["mu"] == 0.3
        assert report["input"]["kind"] == kind and report["input"]["samples"] == 501
        assert all(m["rmse_N"] >= 0 for m in report["models"])


def test_chosen_models_and_a_plot_named_after_its_input(tmp_path):
    """--models compares those against the benchmark (always the reference); the responses'
    plot is named after the input, which it shows above them."""
    report = compare_roms.main(["--out", str(tmp_path), "--models", "EwbRom6,EwbRom5",
                                "--input", "chirp", "--duration", "0.5"])
    assert [m["id"] for m in report["models"]] == ["EwbBenchmark", "EwbRom5", "EwbRom6"]
    assert report["recommended"] == "EwbRom5"
    assert report["plots"][0] == "chirp_responses.png"
    assert (tmp_path / "chirp_responses.png").exists()
    assert not (tmp_path / "step_responses.png").exists()


def test_curves_that_coincide_share_one_legend_entry():
    """Within 0.2 % of the range the curves are one line in the plot: grouped, in order."""
    import numpy as np
    t = np.linspace(0, 1, 101)
    curves = {"EwbBenchmark": t, "EwbRom1": t + 0.01, "EwbRom2": t + 1e-4, "EwbRom3": t + 0.0101}
    groups = compare_roms.coinciding(curves, 1.0)
    assert groups == [["EwbBenchmark", "EwbRom2"], ["EwbRom1", "EwbRom3"]]
    assert compare_roms.group_label(groups[0]).endswith("= EwbRom2 (coincide)")
    assert compare_roms.group_label(["EwbRom1"]) == compare_roms.label("EwbRom1")


def test_the_shipped_designs_are_what_they_say():
    """scripts/designs/paper.toml is the FMUs' default design, value for value (their start
    values, independent of the file), and `ewb` reads both files to the same matrices as the
    scripts' parameters give."""
    from fmpy import read_model_description
    from types import SimpleNamespace
    variables = read_model_description(compare_roms.fmu_path(
        os.path.join(ROOT, "target", "fmu"), "EwbBenchmark")).modelVariables
    starts = {v.name: v.start for v in variables if v.causality == "parameter"
              and v.name not in compare_roms.SIMULATION_SETTINGS}
    designs = os.path.join(ROOT, "scripts", "designs")
    paper, _ = compare_roms.read_design(
        SimpleNamespace(design=os.path.join(designs, "paper.toml"), set=[]), variables)
    assert len(paper) == 16
    for name, value in paper.items():
        assert value == type(value)(starts[name]), name
    fast, full = compare_roms.read_design(
        SimpleNamespace(design=os.path.join(designs, "fast-motor.toml"), set=[]), variables)
    assert fast == {"J_m": 7.094e-4, "L_m": 4.6e-3}
    exe = os.path.join(ROOT, "target", "release", "ewb")
    for name, want in (("paper.toml", {}), ("fast-motor.toml", fast)):
        got = subprocess.run([exe, "matrices", "--model", "EwbRom1", "--design",
                              os.path.join(designs, name)], capture_output=True, text=True)
        sets = [a for k, v in want.items() for a in ("--set", f"{k}={v!r}")]
        expected = subprocess.run([exe, "matrices", "--model", "EwbRom1", *sets],
                                  capture_output=True, text=True)
        assert got.returncode == 0 and json.loads(got.stdout) == json.loads(expected.stdout), name
