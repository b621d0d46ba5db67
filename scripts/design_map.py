#!/usr/bin/env python3
"""Design map: which ROM is accurate enough across a family of designs.

Runs `ewb sweep` over a grid of one or two parameters (on this machine's cores, or split
into chunks on a dask.distributed cluster with --dask) and turns its table into maps: the
recommended model as a categorical map, each ROM's F_c RMSE as a log-scale heat map with the
tolerance drawn, the base design (the paper's unless --design/--set change it) marked.
Invalid and self-locking designs are shown as such. Writes sweep.json (the table),
recommended.png and rmse.png.

    .venv/bin/python scripts/design_map.py --vary L_m=1e-4:5e-2:log:50 \\
        --vary M_w=0.05:3:log:50 --out target/map
    .venv/bin/python scripts/design_map.py ... --dask tcp://scheduler:8786
"""
import argparse
import collections
import json
import math
import os
import subprocess
import sys
import time

from cli_checks import writable_folder

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
EWB = os.path.join(ROOT, "target", "release", "ewb")

# Options passed through to `ewb sweep` (each takes a value).
PASSED = ["--design", "--set", "--input", "--voltage", "--duration", "--step", "--seed",
          "--tolerance-pct", "--bandwidth", "--models", "--frequencies"]


class UsageError(Exception):
    pass


def parse_args(argv):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter,
                                 epilog=__doc__.split("\n\n", 1)[1])
    ap.add_argument("--vary", action="append", default=[], metavar="NAME=LO:HI:log|lin:N",
                    help="a parameter varied over the grid (one or two)")
    for flag in PASSED:
        ap.add_argument(flag, action="append", default=[],
                        help=f"passed to ewb sweep ({flag} of ewb compare)")
    ap.add_argument("--out", default=os.path.join(ROOT, "target", "map"),
                    help="output folder (target/map)")
    ap.add_argument("--dask", metavar="SCHEDULER_ADDRESS",
                    help="compute the grid in chunks on this dask.distributed scheduler")
    ap.add_argument("--chunks", type=int, default=0,
                    help="chunks of the grid with --dask (default: 4 per worker thread)")
    ap.add_argument("--ewb", default=EWB,
                    help="the ewb executable, as the workers see it (target/release/ewb)")
    ap.add_argument("--table", help="draw the maps of an existing sweep.json (no sweep)")
    ap.add_argument("--no-plots", action="store_true", help="write sweep.json only")
    a = ap.parse_args(argv)
    if not a.table and not 1 <= len(a.vary) <= 2:
        ap.error(f"give one or two --vary, not {len(a.vary)}")
    if a.chunks < 0:
        ap.error(f"--chunks = {a.chunks} is not allowed: it must be >= 1 (or 0: automatic)")
    why = writable_folder(a.out)
    if why:
        ap.error(why)
    return a


def sweep_args(args):
    """The arguments of `ewb sweep` for the grid."""
    out = []
    for v in args.vary:
        out += ["--vary", v]
    for flag in PASSED:
        for value in getattr(args, flag[2:].replace("-", "_")):
            out += [flag, value]
    return out


def run_sweep(ewb, arguments, rows=None, threads=None, quiet=False):
    """`ewb sweep` with these arguments (its progress on stderr unless quiet); the table.
    Self-contained (standard library only): dask sends it to the workers by value."""
    import json as json_
    import subprocess as subprocess_
    cmd = [ewb, "sweep", *arguments]
    if rows is not None:
        cmd += ["--rows", f"{rows[0]}:{rows[1]}"]
    if threads is not None:
        cmd += ["--threads", str(threads)]
    p = subprocess_.run(cmd, stdout=subprocess_.PIPE,
                        stderr=subprocess_.PIPE if quiet else None, text=True)
    if p.returncode != 0:
        raise RuntimeError(f"{' '.join(cmd)} failed: {(p.stderr or '').strip()}")
    return json_.loads(p.stdout)


def grid_size(ewb, arguments):
    """The number of grid points (from a sweep of no points, which also checks the options)."""
    try:
        return run_sweep(ewb, arguments, rows=(0, 0), quiet=True)["size"]
    except RuntimeError as e:
        raise UsageError(str(e).split("failed: ", 1)[-1])


