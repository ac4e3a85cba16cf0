// Robustness of the MPC stack to a plant that differs from what it is told (docs/mpc.md): the
// shipped scenarios/mpc_wrong_*.yaml fly a 5 m step with a true cable of 1.3 m
// and 0.7 m (±30 %) or a 0.75 kg payload (+50 %) while filter, generator and MPC assume 0.5 kg on
// 1 m. The closed loop must stay stable (close to the plan), reach the target and damp the swing.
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
  double late_swing = 0.0, step_peak = 0.0, ref_err_max = 0.0;
  for (const auto& row : r.log) {
    const double sw = std::hypot(row.phi_l, row.theta_l);
    if (row.t >= 1.0) step_peak = std::max(step_peak, sw);
    if (row.t >= s.duration - 2.0) late_swing = std::max(late_swing, sw);
    if (row.t >= 1.0)
      ref_err_max = std::max(ref_err_max, std::hypot(row.x - row.ref_x, std::hypot(row.y - row.ref_y, row.z - row.ref_z)));
  }
  // Stable: the UAV never leaves the generator's plan by much (nominal: 0.1 m at most).
  EXPECT_LT(ref_err_max, 0.5);
  // Damped: the swing left at the end is well below its peak (nominal 0.03 of 0.15 rad; the
  // 0.7 m cable leaves the most, ≈ 0.05 rad: the filter's 1 m pendulum beats against it).
  EXPECT_LT(late_swing, 0.08) << "swing over the last 2 s";
  EXPECT_LT(late_swing, 0.5 * step_peak) << "swing over the last 2 s vs its peak after the step";
  // Bounded after the step (the first second holds a start-up transient of the filter's first
  // estimates, in the nominal case too).
  EXPECT_LT(step_peak, 0.35) << "bounded swing after the step (nominal 0.11 rad)";
  EXPECT_LT(r.metrics.overshoot_uav, 0.3);
  EXPECT_GT(r.metrics.min_altitude, 1.7);
  EXPECT_EQ(r.metrics.nan_commands, 0);
  RecordProperty("late_swing", std::to_string(late_swing));
  RecordProperty("step_peak", std::to_string(step_peak));
}

INSTANTIATE_TEST_SUITE_P(ShippedScenarios, MpcRobustness,
                         ::testing::Values("mpc_wrong_cable_long", "mpc_wrong_cable_short", "mpc_wrong_mass"));

}  // namespace
}  // namespace slung::sim
