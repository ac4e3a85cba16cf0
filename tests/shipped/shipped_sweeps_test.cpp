// Every file under sweeps/: a sweep file expands into its cases (planSweep builds and checks
// every case's scenario, the ends of each range too), and the first case of each group flies
// briefly with each of the sweep's controllers; a base scenario (envelope_base.yaml) loads and
// flies as `slung sim` runs it. shipped_files.hpp says what a short flight must show; the smoke
// sweep is also run end to end in tests/sweep.
#include "shipped_files.hpp"

#include "slung/sweep/sweep_cases.hpp"
#include "slung/sweep/sweep_file.hpp"

#include <gtest/gtest.h>

#include <map>
#include <set>
#include <string>

namespace slung::sweep {
namespace {

class ShippedSweep : public ::testing::TestWithParam<std::string> {};

TEST_P(ShippedSweep, LoadsAndItsCasesFly) {
  const std::string path = test::shippedDir("sweeps") + "/" + GetParam() + ".yaml";
  if (test::isScenarioFile(path)) {
    test::expectShortFlightIsSane(sim::loadScenario(path));
    return;
  }
  const SweepFile sw = loadSweep(path);
  EXPECT_EQ(sw.name, GetParam()) << "name: should match the file";
  const SweepPlan plan = planSweep(sw);
  ASSERT_FALSE(plan.runs.empty());
  // The first case of each group (cases are in group order), with every controller.
  std::map<std::size_t, int> first_case;
  for (const Case& c : plan.cases) first_case.emplace(c.group, c.id);
  std::set<std::size_t> groups_flown;
  for (const PlannedRun& run : plan.runs) {
    const std::size_t group = plan.cases[static_cast<std::size_t>(run.case_id)].group;
    if (first_case.at(group) != run.case_id) continue;
    SCOPED_TRACE(testing::Message() << "group " << sw.groups[group].name << ", run " << run.id << " ("
                                    << sw.controllers[run.controller] << ")");
    groups_flown.insert(group);
    test::expectShortFlightIsSane(run.file);
  }
  EXPECT_EQ(groups_flown.size(), sw.groups.size());
}

INSTANTIATE_TEST_SUITE_P(Files, ShippedSweep, ::testing::ValuesIn(test::yamlStems(test::shippedDir("sweeps"))),
                         [](const ::testing::TestParamInfo<std::string>& p) { return p.param; });

}  // namespace
}  // namespace slung::sweep
