// slung plan on plan files: the settings section takes a vehicle file's generator: keys, and a
// key it does not know is an error naming the file, the line and the keys it takes. (Every key
// reaching its field is the reader's own test, MpcYaml.EveryKeyReachesItsField.)
#include "cli_support.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <string>

namespace {

using slung::test::runSlung;
using slung::test::ScratchDir;

std::string writePlan(const ScratchDir& dir, const std::string& settings) {
  const std::string path = (dir.path() / "plan.yaml").string();
  std::ofstream f(path);
  f << "plan:\n"
       "  name: p\n"
       "  start: [0, 0, 2]\n"
       "  waypoints:\n"
       "    - {t: 0.0, position: [0, 0, 2]}\n"
       "    - {t: 5.0, position: [2, 0, 2]}\n"
       "  settings:\n"
    << settings;
  return path;
}

TEST(PlanFile, SettingsTakeTheGeneratorKeys) {
  const ScratchDir dir;
  const std::string plan = writePlan(dir,
                                     "    horizon: 120\n"
                                     "    step: 0.05\n"
                                     "    q: {phi_l: 10, theta_l: 10}\n"
                                     "    arrival_ramp: 0\n"
                                     "    max_iterations: 60\n"
                                     "    discretization: euler\n");
  const auto r = runSlung("plan '" + plan + "' --no-plot -o '" + (dir.path() / "out").string() + "'");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("N = 120, T = 0.05 s"), std::string::npos) << r.output;
}

TEST(PlanFile, AnUnknownOrMisplacedSettingNamesItsLine) {
  const ScratchDir dir;
  const std::string out = "' --no-plot -o '" + (dir.path() / "out").string() + "'";
  const auto unknown = runSlung("plan '" + writePlan(dir, "    tilt_max: 0.3\n    swing_weight: 100\n") + out);
  EXPECT_NE(unknown.exit_code, 0);
  EXPECT_NE(unknown.output.find("plan.yaml:9"), std::string::npos) << unknown.output;
  EXPECT_NE(unknown.output.find("swing_weight: unknown key"), std::string::npos) << unknown.output;
  EXPECT_NE(unknown.output.find("arrival_ramp"), std::string::npos) << unknown.output;  // the allowed keys
  const auto planner = runSlung("plan '" + writePlan(dir, "    planner: {mode: threaded}\n") + out);
  EXPECT_NE(planner.exit_code, 0);
  EXPECT_NE(planner.output.find("planner"), std::string::npos) << planner.output;
  EXPECT_NE(planner.output.find("plans once"), std::string::npos) << planner.output;
  const auto range = runSlung("plan '" + writePlan(dir, "    arrival_ramp: -1\n") + out);
  EXPECT_NE(range.exit_code, 0);
  EXPECT_NE(range.output.find("arrival_ramp = -1"), std::string::npos) << range.output;
  EXPECT_NE(range.output.find("in [0, 10]"), std::string::npos) << range.output;
}

}  // namespace
