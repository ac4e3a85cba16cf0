#!/usr/bin/python3
"""Plot of a `slung compare` run: UAV and payload x, distance to the target and swing over
time, slung's MPC (DIR/mpc/log.csv) against the SE(3) baseline (DIR/se3/log.csv).
Usage: plot_compare.py DIR TITLE   (writes DIR/compare.png; Debian's python3-matplotlib)."""
import csv
import sys

import matplotlib

matplotlib.use("Agg")  # headless
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

COLUMNS = ["t", "x", "y", "z", "payload_x", "phi_l", "theta_l", "target_x", "target_y", "target_z"]


def load(path):
    with open(path) as f:
        rows = list(csv.DictReader(f))
    return {k: np.array([float(r[k]) for r in rows]) for k in COLUMNS}


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    out, title = sys.argv[1:3]
    runs = [("mpc", load(out + "/mpc/log.csv"), "tab:blue"),
            ("se3", load(out + "/se3/log.csv"), "tab:red")]
    fig, ax = plt.subplots(3, 1, figsize=(9, 9), sharex=True)
    for name, d, c in runs:
        ax[0].plot(d["t"], d["x"], color=c, label=name + " UAV x")
        ax[0].plot(d["t"], d["payload_x"], color=c, ls="--", label=name + " payload x")
        err = np.hypot(d["x"] - d["target_x"], np.hypot(d["y"] - d["target_y"], d["z"] - d["target_z"]))
        ax[1].plot(d["t"], err, color=c, label=name)
        ax[2].plot(d["t"], np.degrees(np.hypot(d["phi_l"], d["theta_l"])), color=c, label=name)
    ax[0].plot(runs[0][1]["t"], runs[0][1]["target_x"], color="k", lw=0.8, label="target x")
    ax[0].set_ylabel("x [m]")
    ax[1].set_ylabel("|p - target| [m]")
    ax[2].set_ylabel("swing [deg]")
    ax[2].set_xlabel("t [s]")
    for a in ax:
        a.grid(True)
        a.legend(fontsize=8)
    fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(out + "/compare.png", dpi=110)


if __name__ == "__main__":
    main()
