#!/usr/bin/env python3
"""Interleaved A/B timing of two builds of slung on a noisy machine.

Runs the same command with binary A and binary B alternately for R rounds (A B, B A, A B, ...:
the order flips each round so neither always runs first), reads the named fields of each run's
JSON output (or a Google Benchmark executable's --benchmark_format=json document, fields
NAME:key) and prints, per field, each round's value and the median over the rounds for A and
B, with B/A. The JSON is the command's last stdout line (`slung bench qp`), or the file given
with --json-file (`slung sim --out DIR`: DIR/metrics.json). Fields are dotted paths, e.g.
receding.median_us.

  scripts/bench_ab.py OLD/bin/slung NEW/bin/slung --rounds 7 \\
      --field median_us --field receding.median_us -- bench qp --runs 200 --receding 300
  scripts/bench_ab.py OLD/bin/slung NEW/bin/slung --rounds 5 --json-file /tmp/ab/metrics.json \\
      --field mpc_solve_us_median --field real_time_factor -- \\
      sim scenarios/mpc_figure8.yaml --out /tmp/ab --no-plots

Standard library only. Exit status 1 if a run fails.
"""
import argparse
import json
import os
import statistics
import subprocess
import sys


def field(data, path):
    # Google Benchmark's JSON: "NAME:key" reads key of the benchmark named NAME (its names
    # hold dots and slashes), e.g. BM_RecedingStep/100/1:cpu_time.
    if ":" in path and isinstance(data.get("benchmarks"), list):
        name, key = path.rsplit(":", 1)
        for b in data["benchmarks"]:
            if b.get("name") == name:
                return float(b[key])
        raise KeyError(name)
    for key in path.split("."):
        data = data[key]
    return float(data)


def run(binary, command, json_file):
    out = subprocess.run([binary] + command, stdout=subprocess.PIPE, stderr=subprocess.DEVNULL,
                         text=True, check=False)
    if out.returncode != 0:
        sys.exit(f"bench_ab: {binary} {' '.join(command)} exited with {out.returncode}")
    if json_file:
        with open(json_file, encoding="utf-8") as f:
            return json.load(f)
    if out.stdout.lstrip().startswith("{") and '"benchmarks"' in out.stdout:
        return json.loads(out.stdout)  # --benchmark_format=json: one document
    lines = [line for line in out.stdout.splitlines() if line.strip()]
    return json.loads(lines[-1])


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("a", help="binary A (the base)")
    ap.add_argument("b", help="binary B (the change)")
    ap.add_argument("--rounds", type=int, default=7)
    ap.add_argument("--field", action="append", required=True, help="dotted JSON path")
    ap.add_argument("--json-file", help="read each run's JSON from this file, not stdout")
    argv = sys.argv[1:]
    if "--" not in argv:
        ap.error("the command's arguments go after --")
    cut = argv.index("--")
    args = ap.parse_args(argv[:cut])
    command = argv[cut + 1:]
    values = {name: {f: [] for f in args.field} for name in ("A", "B")}
    binaries = {"A": args.a, "B": args.b}
    load_before = os.getloadavg()
    for r in range(args.rounds):
        for name in (("A", "B") if r % 2 == 0 else ("B", "A")):
            data = run(binaries[name], command, args.json_file)
            for f in args.field:
                values[name][f].append(field(data, f))
    load_after = os.getloadavg()
    print(f"{args.rounds} interleaved rounds of: {' '.join(command)}")
    print(f"load average (1/5/15 min) before {load_before[0]:.2f}/{load_before[1]:.2f}/"
          f"{load_before[2]:.2f}, after {load_after[0]:.2f}/{load_after[1]:.2f}/{load_after[2]:.2f}")
    print(f"A = {args.a}\nB = {args.b}")
    for f in args.field:
        a, b = values["A"][f], values["B"][f]
        ma, mb = statistics.median(a), statistics.median(b)
        ratio = mb / ma if ma else float("nan")
        print(f"{f}: A median {ma:.6g}  B median {mb:.6g}  B/A {ratio:.3f}")
        print(f"  A rounds: {' '.join(f'{v:.6g}' for v in a)}")
        print(f"  B rounds: {' '.join(f'{v:.6g}' for v in b)}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
