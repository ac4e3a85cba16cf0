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
#include <cstdio>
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
  s.duration = 11.0;  // the step at t = 1 s settles in ~5 s: keep the suite fast
  auto ctrl = makeController(s.controller, contextFor(f));
  const Result r = runScenario(s, *ctrl);
  ASSERT_FALSE(r.log.empty());
  // The bounds are the project's requirements, not today's figures (measured at 11 s on the
  // three files: settled 4.7–5.3 s after the step, plan tracking 0.03–0.07 m mean, peak swing
  // after the step 0.17–0.25 rad, never further from the target than at the start).
  const Eigen::Vector3d target = s.reference.finalTarget();
  const Eigen::Vector3d start(r.log.front().x, r.log.front().y, r.log.front().z);
  double step_peak = 0.0, farthest = 0.0;
  for (const auto& row : r.log) {
    if (row.t >= 1.0) step_peak = std::max(step_peak, std::hypot(row.phi_l, row.theta_l));
    farthest = std::max(farthest, (Eigen::Vector3d(row.x, row.y, row.z) - target).norm());
  }
  std::printf("%s: settled %s s after the step, plan tracking mean %.3f m, step peak %.3f rad, farthest %.3f m\n",
              GetParam(), r.metrics.settle_time ? std::to_string(*r.metrics.settle_time).c_str() : "never",
              r.metrics.pos_err_ref_mean.value_or(-1.0), step_peak, farthest);
  // Reaches the target and damps the swing: settled for good (UAV and payload within 0.1 m of
  // the target, swing below 0.05 rad: the settle band of sim/metrics.hpp) at least 2 s before
  // the run ends, i.e. within 8 s of the step.
  ASSERT_TRUE(r.metrics.settle_time.has_value()) << "never settled";
  EXPECT_LT(*r.metrics.settle_time, s.duration - s.reference.lastChangeTime() - 2.0);
  // Stable: it never moves away from the target (issue 11's criterion: never further than at the
  // start + 0.2 m), and it follows the generator's plan at least as closely as the thesis's MPC
  // followed its optimised trajectory (Table 6.1: 0.194 m mean).
  EXPECT_LT(farthest, (start - target).norm() + 0.2);
  ASSERT_TRUE(r.metrics.pos_err_ref_mean.has_value());
  EXPECT_LT(*r.metrics.pos_err_ref_mean, 0.194);
  // Bounded swing (issue 11: ≤ 0.35 rad whenever the reference is feasible). The first second
  // holds a start-up transient of the filter's first estimates, in the nominal case too.
  EXPECT_LT(step_peak, 0.35) << "bounded swing after the step";
  EXPECT_EQ(r.metrics.nan_commands, 0);
  RecordProperty("step_peak", std::to_string(step_peak));
}

INSTANTIATE_TEST_SUITE_P(ShippedScenarios, MpcRobustness,
                         ::testing::Values("mpc_wrong_cable_long", "mpc_wrong_cable_short", "mpc_wrong_mass"));

}  // namespace
}  // namespace slung::sim
