// The MPC stack (Kalman filter + sway-free generator + tracking MPC, controller `mpc`) on the
// MuJoCo plant: a step is reached with the swing damped and every command finite; after an
// impulse on the payload the swing decays below 10 % of its peak within 2·T_l with the true
// state (`mpc_truth`, thesis 6.4.2). Built through the simulator's factory from the shipped
// vehicle file, as `slung sim` does.
#include "slung/sim/controller_factory.hpp"
#include "slung/sim/runner.hpp"
#include "slung/sim/scenario_yaml.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

namespace slung::sim {
namespace {

bool finiteCommand(const LogRow& r) {
  return std::isfinite(r.cmd_roll) && std::isfinite(r.cmd_pitch) && std::isfinite(r.cmd_yaw) &&
         std::isfinite(r.cmd_thrust);
}

double swing(const LogRow& r) { return std::hypot(r.phi_l, r.theta_l); }

TEST(MpcOnPlant, ReachesAStepWithTheSwingDamped) {
  // The shipped filter scenario (vehicle file, sensors with RTK latency), its kick replaced by a
  // 3 m step without preview.
  ScenarioFile f = loadScenario(std::string(SLUNG_SOURCE_DIR) + "/scenarios/mpc_impulse.yaml");
  ASSERT_EQ(f.scenario.controller, "mpc");
  Scenario& s = f.scenario;
  s.forces.clear();
  s.duration = 10.0;
  s.reference = Reference::step({0, 0, 2}, {3, 0, 2}, 1.0);
  auto ctrl = makeController("mpc", contextFor(f));
  const Result r = runScenario(s, *ctrl);
  ASSERT_FALSE(r.log.empty());
  const LogRow& last = r.log.back();
  const Eigen::Vector3d err(last.x - 3.0, last.y, last.z - 2.0);
  EXPECT_LT(err.norm(), 0.1) << "target not reached: " << err.transpose();
  EXPECT_LT(swing(last), 0.05) << "swing not damped at the end";
  // The generator limits the plan's swing to 0.3 rad; the filter's lag adds a little.
  EXPECT_LT(r.metrics.swing_max, 0.35);
  EXPECT_GT(r.metrics.swing_max, 0.02) << "a 3 m step should swing the payload at all";
  EXPECT_EQ(r.metrics.nan_commands, 0);
  for (const auto& row : r.log) ASSERT_TRUE(finiteCommand(row)) << "t = " << row.t;
  EXPECT_GT(r.metrics.min_altitude, 1.7);
  EXPECT_EQ(r.physics_warnings, 0);
  // The stack's own figures are recorded (and stay null for the baseline: metrics_test).
  ASSERT_TRUE(r.metrics.tg_err_mean && r.metrics.pos_err_ref_mean && r.metrics.mpc_solve_us_median &&
              r.metrics.tg_solve_ms_max);
  EXPECT_LT(*r.metrics.pos_err_ref_mean, 0.2) << "the MPC should follow the generator's plan";
  RecordProperty("swing_max", std::to_string(r.metrics.swing_max));
  RecordProperty("wall_time", std::to_string(r.metrics.wall_time));
}

TEST(MpcOnPlant, ImpulseSwingBelowTenPercentWithinTwoPendulumPeriodsWithGroundTruth) {
  ScenarioFile f = loadScenario(std::string(SLUNG_SOURCE_DIR) + "/scenarios/mpc_impulse_truth.yaml");
  ASSERT_EQ(f.scenario.controller, "mpc_truth");
  const double t_kick = 3.0;  // the file's impulse time
  const double period = 2.0 * M_PI * std::sqrt(f.scenario.plant.cable_length / f.scenario.plant.gravity);
  f.scenario.duration = t_kick + 2.0 * period + 2.0;  // keep the suite fast: 2 s past the 2·T_l mark
  auto ctrl = makeController(f.scenario.controller, contextFor(f));
  const Result r = runScenario(f.scenario, *ctrl);
  double peak = 0.0, late = 0.0;
  for (const auto& row : r.log) {
    if (row.t < t_kick) continue;
    peak = std::max(peak, swing(row));
    if (row.t >= t_kick + 2.0 * period) late = std::max(late, swing(row));
  }
  EXPECT_GT(peak, 0.15) << "a 0.5 N·s kick should swing the 0.5 kg payload";
  EXPECT_LT(late, 0.1 * peak) << "swing from 2·T_l after the kick on: " << late << " rad, peak " << peak;
  EXPECT_EQ(r.metrics.nan_commands, 0);
  EXPECT_LT(r.metrics.pos_err_max, 0.5);
  RecordProperty("late_over_peak", std::to_string(late / peak));
}

}  // namespace
}  // namespace slung::sim
