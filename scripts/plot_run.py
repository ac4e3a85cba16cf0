#!/usr/bin/python3
"""Plots of a `slung sim` run: reads DIR/log.csv, writes DIR/positions.png (UAV and payload vs
target and tracked reference), payload_angles.png (true and estimated cable angles, swing),
commands.png (attitude set-points vs flown attitude, thrust) and path.png (top-down path).
Usage: plot_run.py DIR [--title TITLE]   (matplotlib, numpy: Debian's python3-matplotlib)."""
import argparse
import os
import sys

import matplotlib

matplotlib.use("Agg")  # headless
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def load(path):
    with open(path) as f:
        header = f.readline().strip().split(",")
    skip = [i for i, h in enumerate(header) if h == "status_name"]
    cols = [i for i in range(len(header)) if i not in skip]
    data = np.genfromtxt(path, delimiter=",", skip_header=1, usecols=cols)
    data = np.atleast_2d(data)
    return {header[c]: data[:, j] for j, c in enumerate(cols)}


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("dir")
    ap.add_argument("--title", default="")
    a = ap.parse_args()
    d = load(os.path.join(a.dir, "log.csv"))
    t = d["t"]
    title = a.title or os.path.basename(os.path.normpath(a.dir))

    fig, ax = plt.subplots(3, 1, sharex=True, figsize=(9, 7))
    for i, k in enumerate("xyz"):
        ax[i].plot(t, d["target_" + k], "k--", lw=1, label="target")
        ax[i].plot(t, d["ref_" + k], color="0.6", lw=1, label="controller reference")
        ax[i].plot(t, d[k], "C0", label="UAV")
        ax[i].plot(t, d["payload_" + k], "C1", lw=1, label="payload")
        ax[i].set_ylabel(k + " [m]")
        ax[i].grid(alpha=0.3)
    ax[0].legend(loc="best", fontsize=8)
    ax[-1].set_xlabel("t [s]")
    fig.suptitle(title + ": positions")
    fig.tight_layout()
    fig.savefig(os.path.join(a.dir, "positions.png"), dpi=110)
    plt.close(fig)

    fig, ax = plt.subplots(3, 1, sharex=True, figsize=(9, 7))
    for i, (k, name) in enumerate([("phi_l", "φ_l"), ("theta_l", "θ_l")]):
        ax[i].plot(t, d[k], "C0", label="true")
        est = d["est_" + k]
        if np.isfinite(est).any():
            ax[i].plot(t, est, "C3", lw=1, label="estimate")
        ax[i].set_ylabel(name + " [rad]")
        ax[i].grid(alpha=0.3)
        ax[i].legend(loc="best", fontsize=8)
    ax[2].plot(t, np.hypot(d["phi_l"], d["theta_l"]), "C2")
    ax[2].set_ylabel("swing [rad]")
    ax[2].grid(alpha=0.3)
    ax[-1].set_xlabel("t [s]")
    fig.suptitle(title + ": payload angles")
    fig.tight_layout()
    fig.savefig(os.path.join(a.dir, "payload_angles.png"), dpi=110)
    plt.close(fig)

    fig, ax = plt.subplots(3, 1, sharex=True, figsize=(9, 7))
    ax[0].plot(t, d["cmd_pitch"], "C0", label="θ_d")
    ax[0].plot(t, d["pitch"], "C0", lw=0.8, alpha=0.6, label="θ flown")
    ax[1].plot(t, d["cmd_roll"], "C1", label="φ_d")
    ax[1].plot(t, d["roll"], "C1", lw=0.8, alpha=0.6, label="φ flown")
    ax[2].plot(t, d["cmd_thrust"], "C2", label="F commanded")
    ax[2].plot(t, d["rotor0"] + d["rotor1"] + d["rotor2"] + d["rotor3"], "C2", lw=0.8, alpha=0.6,
               label="F of the rotors")
    for axis, unit in zip(ax, ["[rad]", "[rad]", "[N]"]):
        axis.set_ylabel(unit)
        axis.grid(alpha=0.3)
        axis.legend(loc="best", fontsize=8)
    ax[-1].set_xlabel("t [s]")
    fig.suptitle(title + ": commands")
    fig.tight_layout()
    fig.savefig(os.path.join(a.dir, "commands.png"), dpi=110)
    plt.close(fig)

    fig, axis = plt.subplots(figsize=(7, 6))
    axis.plot(d["target_x"], d["target_y"], "k--", lw=1, label="target")
    axis.plot(d["x"], d["y"], "C0", label="UAV")
    axis.plot(d["payload_x"], d["payload_y"], "C1", lw=1, label="payload")
    axis.set_xlabel("x [m]")
    axis.set_ylabel("y [m]")
    axis.set_aspect("equal", adjustable="datalim")
    axis.grid(alpha=0.3)
    axis.legend(loc="best", fontsize=8)
    axis.set_title(title + ": path from above")
    fig.tight_layout()
    fig.savefig(os.path.join(a.dir, "path.png"), dpi=110)
    plt.close(fig)
    return 0


if __name__ == "__main__":
    sys.exit(main())
