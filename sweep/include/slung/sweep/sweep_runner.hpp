#pragma once
// Runs a planned sweep on worker threads: each run is sim::runScenarioFile on its own plant and
// controller (nothing shared between threads), judged by the criteria as it finishes; the log
// is dropped once judged. Results are stored by run id, so they do not depend on the order the
// threads finish in.
#include "slung/sim/metrics.hpp"
#include "slung/sweep/criteria.hpp"
#include "slung/sweep/sweep_cases.hpp"

#include <atomic>
#include <cstddef>
#include <functional>
#include <string>
#include <vector>

namespace slung::sweep {

struct RunRecord {
  bool finished = false;  ///< false: not run (the sweep was stopped first)
  std::string error;      ///< what the run threw (a crash); empty when it finished normally
  sim::Metrics metrics;
  int physics_warnings = 0;
  bool waypoints_accepted = true;
  Verdicts verdicts;      ///< Settling is filled in by judgeSettling
  double wall_time = 0.0;  ///< [s] this run took on its thread
};

struct SweepProgress {
  std::size_t done = 0, total = 0;
  std::size_t failing = 0;  ///< finished runs with a failed criterion (settling not yet judged)
  double elapsed = 0.0;     ///< [s]
  double eta = -1.0;        ///< [s] remaining, estimated; < 0 until a run has finished
  bool stopping = false;    ///< interrupted: finishing the runs in progress
};

/// Remaining time [s] of a sweep from what has run: each unfinished run costs its simulated
/// duration times its controller's wall time per simulated second so far (the mean over all
/// controllers for one that has not finished a run yet), at the throughput so far. < 0 when
/// nothing has finished.
double estimateRemaining(const std::vector<double>& durations, const std::vector<std::size_t>& controller_of,
                         const std::vector<bool>& finished, const std::vector<double>& wall, double elapsed);

struct SweepRunOptions {
  int jobs = 0;  ///< worker threads; 0: every core (std::thread::hardware_concurrency)
  /// Called on the calling thread about every progress_interval seconds and once at the end.
  std::function<void(const SweepProgress&)> on_progress;
  double progress_interval = 0.2;  ///< [s]
  /// Read on the calling thread: ≥ 1 finishes the runs in progress and starts no more; ≥ 2
  /// returns at once with the finished runs (the ones in progress are abandoned).
  const std::atomic<int>* interrupts = nullptr;
};

/// Runs plan.runs; one record per run (by run id). Never throws for a run: a run that throws is
/// recorded as a crash.
std::vector<RunRecord> runSweep(const SweepPlan& plan, const SweepRunOptions& options);

/// Fills in every record's Settling verdict against its case's baseline run.
void judgeSettling(const SweepPlan& plan, std::vector<RunRecord>& records);

/// "3m07s", "42s", "1h02m".
std::string formatDuration(double seconds);
/// One line of the progress bar, e.g. "[#####-----] 120/800 runs 15 %  2m10s, ETA 12m03s, 14 failing".
std::string progressLine(const SweepProgress& p, int bar_width = 30);

}  // namespace slung::sweep
