#pragma once
// Writing a run's results to a folder: log.csv, metrics.json and the PNG plots
// (scripts/plot_run.py under /usr/bin/python3 with matplotlib).
#include "slung/sim/runner.hpp"

#include <string>

namespace slung::sim {

/// Creates `dir` and writes dir/log.csv and dir/metrics.json. Throws std::runtime_error.
void writeRunFiles(const std::string& dir, const Result& result);

/// scripts/plot_run.py under the source tree or next to the executable; "" if not found.
std::string findPlotScript(const std::string& executable);

/// Runs the plot script on dir/log.csv, writing positions.png, payload_angles.png,
/// commands.png and path.png into `dir`. Returns "" on success, else why it failed
/// (no python3/matplotlib, script missing): plots are a convenience, not a reason to fail a run.
std::string makePlots(const std::string& dir, const std::string& title, const std::string& executable);

}  // namespace slung::sim
