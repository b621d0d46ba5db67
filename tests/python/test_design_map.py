"""`ewb sweep` and scripts/design_map.py: the table of a grid of designs (invalid and
self-locking ones marked), its agreement with compare_roms.py on the FMUs, the maps, and the
same table from a dask.distributed cluster of 2 workers as from the local run."""
import csv
import json
import math
import os
import subprocess
import sys

import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(ROOT, "scripts"))
import design_map  # noqa: E402
from test_compare import compare_roms_report  # noqa: E402

EWB = os.path.join(ROOT, "target", "release", "ewb")
TAN_ALPHA = math.tan(0.4276056667386107)

# mu from 0.1 to 1.2 tan(alpha): the last point self-locks; K_a = 0 is invalid.
GRID = ["--vary", f"mu=0.1:{1.2 * TAN_ALPHA!r}:lin:3", "--vary", "K_a=0:7.5e8:lin:2",
        "--duration", "0.3", "--frequencies", "100"]


def sweep(args, tmp_path=None):
    cmd = [EWB, "sweep", *args] + (["--out", str(tmp_path)] if tmp_path else [])
    p = subprocess.run(cmd, capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    return p


def test_sweep_writes_the_table_and_marks_invalid_and_self_locking_designs(tmp_path):
    p = sweep(GRID, tmp_path)
    assert "6/6 designs (100 %)" in p.stderr, p.stderr
    table = json.load(open(tmp_path / "sweep.json"))
    assert table["size"] == 6 and [a["name"] for a in table["axes"]] == ["mu", "K_a"]
    rows = table["rows"]
    assert [r["index"] for r in rows] == list(range(6))
    status = {(round(r["mu"], 12), r["K_a"]): r["status"] for r in rows}
    for (mu, k_a), s in status.items():
        if k_a == 0:
            assert s == "invalid"
        elif mu >= TAN_ALPHA:
            assert s == "self-locking"
        else:
            assert s == "ok"
    invalid = [r for r in rows if r["status"] == "invalid"]
    assert all("K_a = 0.0 is not allowed" in r["message"] and r["recommended"] is None
               for r in invalid)
    with open(tmp_path / "sweep.csv", newline="") as f:
        lines = list(csv.DictReader(f))
    assert len(lines) == 6
    for line, row in zip(lines, rows):
        assert line["status"] == row["status"] and float(line["mu"]) == row["mu"]
        if row["status"] != "invalid":
            assert line["recommended"] == row["recommended"]
            assert float(line["EwbRom6_rmse_pct"]) == row["rmse_pct"]["EwbRom6"]
        else:
            assert line["EwbRom6_rmse_pct"] == "" and "K_a = 0.0" in line["message"]
    # Each compared row is `ewb compare` of its design.
    for row in rows:
        if row["status"] == "invalid":
            continue
        one = json.loads(subprocess.run(
            [EWB, "compare", "--json", "--set", f"mu={row['mu']!r}", "--set", f"K_a={row['K_a']!r}",
             "--duration", "0.3", "--frequencies", "100"],
            capture_output=True, text=True).stdout)
        assert one["recommended"] == row["recommended"]
        assert {m["id"]: m["rmse_pct"] for m in one["models"]} == row["rmse_pct"]


def test_a_swept_design_equals_compare_roms_on_the_fmus(tmp_path):
    """The grid's point L_m = 2e-4 H against the FMUs stepped by fmpy: 1e-9 relative."""
    table = json.loads(sweep(["--vary", "L_m=2e-4:2e-2:log:3"]).stdout)
    row = table["rows"][0]
    assert row["L_m"] == 2e-4 and row["recommended"] == "EwbRom6"
    report = compare_roms_report(["--out", str(tmp_path), "--no-plots", "--set", "L_m=2e-4"])
    for m in report["models"]:
        if m["rmse_resolved"]:
            assert abs(row["rmse_pct"][m["id"]] - m["rmse_pct"]) <= 1e-9 * m["rmse_pct"]
        dev = row["bode_max_dev_dB"][m["id"]]
        assert abs(dev - m["bode_max_dev_dB"]) <= 1e-9 * dev + 1e-11


@pytest.fixture(scope="module")
def cluster():
    from dask.distributed import LocalCluster
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                      dashboard_address=None) as c:
        yield c


def test_dask_run_equals_the_local_run(tmp_path, cluster):
    local, remote = tmp_path / "local", tmp_path / "dask"
    local_table = design_map.main([*GRID, "--out", str(local)])
    dask_table = design_map.main([*GRID, "--out", str(remote), "--dask",
                                  cluster.scheduler_address, "--chunks", "4", "--no-plots"])
    assert dask_table == local_table
    assert (local / "sweep.json").read_bytes() == (remote / "sweep.json").read_bytes()
    # And both are the table of one `ewb sweep` on this machine.
    assert json.loads(sweep(GRID).stdout) == local_table
    for name in ("recommended.png", "rmse.png"):
        assert (local / name).stat().st_size > 10_000, name
    assert not (remote / "rmse.png").exists()


def test_the_map_shows_every_category_and_marks_the_paper_design(tmp_path):
    table = json.loads(sweep(GRID).stdout)
    paper = design_map.paper_design(EWB)
    assert paper["mu"] == 0.35 and paper["K_a"] == 7.5e8
    files, categories = design_map.plot(table, str(tmp_path), paper)
    assert files == ["recommended.png", "rmse.png", "least_order.png"]
    assert "invalid" in categories and "self-locking" in categories
    assert {r["recommended"] for r in table["rows"] if r["recommended"]} <= set(categories)


def test_one_parameter_and_redrawing_a_table(tmp_path):
    design_map.main(["--vary", "L_m=1e-4:5e-2:log:6", "--duration", "0.3", "--out",
                     str(tmp_path)])
    assert (tmp_path / "recommended.png").stat().st_size > 10_000
    (tmp_path / "recommended.png").unlink()
    design_map.main(["--table", str(tmp_path / "sweep.json"), "--out", str(tmp_path)])
    assert (tmp_path / "recommended.png").exists()


def test_design_map_reports_bad_options(tmp_path):
    p = subprocess.run([sys.executable, os.path.join(ROOT, "scripts", "design_map.py"),
                        "--vary", "Q=1:2:lin:2", "--out", str(tmp_path)],
                       capture_output=True, text=True)
    assert p.returncode == 2 and '--vary "Q": it is not a numeric parameter' in p.stderr, p.stderr