def sweep_on_dask(args, arguments):
    """The table, computed in chunks on the dask scheduler args.dask; the chunks' rows
    gathered in grid order."""
    import cloudpickle
    from dask.distributed import Client, as_completed
    size = grid_size(args.ewb, arguments)
    try:
        client = Client(args.dask, timeout="10s")
    except (OSError, TimeoutError, ValueError) as e:
        raise UsageError(f"--dask {args.dask}: no dask scheduler answers there ({e}); start "
                         f"one (dask scheduler) or give its address as tcp://HOST:PORT")
    with client:
        threads = sum(client.nthreads().values())
        if threads == 0:
            raise UsageError(f"the dask scheduler {args.dask} has no workers")
        chunks = min(size, args.chunks or 4 * threads) or 1
        bounds = [(size * k // chunks, size * (k + 1) // chunks) for k in range(chunks)]
        # Sent by value, so the workers need only ewb (at args.ewb), not this script.
        cloudpickle.register_pickle_by_value(sys.modules[__name__])
        try:
            futures = [client.submit(run_sweep, args.ewb, arguments, rows=b, threads=1,
                                     quiet=True, pure=False) for b in bounds]
            print(f"design_map: {size} designs in {chunks} chunks on {threads} dask worker "
                  f"threads at {args.dask}", file=sys.stderr)
            start, done, tables = time.perf_counter(), 0, []
            for future in as_completed(futures):
                tables.append(future.result())
                done += len(tables[-1]["rows"])
                print(f"design_map: {done}/{size} designs ({100 * done / size:.0f} %), "
                      f"{time.perf_counter() - start:.1f} s", file=sys.stderr)
        finally:
            cloudpickle.unregister_pickle_by_value(sys.modules[__name__])
    table = dict(tables[0])
    table["rows"] = sorted((r for t in tables for r in t["rows"]), key=lambda r: r["index"])
    if [r["index"] for r in table["rows"]] != list(range(size)):
        raise RuntimeError("the chunks do not cover the grid once each")
    return table


def paper_design(ewb):
    """The default (paper) design, as `ewb sweep` reports a base design."""
    return run_sweep(ewb, ["--vary", "mu=0.35:0.35:lin:1"], rows=(0, 0), quiet=True)["base_design"]


def cell_edges(values, scale):
    """Edges of the cells around grid values (geometric midpoints on a log axis)."""
    import numpy as np
    v = np.asarray(values, dtype=float)
    if len(v) == 1:
        return np.array([v[0] / 1.1, v[0] * 1.1]) if scale == "log" else np.array([v[0] - 0.5, v[0] + 0.5])
    if scale == "log":
        lv = np.log10(v)
        mid = (lv[1:] + lv[:-1]) / 2
        return 10 ** np.concatenate([[2 * lv[0] - mid[0]], mid, [2 * lv[-1] - mid[-1]]])
    mid = (v[1:] + v[:-1]) / 2
    return np.concatenate([[2 * v[0] - mid[0]], mid, [2 * v[-1] - mid[-1]]])


# Colours of the models in the categorical map, and of the designs not compared.
COLOURS = {"EwbBenchmark": "black", "EwbRom1": "tab:red", "EwbRom2": "tab:blue",
           "EwbRom3": "tab:green", "EwbRom4": "tab:orange", "EwbRom5": "tab:purple",
           "EwbRom6": "tab:olive", "invalid": "lightgray", "failed": "dimgray"}


def category(row):
    """What a grid cell shows: the recommended model, or invalid/failed."""
    return row["recommended"] if row["status"] in ("ok", "self-locking") else row["status"]


def plot(table, out, paper):
    """The maps of a sweep table; returns the names of the files and the categories shown."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np
    from matplotlib.colors import ListedColormap, LogNorm
    from matplotlib.patches import Patch

    axes, rows, models = table["axes"], table["rows"], table["models"]
    tol = table["experiment"]["tolerance_pct"]
    base = table["base_design"]
    names = [a["name"] for a in axes]
    is_paper = all(base[k] == paper[k] for k in paper)
    marker_label = "paper design" if is_paper else "base design"
    shape = [a["points"] for a in axes]
    cats = [category(r) for r in rows]
    present = [c for c in COLOURS if c in cats]
    files = []

    def mark(ax, two_d):
        x = base[names[0]]
        if two_d:
            ax.plot(x, base[names[1]], marker="*", ms=16, color="white", mec="black",
                    ls="none", label=marker_label)
        else:
            ax.axvline(x, color="black", lw=1, ls="--", label=marker_label)

    def setup(ax, two_d):
        ax.set_xscale(axes[0]["scale"] if axes[0]["scale"] == "log" else "linear")
        ax.set_xlabel(names[0])
        if two_d:
            ax.set_yscale(axes[1]["scale"] if axes[1]["scale"] == "log" else "linear")
            ax.set_ylabel(names[1])

    locked = np.array([r["status"] == "self-locking" for r in rows])
    title = (f"{table['experiment']['input']} input, RMSE <= {tol:g} % and Bode within 1 dB up "
             f"to {table['experiment']['bandwidth_rad_s']:g} rad/s")
    if len(axes) == 2:
        xe, ye = cell_edges(axes[0]["values"], axes[0]["scale"]), cell_edges(axes[1]["values"], axes[1]["scale"])
        code = np.array([present.index(c) for c in cats]).reshape(shape)
        fig, ax = plt.subplots(figsize=(8, 6.5))
        ax.pcolormesh(xe, ye, code.T, cmap=ListedColormap([COLOURS[c] for c in present]),
                      vmin=-0.5, vmax=len(present) - 0.5, shading="flat")
        if locked.any():
            ax.pcolor(xe, ye, np.ma.masked_where(~locked.reshape(shape).T, np.ones(shape).T),
                      hatch="//", alpha=0, shading="flat")
        setup(ax, True)
        mark(ax, True)
        handles = [Patch(color=COLOURS[c], label=c) for c in present]
        if locked.any():
            handles.append(Patch(facecolor="none", hatch="//", label="self-locking"))
        handles += ax.get_legend_handles_labels()[0]
        ax.legend(handles=handles, fontsize=8, loc="upper left", bbox_to_anchor=(1.01, 1))
        ax.set_title(f"Recommended model\n{title}", fontsize=10)
        fig.tight_layout()
        fig.savefig(os.path.join(out, "recommended.png"), dpi=120)
        plt.close(fig)
        files.append("recommended.png")

        roms = models[1:]
        values = {m: np.array([r["rmse_pct"][m] if r.get("rmse_pct") else np.nan for r in rows])
                  for m in roms}
        positive = np.concatenate([v[v > 0] for v in values.values()])
        if len(positive) == 0:
            positive = np.array([1e-12, 1.0])
        norm = LogNorm(vmin=max(positive.min(), 1e-12), vmax=max(positive.max(), tol))
        cols = min(3, len(roms))
        rows_n = math.ceil(len(roms) / cols)
        fig, grid = plt.subplots(rows_n, cols, figsize=(4.6 * cols, 3.9 * rows_n),
                                 squeeze=False, constrained_layout=True)
        for k, m in enumerate(roms):
            ax = grid[k // cols][k % cols]
            v = np.maximum(values[m], norm.vmin).reshape(shape).T
            mesh = ax.pcolormesh(xe, ye, np.ma.masked_invalid(v), norm=norm, cmap="viridis",
                                 shading="flat")
            xs, ys = np.meshgrid(axes[0]["values"], axes[1]["values"])
            if np.nanmin(v) < tol < np.nanmax(v):
                ax.contour(xs, ys, v, levels=[tol], colors="white", linewidths=1.5)
            setup(ax, True)
            mark(ax, True)
            ax.set_title(f"{m}: F_c RMSE [% of peak]", fontsize=9)
        for k in range(len(roms), rows_n * cols):
            grid[k // cols][k % cols].axis("off")
        fig.colorbar(mesh, ax=grid, label=f"RMSE [%]; white line: {tol:g} %")
        fig.savefig(os.path.join(out, "rmse.png"), dpi=110)
        plt.close(fig)
        files.append("rmse.png")
    else:
        x = np.array(axes[0]["values"])
        fig, (top, ax) = plt.subplots(2, 1, figsize=(8, 6), sharex=True,
                                      gridspec_kw={"height_ratios": [1, 4]})
        xe = cell_edges(x, axes[0]["scale"])
        code = np.array([present.index(c) for c in cats])[None, :]
        top.pcolormesh(xe, [0, 1], code, cmap=ListedColormap([COLOURS[c] for c in present]),
                       vmin=-0.5, vmax=len(present) - 0.5, shading="flat")
        top.set_yticks([])
        top.set_title(f"Recommended model (top) and RMSE of each ROM\n{title}", fontsize=10)
        top.legend(handles=[Patch(color=COLOURS[c], label=c) for c in present], fontsize=7,
                   ncol=4, loc="upper left", bbox_to_anchor=(0, -0.05))
        for m in models[1:]:
            y = np.array([r["rmse_pct"][m] if r.get("rmse_pct") else np.nan for r in rows])
            ax.plot(x, np.maximum(y, 1e-14), label=m, color=COLOURS[m])
        ax.axhline(tol, color="gray", ls=":", label=f"tolerance {tol:g} %")
        ax.set_yscale("log")
        ax.set_ylabel("F_c RMSE [% of peak]")
        setup(ax, False)
        mark(ax, False)
        ax.legend(fontsize=7)
        ax.grid(True, which="both", alpha=0.3)
        fig.tight_layout()
        fig.savefig(os.path.join(out, "recommended.png"), dpi=120)
        plt.close(fig)
        files.append("recommended.png")
    files.append(plot_least_order(table, out, title))
    return files, present + (["self-locking"] if locked.any() else [])


def plot_least_order(table, out, title):
    """least_order.png: per design, the least order of a balanced model of F_c (BT or SPA)
    whose a-priori bound certifies the tolerance (ewb sweep's least_balanced_order), beside
    the order of the recommended physical ROM."""
    import matplotlib.pyplot as plt
    import numpy as np
    from ewb_catalog import ORDER
    axes, rows = table["axes"], table["rows"]
    least = np.array([r.get("least_balanced_order") or np.nan for r in rows], dtype=float)
    physical = np.array([ORDER[r["recommended"]] if r.get("recommended") else np.nan
                         for r in rows], dtype=float)
    if len(axes) == 2:
        shape = [a["points"] for a in axes]
        xe = cell_edges(axes[0]["values"], axes[0]["scale"])
        ye = cell_edges(axes[1]["values"], axes[1]["scale"])
        fig, grid = plt.subplots(1, 2, figsize=(11, 4.8), constrained_layout=True)
        for ax, values, what in ((grid[0], least, "least certified balanced order"),
                                 (grid[1], physical, "order of the recommended ROM")):
            mesh = ax.pcolormesh(xe, ye, np.ma.masked_invalid(values.reshape(shape).T),
                                 cmap="viridis", vmin=0.5, vmax=5.5, shading="flat")
            ax.set(xscale=axes[0]["scale"] if axes[0]["scale"] == "log" else "linear",
                   yscale=axes[1]["scale"] if axes[1]["scale"] == "log" else "linear",
                   xlabel=axes[0]["name"], ylabel=axes[1]["name"], title=what)
        fig.colorbar(mesh, ax=grid, ticks=[1, 2, 3, 4, 5], label="order (blank: none of 1 to 4)")
        fig.suptitle(title, fontsize=9)
    else:
        x = np.array(axes[0]["values"])
        fig, ax = plt.subplots(figsize=(8, 4.5))
        ax.step(x, least, where="mid", label="least certified balanced order (BT/SPA)")
        ax.step(x, physical, where="mid", ls="--", label="order of the recommended ROM")
        ax.set(xscale=axes[0]["scale"] if axes[0]["scale"] == "log" else "linear",
               xlabel=axes[0]["name"], ylabel="order", yticks=[1, 2, 3, 4, 5], title=title)
        ax.legend(fontsize=8)
        ax.grid(True, alpha=0.3)
        fig.tight_layout()
    fig.savefig(os.path.join(out, "least_order.png"), dpi=110)
    plt.close(fig)
    return "least_order.png"


def main(argv=None):
    args = parse_args(argv if argv is not None else sys.argv[1:])
    if not args.table and not os.path.exists(args.ewb) and not args.dask:
        raise UsageError(f"{args.ewb} is missing: build it with ./build_fmu.sh")
    if args.table:
        try:
            with open(args.table) as f:
                table = json.load(f)
        except OSError as e:
            raise UsageError(f"--table {args.table}: cannot read it ({e.strerror})")
        except (json.JSONDecodeError, UnicodeDecodeError) as e:
            raise UsageError(f"--table {args.table} is not a sweep.json of ewb sweep: {e}")
        if not isinstance(table, dict) or not isinstance(table.get("rows"), list):
            raise UsageError(f"--table {args.table} is JSON but not a sweep.json of ewb sweep "
                             f"(it has no \"rows\")")
    else:
        arguments = sweep_args(args)
        start = time.perf_counter()
        if args.dask:
            table = sweep_on_dask(args, arguments)
        else:
            grid_size(args.ewb, arguments)
            table = run_sweep(args.ewb, arguments)
        print(f"design_map: {len(table['rows'])} designs in {time.perf_counter() - start:.1f} s",
              file=sys.stderr)
        with open(os.path.join(args.out, "sweep.json"), "w") as f:
            json.dump(table, f, indent=2)
    counts = collections.Counter(category(r) for r in table["rows"])
    print("design_map: " + ", ".join(f"{k} {v}" for k, v in counts.items()))
    files = [] if args.table else ["sweep.json"]
    if not args.no_plots:
        files += plot(table, args.out, paper_design(args.ewb))[0]
    print(f"design_map: wrote {', '.join(files)} in {args.out}")
    return table


if __name__ == "__main__":
    try:
        main()
    except UsageError as e:
        print(f"design_map: {e}", file=sys.stderr)
        sys.exit(2)
