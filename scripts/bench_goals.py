#!/usr/bin/env python3
"""The performance figures of the QP solver and the closed loop, medians over interleaved rounds.

Prints, for one build (or two, interleaved: --base OLD_BUILD), the median over R rounds of
  - coupled path (slung bench qp --no-decompose), N = 100: cold solve and receding warm step,
  - split path (slung bench qp), N = 100: cold solve and receding warm step,
  - N = 250 cold (slung bench qp --horizon 250),
  (each also as the thread's CPU time, which the preemption of a loaded machine does not inflate:
  a solve longer than a time slice is cut into pieces on a busy machine and its wall time grows),
  - the MPC's solve in the closed loop (median per tick) and the real-time factor of
    slung sim scenarios/mpc_figure8.yaml.
Every run reads the problem file and the scenario (and its vehicle file) of this source tree, so
two builds are compared on the same inputs; --base-source gives the base build its own tree
(its own defaults, e.g. to measure a change of a shipped setting). Each round runs every case once per build, the builds' order
flipping each round. The machine's load average is printed before and after.

  scripts/bench_goals.py                          # build/bin, 7 rounds
  scripts/bench_goals.py --build build --base /tmp/old-build --rounds 7

Standard library only.
"""
import argparse
import json
import os
import shutil
import statistics
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def cases(root):
    """(label, arguments after `slung`, [(figure, JSON path, scale to ms or x)]) on root's files."""
    PROBLEM = os.path.join(root, "data", "qp", "uav_payload_N100.json")
    SCENARIO = os.path.join(root, "scenarios", "mpc_figure8.yaml")
    return [
        ("coupled N=100", ["bench", "qp", PROBLEM, "--no-decompose", "--runs", "100", "--receding", "300"],
         [("coupled path, N = 100 cold [ms]", "median_us", 1e-3),
          ("coupled path, N = 100 cold, thread CPU [ms]", "cpu_median_us", 1e-3),
          ("coupled path, receding warm step [ms]", "receding.median_us", 1e-3),
          ("coupled path, receding warm step, thread CPU [ms]", "receding.cpu_median_us", 1e-3)]),
        ("split N=100", ["bench", "qp", PROBLEM, "--runs", "200", "--receding", "300"],
         [("split path, N = 100 cold [ms]", "median_us", 1e-3),
          ("split path, N = 100 cold, thread CPU [ms]", "cpu_median_us", 1e-3),
          ("split path, receding warm step [ms]", "receding.median_us", 1e-3),
          ("split path, receding warm step, thread CPU [ms]", "receding.cpu_median_us", 1e-3)]),
        ("split N=250", ["bench", "qp", PROBLEM, "--horizon", "250", "--runs", "50"],
         [("N = 250 cold [ms]", "median_us", 1e-3),
          ("N = 250 cold, thread CPU [ms]", "cpu_median_us", 1e-3)]),
        ("figure-8", ["sim", SCENARIO, "--no-plots", "--out", None],
         [("MPC solve in the closed loop, figure-8, median [ms]", "mpc_solve_us_median", 1e-3),
          ("slung sim mpc_figure8 real-time factor [x]", "real_time_factor", 1.0)]),
    ]


def field(data, path):
    for key in path.split("."):
        data = data.get(key) if isinstance(data, dict) else None
    return float("nan") if data is None else float(data)  # nan: an older build lacks it


def run(slung, args, scratch):
    out_dir = None
    if None in args:
        out_dir = tempfile.mkdtemp(prefix="bench-goals-", dir=scratch)
        args = [out_dir if a is None else a for a in args]
    res = subprocess.run([slung] + args, stdout=subprocess.PIPE, stderr=subprocess.DEVNULL,
                         text=True, check=False)
    if res.returncode != 0:
        sys.exit(f"bench_goals: {slung} {' '.join(args)} exited with {res.returncode}")
    if out_dir:
        with open(os.path.join(out_dir, "metrics.json"), encoding="utf-8") as f:
            return json.load(f)
    return json.loads([line for line in res.stdout.splitlines() if line.strip()][-1])


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--build", default=os.path.join(ROOT, "build"), help="build folder (its bin/slung)")
    ap.add_argument("--base", help="a second build folder, run interleaved with --build")
    ap.add_argument("--base-source", help="source tree whose files the base build reads (default: this one)")
    ap.add_argument("--rounds", type=int, default=7)
    args = ap.parse_args()
    builds = {"new": os.path.join(args.build, "bin", "slung")}
    if args.base:
        builds = {"base": os.path.join(args.base, "bin", "slung"), **builds}
    for b in builds.values():
        if not os.access(b, os.X_OK):
            sys.exit(f"bench_goals: no executable {b}")
    values = {name: {} for name in builds}
    plans = {name: cases(ROOT) for name in builds}
    if args.base and args.base_source:
        plans["base"] = cases(os.path.abspath(args.base_source))
    figures_of = [(c[0], c[2]) for c in cases(ROOT)]
    scratch = tempfile.mkdtemp(prefix="bench-goals-")
    load_before = os.getloadavg()
    try:
        for r in range(args.rounds):
            order = list(builds) if r % 2 == 0 else list(reversed(builds))
            for i in range(len(figures_of)):
                for name in order:
                    _, cmd, figures = plans[name][i]
                    data = run(builds[name], cmd, scratch)
                    for fig, path, scale in figures:
                        values[name].setdefault(fig, []).append(field(data, path) * scale)
    finally:
        shutil.rmtree(scratch, ignore_errors=True)
    load_after = os.getloadavg()
    print(f"{args.rounds} interleaved rounds; load average (1/5/15 min) before "
          f"{load_before[0]:.2f}/{load_before[1]:.2f}/{load_before[2]:.2f}, after "
          f"{load_after[0]:.2f}/{load_after[1]:.2f}/{load_after[2]:.2f}")
    for name, b in builds.items():
        print(f"{name} = {b}")
    names = list(builds)
    header = "| figure | " + " | ".join(f"{n} median" for n in names)
    header += " | new/base |" if args.base else " |"
    print(header)
    print("|---" * (len(names) + 1 + (1 if args.base else 0)) + "|")
    for _, figures in figures_of:
        for fig, _, _ in figures:
            med = [statistics.median(values[n][fig]) for n in names]
            row = f"| {fig} | " + " | ".join(f"{m:.3f}" for m in med)
            row += f" | {med[-1] / med[0]:.3f} |" if args.base else " |"
            row = row.replace("nan", "-")
            print(row)
    return 0


if __name__ == "__main__":
    sys.exit(main())
