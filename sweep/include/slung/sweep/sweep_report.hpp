#pragma once
// What a sweep leaves behind: DIR/runs.csv (one row per run: varied values, metrics, pass/fail
// per criterion), DIR/timing.csv (wall-clock figures, kept apart so that runs.csv depends on the
// sweep file and seed only), DIR/summary.json (pass rate per criterion and controller, the worst
// runs with their parameters), DIR/scenarios/*.yaml (the scenario file of every failing or
// listed run: `slung sim` on it re-runs it), and the plots (scripts/plot_sweep.py).
#include "slung/sweep/sweep_runner.hpp"

#include <array>
#include <iosfwd>
#include <string>
#include <vector>

namespace slung::sweep {

struct CriterionTally {
  std::size_t applies = 0, passed = 0, failed = 0;
  std::vector<int> worst;  ///< run ids, worst first (failing, then by value)
};

struct ControllerTally {
  std::string name;
  std::size_t runs = 0, finished = 0;
  std::size_t all_passed = 0;  ///< finished runs with no failed criterion
  std::array<CriterionTally, kCriterionCount> criteria;
};

struct SweepSummary {
  std::size_t runs = 0, finished = 0;
  bool interrupted = false;
  double elapsed = 0.0;  ///< [s]
  int jobs = 0;
  std::vector<ControllerTally> controllers;
  std::vector<int> written;  ///< run ids whose scenario file is written (failing or listed)
};

/// Tallies the records; `worst_count` runs are listed per criterion and controller.
SweepSummary summarize(const SweepPlan& plan, const std::vector<RunRecord>& records, std::size_t worst_count = 5);

/// DIR/scenarios/<case name>_<controller>.yaml, relative to DIR.
std::string scenarioPath(const SweepPlan& plan, const PlannedRun& run);

/// Writes runs.csv, timing.csv, summary.json and the scenario files into `dir` (created).
/// `command` is how the sweep was started (for summary.json). Throws std::runtime_error.
void writeSweepFiles(const std::string& dir, const SweepPlan& plan, const std::vector<RunRecord>& records,
                     const SweepSummary& summary, const std::string& command);

/// The pass-rate table and the worst runs, for people.
void printSummary(std::ostream& out, const SweepPlan& plan, const std::vector<RunRecord>& records,
                  const SweepSummary& summary, const std::string& dir);

/// Runs scripts/plot_sweep.py on `dir` under /usr/bin/python3; "" on success, else why not.
std::string makeSweepPlots(const std::string& dir, const std::string& executable);

}  // namespace slung::sweep
