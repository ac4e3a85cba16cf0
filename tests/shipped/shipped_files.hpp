#pragma once
// Shared by the tests of the shipped files (scenarios/, plans/, sweeps/, config/): the files
// are found by listing their folder, so a new one is covered without a test edit. A shipped
// file's scenario flown for a short time, and what every such flight must show: the
// waypoints accepted, no NaN command, no physics warning, the controller nominal once it has its
// first measurements, and no fall. What each file shows is tested where it matters (tests/sim,
// tests/estimation, tests/sweep); this catches a format or factory change that would break one.
#include "slung/io/file_kind.hpp"
#include "slung/io/yaml_reader.hpp"
#include "slung/sim/runner.hpp"
#include "slung/sim/scenario_run.hpp"
#include "slung/sim/scenario_yaml.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

namespace slung::test {

// Long enough for the filter's first fixes (position at 10 Hz with latency) and a few plans and
// re-plans; short enough that the ~30 shipped scenarios take a few seconds together.
constexpr double kShortFlight = 2.0;  // [s]
// The controllers start on hover-safe commands until their first measurements are in (RTK fixes
// arrive at 10 Hz, 50 ms late); from here on every tick must be nominal.
constexpr double kNominalFrom = 0.5;  // [s]

/// Flies `file` (its own controller, built as `slung sim` builds it) for at most `duration`
/// seconds and checks the flight; the caller's SCOPED_TRACE names the file.
inline void expectShortFlightIsSane(sim::ScenarioFile file, double duration = kShortFlight) {
  file.scenario.duration = std::min(file.scenario.duration, duration);
  const sim::Result r = sim::runScenarioFile(file);
  EXPECT_TRUE(r.waypoints_accepted);
  ASSERT_FALSE(r.log.empty());
  EXPECT_EQ(r.metrics.nan_commands, 0);
  EXPECT_EQ(r.physics_warnings, 0);
  int not_nominal = 0;
  double first_bad = -1.0;
  for (const auto& row : r.log) {
    if (row.t < kNominalFrom || static_cast<int>(row.status) == static_cast<int>(control::Status::Ok)) continue;
    if (not_nominal++ == 0) first_bad = row.t;
  }
  EXPECT_EQ(not_nominal, 0) << "first at t = " << first_bad << " s";
  EXPECT_GT(r.metrics.min_altitude, 0.5) << "fell";
}

/// The shipped folder `name` of the source tree (scenarios, plans, sweeps, config).
inline std::string shippedDir(const std::string& name) { return std::string(SLUNG_SOURCE_DIR) + "/" + name; }

/// The stems of `dir/*.yaml`, sorted (the test names: a new file is covered without a test edit).
inline std::vector<std::string> yamlStems(const std::string& dir) {
  std::vector<std::string> names;
  for (const auto& e : std::filesystem::directory_iterator(dir))
    if (e.is_regular_file() && e.path().extension() == ".yaml") names.push_back(e.path().stem().string());
  std::sort(names.begin(), names.end());
  return names;
}

/// Whether the YAML file at `path` is a simulator scenario (top-level `reference:`).
inline bool isScenarioFile(const std::string& path) {
  return io::guessFileKind(io::YamlFile::load(path).root()) == io::FileKind::Scenario;
}

}  // namespace slung::test
