// Robustness of the MPC stack to a plant that differs from what it is told (README "MPC",
// Robustness): the shipped scenarios/mpc_wrong_*.yaml fly a 5 m step with a true cable of 1.3 m
// and 0.7 m (±30 %) or a 0.75 kg payload (+50 %) while filter, generator and MPC assume 0.5 kg on
// 1 m. The closed loop must stay stable, reach the target and damp the swing.
#include "slung/sim/controller_factory.hpp"
#include "slung/sim/runner.hpp"
#include "slung/sim/scenario_yaml.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

namespace slung::sim {
namespace {

class MpcRobustness : public ::testing::TestWithParam<const char*> {};

TEST_P(MpcRobustness, StableReachesTheTargetAndDampsTheSwing) {
  ScenarioFile f = loadScenario(std::string(SLUNG_SOURCE_DIR) + "/scenarios/" + GetParam() + ".yaml");
  Scenario& s = f.scenario;
  ASSERT_EQ(s.controller, "mpc");
  // The mismatch is really there: the plant is not what the controller is told.
  ASSERT_TRUE(s.plant.cable_length != s.vehicle.cable_length || s.plant.payload_mass != s.vehicle.payload_mass);
  s.duration = 11.0;  // the step at t = 1 settles in ~6 s (nominal 5.6 s): keep the suite fast
  auto ctrl = makeController(s.controller, contextFor(f));
  const Result r = runScenario(s, *ctrl);
  ASSERT_FALSE(r.log.empty());
  const Eigen::Vector3d target = s.reference.finalTarget();
  const LogRow& last = r.log.back();
  EXPECT_LT((Eigen::Vector3d(last.x, last.y, last.z) - target).norm(), 0.1);
  double late_swing = 0.0;
  for (const auto& row : r.log)
    if (row.t >= s.duration - 2.0) late_swing = std::max(late_swing, std::hypot(row.phi_l, row.theta_l));
  EXPECT_LT(late_swing, 0.05) << "swing over the last 2 s";
  EXPECT_LT(r.metrics.swing_max, 0.35) << "bounded swing (nominal 0.19 rad)";
  EXPECT_LT(r.metrics.overshoot_uav, 0.3);
  EXPECT_TRUE(r.metrics.settle_time.has_value()) << "never settled";
  EXPECT_GT(r.metrics.min_altitude, 1.7);
  EXPECT_EQ(r.metrics.nan_commands, 0);
  if (r.metrics.settle_time) RecordProperty("settle_time", std::to_string(*r.metrics.settle_time));
}

INSTANTIATE_TEST_SUITE_P(ShippedScenarios, MpcRobustness,
                         ::testing::Values("mpc_wrong_cable_long", "mpc_wrong_cable_short", "mpc_wrong_mass"));

}  // namespace
}  // namespace slung::sim
