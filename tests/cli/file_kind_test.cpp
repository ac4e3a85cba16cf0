// One folder, one file format: a command given a file of another kind says which command reads
// it (instead of "unknown key"), naming the file and the line of the telling key.
#include "cli_support.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>

using slung::test::runSlung;
using ::testing::HasSubstr;

namespace {
const std::string kRoot = SLUNG_SOURCE_DIR;
}

TEST(FileKind, SimGivenAPlanFileNamesSlungPlan) {
  const auto r = runSlung("sim '" + kRoot + "/plans/generator_step_2m.yaml' --no-plots --out /nonexistent");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_THAT(r.output, HasSubstr("generator_step_2m.yaml:3: plan: this is a plan file"));
  EXPECT_THAT(r.output, HasSubstr("`slung plan FILE` reads it"));
}

TEST(FileKind, PlanGivenAScenarioNamesSlungSim) {
  const auto r = runSlung("plan '" + kRoot + "/scenarios/figure8.yaml' --no-plot -o /nonexistent");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_THAT(r.output, HasSubstr("this is a simulator scenario"));
  EXPECT_THAT(r.output, HasSubstr("`slung sim FILE` and `slung compare FILE` read it"));
}

TEST(FileKind, VehicleLoaderGivenAScenarioOrAPlanSaysSo) {
  const auto a = runSlung("info --vehicle '" + kRoot + "/scenarios/figure8.yaml'");
  EXPECT_NE(a.exit_code, 0);
  EXPECT_THAT(a.output, HasSubstr("this is a simulator scenario"));
  EXPECT_THAT(a.output, HasSubstr("here a vehicle file"));
  const auto b = runSlung("info --vehicle '" + kRoot + "/plans/generator_step_30m.yaml'");
  EXPECT_NE(b.exit_code, 0);
  EXPECT_THAT(b.output, HasSubstr("this is a plan file"));
}

TEST(FileKind, SimGivenAVehicleFileSaysSo) {
  const auto r = runSlung("sim '" + kRoot + "/config/f450.yaml' --no-plots --out /nonexistent");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_THAT(r.output, HasSubstr("this is a vehicle file"));
  EXPECT_THAT(r.output, HasSubstr("here a simulator scenario"));
}
