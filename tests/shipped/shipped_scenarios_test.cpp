// Every scenario file under scenarios/ (and the base scenarios under sweeps/) loads, validates,
// builds its controller through the factory as `slung sim` does, and flies for a short time
// (shipped_files.hpp says what that flight must show).
#include "shipped_files.hpp"

#include "slung/sim/scenario_yaml.hpp"

#include <gtest/gtest.h>

#include <string>

namespace slung::sim {
namespace {

class ShippedScenario : public ::testing::TestWithParam<std::string> {};

TEST_P(ShippedScenario, LoadsAndFlies) {
  const ScenarioFile f = loadScenario(test::shippedDir("scenarios") + "/" + GetParam() + ".yaml");
  EXPECT_EQ(f.scenario.name, GetParam()) << "name: should match the file";
  EXPECT_TRUE(validate(f.scenario).empty()) << joinMessages(validate(f.scenario));
  test::expectShortFlightIsSane(f);
}

INSTANTIATE_TEST_SUITE_P(Files, ShippedScenario, ::testing::ValuesIn(test::yamlStems(test::shippedDir("scenarios"))),
                         [](const ::testing::TestParamInfo<std::string>& p) { return p.param; });

}  // namespace
}  // namespace slung::sim
