#!/usr/bin/python3
"""Plot of a `slung plan` trajectory: position against target, velocity, cable and UAV angles,
thrust, over time.
Usage: plot_plan.py PLAN.csv OUT.png TITLE   (matplotlib, numpy: Debian's python3-matplotlib)."""
import sys

import matplotlib

matplotlib.use("Agg")  # headless
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def main():
    if len(sys.argv) != 4:
        sys.exit(__doc__)
    csv, png, title = sys.argv[1:4]
    d = np.genfromtxt(csv, delimiter=",", names=True)
    fig, ax = plt.subplots(4, 1, figsize=(8, 10), sharex=True)
    for c in ("x", "y", "z"):
        line, = ax[0].plot(d["t"], d[c], label=c)
        ax[0].plot(d["t"], d["target_" + c], "--", color=line.get_color(), lw=0.8)
    ax[0].set_ylabel("position [m]\n(dashed: target)")
    ax[0].legend(loc="best")
    for c in ("vx", "vy", "vz"):
        ax[1].plot(d["t"], d[c], label=c)
    ax[1].set_ylabel("velocity [m/s]")
    ax[1].legend(loc="best")
    ax[2].plot(d["t"], d["theta_l"], label="theta_l (load)")
    ax[2].plot(d["t"], d["phi_l"], label="phi_l (load)")
    ax[2].plot(d["t"], d["theta"], "--", label="theta (UAV)")
    ax[2].plot(d["t"], d["phi"], "--", label="phi (UAV)")
    ax[2].plot(d["t"], d["theta_d"], ":", label="theta_d")
    ax[2].set_ylabel("angle [rad]")
    ax[2].legend(loc="best", fontsize=8)
    ax[3].plot(d["t"], d["F"])
    ax[3].set_ylabel("thrust F [N]")
    ax[3].set_xlabel("t [s]")
    for a in ax:
        a.grid(True, alpha=0.3)
    fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(png, dpi=100)


if __name__ == "__main__":
    main()
