// The SE(3) baseline on the MuJoCo plant: it reaches a 5 m step; with the 2.5 m cable of the
// thesis's comparison (6.5.2) it arrives but leaves the payload swinging; the shipped hover
// scenario runs end to end from its file.
#include "slung/control/se3_controller.hpp"
#include "slung/sim/runner.hpp"
#include "slung/sim/scenario_yaml.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

namespace slung::sim {
namespace {

Scenario stepScenario(double cable_length, double step, double duration) {
  Scenario s;
  s.vehicle.cable_length = cable_length;
  s.syncPlantWithVehicle();
  s.duration = duration;
  s.reference = Reference::step({0, 0, 3}, {step, 0, 3}, 1.0);
  return s;
}

TEST(BaselineOnPlant, ReachesA5mStep) {
  const Scenario s = stepScenario(1.0, 5.0, 12.0);
  control::Se3Controller ctrl(s.vehicle);
  const Result r = runScenario(s, ctrl);
  const LogRow& last = r.log.back();
  EXPECT_NEAR(last.x, 5.0, 0.1);
  EXPECT_NEAR(last.z, 3.0, 0.1);
  EXPECT_LT(r.metrics.overshoot_uav, 0.5);
  EXPECT_GT(r.metrics.min_altitude, 2.5);
  EXPECT_EQ(r.metrics.nan_commands, 0);
  EXPECT_EQ(r.physics_warnings, 0);
  RecordProperty("swing_max", std::to_string(r.metrics.swing_max));
}

TEST(BaselineOnPlant, LongCableStepLeavesASustainedSwing) {
  const Scenario s = stepScenario(2.5, 5.0, 16.0);
  control::Se3Controller ctrl(s.vehicle);
  const Result r = runScenario(s, ctrl);
  // The UAV is at the target after ~5 s, the payload still swings: (thesis Fig. 6.11).
  double late_swing = 0.0, late_err = 0.0;
  for (const auto& row : r.log) {
    if (row.t < 11.0) continue;
    late_swing = std::max(late_swing, std::hypot(row.phi_l, row.theta_l));
    late_err = std::max(late_err, std::abs(row.x - 5.0));
  }
  EXPECT_LT(late_err, 0.3) << "the UAV should have arrived";
  EXPECT_GT(late_swing, 0.05) << "the payload-unaware baseline should leave the payload swinging";
  EXPECT_FALSE(r.metrics.settle_time.has_value() && *r.metrics.settle_time < 8.0);
  EXPECT_GT(r.metrics.overshoot_payload, r.metrics.overshoot_uav);
}

TEST(BaselineOnPlant, HoverImpulseScenarioRunsFromItsFile) {
  ScenarioFile f = loadScenario(std::string(SLUNG_SOURCE_DIR) + "/scenarios/hover_impulse.yaml");
  f.scenario.duration = 8.0;  // keep the suite fast: the kick and two swing periods
  control::Se3Controller ctrl(f.scenario.vehicle);
  const Result r = runScenario(f.scenario, ctrl);
  double before = 0.0, after = 0.0;
  for (const auto& row : r.log) {
    const double sw = std::hypot(row.phi_l, row.theta_l);
    (row.t < 3.0 ? before : after) = std::max(row.t < 3.0 ? before : after, sw);
  }
  EXPECT_LT(before, 0.1);
  EXPECT_GT(after, 0.15) << "a 0.5 N·s kick along x should swing the 0.5 kg payload";
  EXPECT_LT(after, 0.6);
  EXPECT_LT(r.metrics.pos_err_max, 0.5);
}

}  // namespace
}  // namespace slung::sim
