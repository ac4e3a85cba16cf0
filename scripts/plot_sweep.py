#!/usr/bin/python3
"""Plots of a `slung sweep` run: reads DIR/runs.csv and DIR/summary.json, writes
DIR/pass_rates.png (pass rate per criterion and controller, with how many runs it applied to)
and, for each plot of the sweep file (`plots: [{x, y}]`; default: the first two numeric varied
keys), DIR/<x>__<y>.png: the settle-time ratio to the baseline and the peak swing of every run
over x and y, one column per controller that is not the baseline (o: pass, x: fail).
Usage: plot_sweep.py DIR   (matplotlib, numpy: Debian's python3-matplotlib)."""
import csv
import json
import math
import os
import re
import sys

import matplotlib

matplotlib.use("Agg")  # headless
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def number(text):
    try:
        return float(text)
    except ValueError:
        return math.nan


def pass_rates(summary, out):
    criteria = list(next(iter(summary["pass_rates"].values())).keys())
    controllers = summary["controllers"]
    fig, ax = plt.subplots(figsize=(9, 0.45 * len(criteria) * len(controllers) + 1.5))
    height = 0.8 / len(controllers)
    for k, name in enumerate(controllers):
        rates = summary["pass_rates"][name]
        y = np.arange(len(criteria)) + k * height
        values = [100.0 * rates[c]["rate"] if rates[c]["rate"] is not None else 0.0 for c in criteria]
        ax.barh(y, values, height=height, label=name)
        for yy, c, v in zip(y, criteria, values):
            r = rates[c]
            text = f"{r['passed']}/{r['applies']}" if r["applies"] else "n/a"
            ax.text(min(v, 100) + 1, yy, text, va="center", fontsize=7)
    ax.set_yticks(np.arange(len(criteria)) + 0.4 - height / 2)
    ax.set_yticklabels(criteria)
    ax.invert_yaxis()
    ax.set_xlim(0, 115)
    ax.set_xlabel("pass rate [%] (passed / runs it applies to)")
    ax.axvline(99, color="k", lw=0.6, ls="--")
    ax.legend(loc="lower right", fontsize=8)
    ax.set_title(f"{summary['name']}: {summary['finished']} of {summary['runs']} runs")
    fig.tight_layout()
    fig.savefig(os.path.join(out, "pass_rates.png"), dpi=110)
    plt.close(fig)


def scatter(rows, summary, x, y, out):
    others = [c for c in summary["controllers"] if c != summary["baseline"]] or summary["controllers"]
    panels = [("settling_value", "settle time / baseline's", "settling"),
              ("peak_swing_value", "peak swing [rad]", "peak_swing")]
    fig, axes = plt.subplots(len(panels), len(others), figsize=(5.5 * len(others), 4.2 * len(panels)),
                             squeeze=False)
    for j, ctrl in enumerate(others):
        mine = [r for r in rows if r["controller"] == ctrl and r["finished"] == "1"]
        for i, (col, label, crit) in enumerate(panels):
            ax = axes[i][j]
            pts = [(number(r[x]), number(r[y]), number(r[col]), r[crit]) for r in mine if r[crit] in ("pass", "fail")]
            pts = [p for p in pts if not (math.isnan(p[0]) or math.isnan(p[1]))]
            if not pts:
                ax.text(0.5, 0.5, "does not apply", ha="center", transform=ax.transAxes)
            for outcome, marker in (("pass", "o"), ("fail", "x")):
                sel = [p for p in pts if p[3] == outcome]
                if not sel:
                    continue
                v = np.array([p[2] for p in sel])
                v = np.where(np.isfinite(v), v, np.nanmax(np.where(np.isfinite(v), v, np.nan), initial=1.0) * 1.2)
                sc = ax.scatter([p[0] for p in sel], [p[1] for p in sel], c=v, marker=marker, cmap="viridis",
                                vmin=0, vmax=max(1e-9, np.nanmax(v)), label=outcome)
            if pts:
                fig.colorbar(sc, ax=ax, label=label)
                ax.legend(fontsize=7)
            ax.set_xlabel(x)
            ax.set_ylabel(y)
            ax.set_title(f"{ctrl}: {crit}")
            ax.grid(True, alpha=0.3)
    fig.tight_layout()
    name = re.sub(r"[^A-Za-z0-9_.-]", "_", f"{x}__{y}")
    fig.savefig(os.path.join(out, name + ".png"), dpi=110)
    plt.close(fig)


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    out = sys.argv[1]
    with open(os.path.join(out, "summary.json")) as f:
        summary = json.load(f)
    with open(os.path.join(out, "runs.csv")) as f:
        rows = list(csv.DictReader(f))
    pass_rates(summary, out)
    plots = [(p["x"], p["y"]) for p in summary["plots"]]
    if not plots and rows:
        fixed = {"run", "case", "group", "sample", "controller", "finished", "error"}
        varied = []
        for key in rows[0].keys():
            if key in fixed:
                continue
            if key == "waypoints_accepted":
                break
            if any(not math.isnan(number(r[key])) for r in rows):
                varied.append(key)
        if len(varied) >= 2:
            plots = [(varied[0], varied[1])]
    for x, y in plots:
        scatter(rows, summary, x, y, out)


if __name__ == "__main__":
    main()
