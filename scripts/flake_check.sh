#!/bin/sh
# Measures flakiness (docs/contributing.md, "Flaky tests"): runs the tests labelled
# `flaky-prone` (threads, the wall clock, sockets, temp files, random seeds) REPEAT times in a
# row beside HOGS CPU hogs (`yes > /dev/null`), then the whole suite SUITE_RUNS times in a row,
# still beside them. Any failure stops it with a non-zero exit status.
#
#   scripts/flake_check.sh [BUILD_DIR]        # default build; e.g. build-asan for the sanitizers
#   REPEAT=200 SUITE_RUNS=3 JOBS=2 HOGS=1 scripts/flake_check.sh   # the defaults
#   ONLY=regex / EXCEPT=regex: of the flaky-prone tests, only those matching / all but those
#   (ctest -R / -E), e.g. to repeat the slow MAVLink end-to-end tests fewer times:
#   EXCEPT=MavlinkEndToEnd SUITE_RUNS=0 scripts/flake_check.sh
#   ONLY=MavlinkEndToEnd REPEAT=20 SUITE_RUNS=3 scripts/flake_check.sh
set -eu

build=${1:-build}
repeat=${REPEAT:-200}
suite_runs=${SUITE_RUNS:-3}
jobs=${JOBS:-2}
hog_count=${HOGS:-1}
only=${ONLY:-}
except=${EXCEPT:-}
set -- -L flaky-prone
[ -n "$only" ] && set -- "$@" -R "$only"
[ -n "$except" ] && set -- "$@" -E "$except"

if [ ! -f "$build/CTestTestfile.cmake" ]; then
  echo "flake_check: $build is not a configured build directory (cmake -S . -B $build first)" >&2
  exit 2
fi

# A busy process beside ctest -j2 is what a loaded CI runner or a parallel build looks like to a
# test: its threads get preempted at any point and every wall-clock interval stretches.
hogs=""
i=0
while [ "$i" -lt "$hog_count" ]; do
  yes > /dev/null &
  hogs="$hogs $!"
  i=$((i + 1))
done
stop_hogs() {
  for pid in $hogs; do kill "$pid" 2>/dev/null || true; done
}
trap stop_hogs EXIT INT TERM

count=$(ctest --test-dir "$build" -N "$@" | sed -n 's/^Total Tests: //p')
if [ "${count:-0}" -eq 0 ]; then
  echo "flake_check: no test in $build carries the label flaky-prone (ONLY='$only' EXCEPT='$except')" >&2
  exit 2
fi

start=$(date +%s)
echo "== $count flaky-prone tests, up to $repeat runs each, beside $hog_count CPU hog(s)"
ctest --test-dir "$build" "$@" --repeat "until-fail:$repeat" -j"$jobs" --output-on-failure
echo "== $count flaky-prone tests passed $repeat runs each ($((count * repeat)) runs, 0 failures)"

run=1
while [ "$run" -le "$suite_runs" ]; do
  echo "== whole suite, run $run of $suite_runs"
  ctest --test-dir "$build" -j"$jobs" --output-on-failure
  run=$((run + 1))
done
echo "== flake check passed: $((count * repeat)) flaky-prone runs and $suite_runs whole-suite runs, 0 failures, $(( $(date +%s) - start )) s"
