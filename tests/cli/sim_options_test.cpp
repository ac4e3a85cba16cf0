// `slung sim`'s options that change what is flown: --duration replaces the scenario's duration
// (the log's last row is at it), and a duration outside its range is refused naming it.
#include "cli_support.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>

using slung::test::runSlung;
using slung::test::ScratchDir;
using ::testing::HasSubstr;

namespace {
const std::string kRoot = SLUNG_SOURCE_DIR;

/// The `t` column's last value of a log.csv (its first column).
double lastTime(const std::string& log) {
  std::ifstream in(log);
  std::string line, last;
  while (std::getline(in, line)) {
    if (!line.empty()) last = line;
  }
  return std::stod(last.substr(0, last.find(',')));
}
}  // namespace

TEST(SimOptions, DurationReplacesTheScenariosDuration) {
  ScratchDir dir;
  // forward_step.yaml flies 15 s; 1.5 s of it here.
  const auto r = runSlung("sim '" + kRoot + "/scenarios/forward_step.yaml' --duration 1.5 --no-plots --out '" +
                          dir.path().string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NEAR(lastTime((dir.path() / "log.csv").string()), 1.5, 0.011) << r.output;
}

TEST(SimOptions, ADurationOutOfRangeIsRefusedNamingIt) {
  const auto r = runSlung("sim '" + kRoot + "/scenarios/forward_step.yaml' --duration 0 --no-plots --out /nonexistent");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_THAT(r.output, HasSubstr("--duration: Value 0 not in range 0.010000 to 3600.000000"));
}
