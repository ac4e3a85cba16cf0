// The `mpc:` and `generator:` sections of a vehicle file (io/mpc_yaml.hpp): the shipped file
// gives the thesis defaults, every key reaches its field, absent keys keep the base settings
// (the simulator's overrides), and each malformed value has its error with file, line and key.
#include "slung/io/mpc_yaml.hpp"

#include <gtest/gtest.h>
#include <temp_file.hpp>

#include <filesystem>

namespace slung::io {
namespace {

const std::string kVehicle =
    "vehicle:\n"                                      // 1
    "  uav_mass: 2.0\n"                               // 2
    "  payload_mass: 0.5\n"                           // 3
    "  cable_length: 1.0\n"                           // 4
    "  payload_drag: 0.0\n"                           // 5
    "  gravity: 9.81\n"                               // 6
    "  pitch: {gain: 1.0, time_constant: 0.15}\n"     // 7
    "  roll: {gain: 1.0, time_constant: 0.15}\n"      // 8
    "  yaw: {gain: 1.0, time_constant: 0.15}\n"       // 9
    "  rotor_count: 4\n"                              // 10
    "  rotor_max_thrust: 9.5\n";                      // 11


/// The sections after the vehicle (their first line is line 12).
control::SlungControllerSettings load(const std::string& sections,
                                      const control::SlungControllerSettings& base = {}) {
  const test::TempFile file("mpc_vehicle.yaml", kVehicle + sections);
  return loadMpcStackSettings(file.path(), base);
}

std::string errorOf(const std::string& sections) {
  try {
    load(sections);
  } catch (const YamlError& e) {
    const std::string what = e.what();
    return what.substr(what.find("mpc_vehicle.yaml"));
  }
  return "no error";
}

TEST(MpcYaml, ShippedF450HoldsTheDefaults) {
  const auto s = loadMpcStackSettings(std::string(SLUNG_SOURCE_DIR) + "/config/f450.yaml");
  const control::MpcSettings m;
  EXPECT_EQ(s.mpc.horizon, m.horizon);
  EXPECT_EQ(s.mpc.step, m.step);
  EXPECT_EQ(s.mpc.tick, m.tick);
  EXPECT_EQ(s.mpc.tuning.weights.q, m.tuning.weights.q);
  EXPECT_EQ(s.mpc.tuning.weights.r, m.tuning.weights.r);
  EXPECT_EQ(s.mpc.tuning.weights.terminal_scale, m.tuning.weights.terminal_scale);
  EXPECT_EQ(s.mpc.tuning.limits.tilt_max, 0.5);  // Table 5.4
  EXPECT_EQ(s.mpc.tuning.limits.speed_max, 5.0);
  EXPECT_EQ(s.mpc.tuning.limits.thrust_min_ratio, m.tuning.limits.thrust_min_ratio);
  EXPECT_EQ(s.mpc.tuning.limits.thrust_max_ratio, m.tuning.limits.thrust_max_ratio);
  EXPECT_EQ(s.mpc.tuning.limits.tilt_reserve, m.tuning.limits.tilt_reserve);
  EXPECT_EQ(s.mpc.tuning.limits.soft_quadratic, m.tuning.limits.soft_quadratic);
  EXPECT_EQ(s.mpc.tuning.limits.soft_linear, m.tuning.limits.soft_linear);
  EXPECT_EQ(s.mpc.use_disturbance, m.use_disturbance);
  EXPECT_EQ(s.mpc.warm_start, m.warm_start);
  EXPECT_EQ(s.mpc.max_iterations, m.max_iterations);
  EXPECT_EQ(s.mpc.time_limit, m.time_limit);
  EXPECT_EQ(s.mpc.tolerance, m.tolerance);
  EXPECT_EQ(s.mpc.fallback_max_age, m.fallback_max_age);
  const control::TrajectoryGeneratorSettings g;
  EXPECT_EQ(s.generator.horizon, g.horizon);
  EXPECT_EQ(s.generator.step, g.step);
  EXPECT_EQ(s.generator.step_min, g.step_min);
  EXPECT_EQ(s.generator.step_max, g.step_max);
  EXPECT_EQ(s.generator.q, g.q);
  EXPECT_EQ(s.generator.r, g.r);
  EXPECT_EQ(s.generator.terminal_scale, g.terminal_scale);
  EXPECT_EQ(s.generator.terminal_rate_weight, g.terminal_rate_weight);
  EXPECT_EQ(s.generator.arrival_weight, g.arrival_weight);
  EXPECT_EQ(s.generator.arrival_ramp, g.arrival_ramp);
  EXPECT_EQ(s.generator.tilt_max, 0.3);  // Table 5.4, the generator's stricter limits
  EXPECT_EQ(s.generator.speed_max, 4.0);
  EXPECT_EQ(s.generator.swing_max, g.swing_max);
  EXPECT_EQ(s.generator.thrust_min_ratio, g.thrust_min_ratio);
  EXPECT_EQ(s.generator.thrust_max_ratio, g.thrust_max_ratio);
  EXPECT_EQ(s.generator.soft_linear, g.soft_linear);
  EXPECT_EQ(s.generator.soft_quadratic, g.soft_quadratic);
  EXPECT_EQ(s.generator.retime_accel, g.retime_accel);
  EXPECT_EQ(s.generator.retime_settle, g.retime_settle);
  EXPECT_EQ(s.generator.vz_nominal, g.vz_nominal);
  EXPECT_EQ(s.generator.yaw_rate_max, g.yaw_rate_max);
  EXPECT_EQ(s.generator.max_waypoints, g.max_waypoints);
  EXPECT_EQ(s.generator.solver.max_iterations, g.solver.max_iterations);
  EXPECT_EQ(s.generator.discretization, g.discretization);
  EXPECT_EQ(s.planner.replan_period, 1.0);
  EXPECT_EQ(s.planner.latency, 0.0);
  EXPECT_EQ(s.planner.mode, control::PlannerMode::Threaded);
}

TEST(MpcYaml, ShippedFileKeepsTheSimulatorsOverrides) {
  // The simulator's base: deterministic planner and QP budget; f450.yaml leaves both unset.
  control::SlungControllerSettings base;
  base.planner.mode = control::PlannerMode::Synchronous;
  base.mpc.time_limit = 1.0;
  base.use_ground_truth = true;
  base.estimator.position_latency = 0.123;
  const auto s = loadMpcStackSettings(std::string(SLUNG_SOURCE_DIR) + "/config/f450.yaml", base);
  EXPECT_EQ(s.planner.mode, control::PlannerMode::Synchronous);
  EXPECT_EQ(s.mpc.time_limit, 1.0);
  EXPECT_TRUE(s.use_ground_truth);
  EXPECT_EQ(s.estimator.position_latency, 0.123);  // the estimator has its own loader
}

TEST(MpcYaml, EveryKeyReachesItsField) {
  const auto s = load(
      "mpc:\n"
      "  horizon: 60\n"
      "  step: 0.04\n"
      "  tick: 0.02\n"
      "  weights:\n"
      "    q: {x: 1, y: 2, z: 3, phi_l: 4, theta_l: 5, vx: 6, vy: 7, vz: 8, dphi_l: 9, dtheta_l: 10, theta: 11, phi: 12}\n"
      "    r: {theta_d: 20, phi_d: 21, thrust: 0.5}\n"
      "    terminal_scale: 0\n"
      "  limits: {tilt_max: 0.4, speed_max: 3, thrust_min_ratio: 0.2, thrust_max_ratio: 1.4,\n"
      "           tilt_reserve: 0.25, soft_quadratic: 500, soft_linear: 200}\n"
      "  use_disturbance: false\n"
      "  warm_start: false\n"
      "  max_iterations: 40\n"
      "  time_limit: .inf\n"
      "  tolerance: 1.0e-5\n"
      "  fallback_max_age: 0.25\n"
      "generator:\n"
      "  horizon: 120\n"
      "  step: 0\n"
      "  step_min: 0.05\n"
      "  step_max: 0.3\n"
      "  q: {phi_l: 1, theta_l: 1}\n"
      "  r: {thrust: 0.002}\n"
      "  terminal_scale: 5\n"
      "  terminal_rate_weight: 50\n"
      "  arrival_weight: 10\n"
      "  arrival_ramp: 1.5\n"
      "  tilt_max: 0.25\n"
      "  speed_max: 3.5\n"
      "  swing_max: 0.2\n"
      "  thrust_min_ratio: 0.6\n"
      "  thrust_max_ratio: 1.4\n"
      "  soft_linear: 2000\n"
      "  soft_quadratic: 10\n"
      "  retime_accel: 0.4\n"
      "  retime_settle: 1.0\n"
      "  vz_nominal: 1.0\n"
      "  yaw_rate_max: 0.5\n"
      "  max_waypoints: 50\n"
      "  max_iterations: 80\n"
      "  discretization: euler\n"
      "  planner: {mode: synchronous, replan_period: 0.5, latency: 0.2}\n");
  EXPECT_EQ(s.mpc.horizon, 60);
  EXPECT_EQ(s.mpc.step, 0.04);
  EXPECT_EQ(s.mpc.tick, 0.02);
  for (int i = 0; i < model::ix::N; ++i) EXPECT_EQ(s.mpc.tuning.weights.q(i), i + 1.0) << i;
  EXPECT_EQ(s.mpc.tuning.weights.r, model::Input(20, 21, 0.5));
  EXPECT_EQ(s.mpc.tuning.weights.terminal_scale, 0.0);
  EXPECT_EQ(s.mpc.tuning.limits.tilt_max, 0.4);
  EXPECT_EQ(s.mpc.tuning.limits.speed_max, 3.0);
  EXPECT_EQ(s.mpc.tuning.limits.thrust_min_ratio, 0.2);
  EXPECT_EQ(s.mpc.tuning.limits.thrust_max_ratio, 1.4);
  EXPECT_EQ(s.mpc.tuning.limits.tilt_reserve, 0.25);
  EXPECT_EQ(s.mpc.tuning.limits.soft_quadratic, 500.0);
  EXPECT_EQ(s.mpc.tuning.limits.soft_linear, 200.0);
  EXPECT_FALSE(s.mpc.use_disturbance);
  EXPECT_FALSE(s.mpc.warm_start);
  EXPECT_EQ(s.mpc.max_iterations, 40);
  EXPECT_TRUE(std::isinf(s.mpc.time_limit));
  EXPECT_EQ(s.mpc.tolerance, 1e-5);
  EXPECT_EQ(s.mpc.fallback_max_age, 0.25);
  EXPECT_EQ(s.generator.horizon, 120);
  EXPECT_EQ(s.generator.step, 0.0);
  EXPECT_EQ(s.generator.step_min, 0.05);
  EXPECT_EQ(s.generator.step_max, 0.3);
  EXPECT_EQ(s.generator.q(model::ix::PHI_L), 1.0);
  EXPECT_EQ(s.generator.q(model::ix::THETA_L), 1.0);
  EXPECT_EQ(s.generator.q(model::ix::Z), 100.0);  // not in the file: the default
  EXPECT_EQ(s.generator.r, Eigen::Vector3d(0.01, 0.01, 0.002));
  EXPECT_EQ(s.generator.terminal_scale, 5.0);
  EXPECT_EQ(s.generator.terminal_rate_weight, 50.0);
  EXPECT_EQ(s.generator.arrival_weight, 10.0);
  EXPECT_EQ(s.generator.arrival_ramp, 1.5);
  EXPECT_EQ(s.generator.tilt_max, 0.25);
  EXPECT_EQ(s.generator.speed_max, 3.5);
  EXPECT_EQ(s.generator.swing_max, 0.2);
  EXPECT_EQ(s.generator.thrust_min_ratio, 0.6);
  EXPECT_EQ(s.generator.thrust_max_ratio, 1.4);
  EXPECT_EQ(s.generator.soft_linear, 2000.0);
  EXPECT_EQ(s.generator.soft_quadratic, 10.0);
  EXPECT_EQ(s.generator.retime_accel, 0.4);
  EXPECT_EQ(s.generator.retime_settle, 1.0);
  EXPECT_EQ(s.generator.vz_nominal, 1.0);
  EXPECT_EQ(s.generator.yaw_rate_max, 0.5);
  EXPECT_EQ(s.generator.max_waypoints, 50);
  EXPECT_EQ(s.generator.solver.max_iterations, 80);
  EXPECT_EQ(s.generator.discretization, model::Discretization::Euler);
  EXPECT_EQ(s.planner.mode, control::PlannerMode::Synchronous);
  EXPECT_EQ(s.planner.replan_period, 0.5);
  EXPECT_EQ(s.planner.latency, 0.2);
}

TEST(MpcYaml, AbsentSectionsKeepTheBase) {
  control::SlungControllerSettings base;
  base.mpc.horizon = 42;
  base.generator.speed_max = 2.0;
  base.planner.replan_period = 3.0;
  const auto s = load("", base);
  EXPECT_EQ(s.mpc.horizon, 42);
  EXPECT_EQ(s.generator.speed_max, 2.0);
  EXPECT_EQ(s.planner.replan_period, 3.0);
}

TEST(MpcYaml, EachMalformedValueHasItsError) {
  struct Case {
    std::string sections, error;
  };
  const Case cases[] = {
      {"mpc:\n  horizn: 100\n",
       "mpc_vehicle.yaml:13: mpc.horizn: unknown key (allowed: horizon, step, tick, weights, limits, "
       "use_disturbance, warm_start, max_iterations, time_limit, tolerance, fallback_max_age)"},
      {"mpc:\n  horizon: 1000\n",
       "mpc_vehicle.yaml:13: mpc.horizon: horizon = 1000 is out of range: must be in [2, 400]"},
      {"mpc:\n  horizon: 1.5\n", "mpc_vehicle.yaml:13: mpc.horizon: expected an integer, got '1.5'"},
      {"mpc:\n  weights:\n    q: {x: 100, phi_l: -1}\n",
       "mpc_vehicle.yaml:14: mpc.weights.q.phi_l: weights.q.phi_l = -1 is out of range: must be >= 0"},
      {"mpc:\n  weights:\n    r: {roll: 1}\n",
       "mpc_vehicle.yaml:14: mpc.weights.r.roll: unknown key (allowed: theta_d, phi_d, thrust)"},
      {"mpc:\n  limits:\n    tilt_max: 2\n",
       "mpc_vehicle.yaml:14: mpc.limits.tilt_max: limits.tilt_max = 2 is out of range: must be in (0, 1.2] rad"},
      {"mpc:\n  use_disturbance: maybe\n",
       "mpc_vehicle.yaml:13: mpc.use_disturbance: expected true or false, got 'maybe'"},
      {"generator:\n  q: {theta_l: -2}\n",
       "mpc_vehicle.yaml:13: generator.q.theta_l: q.theta_l = -2 is out of range: must be >= 0"},
      {"generator:\n  r: {phi_d: 0}\n",
       "mpc_vehicle.yaml:13: generator.r.phi_d: r.phi_d = 0 is out of range: must be > 0"},
      // A bound that depends on another key: step_max keeps its default 0.2 < step_min; the
      // error is at the mapping, the line of `generator:`.
      {"generator:\n  step_min: 0.3\n",
       "mpc_vehicle.yaml:12: generator.step_max: step_max = 0.2 is out of range: must be in [step_min, 0.5] s"},
      {"generator:\n  discretization: rk4\n",
       "mpc_vehicle.yaml:13: generator.discretization: expected 'zoh' or 'euler', got 'rk4'"},
      {"generator:\n  planner: {mode: fast}\n",
       "mpc_vehicle.yaml:13: generator.planner.mode: expected 'threaded' or 'synchronous', got 'fast'"},
      {"generator:\n  planner:\n    replan_period: -1\n",
       "mpc_vehicle.yaml:14: generator.planner.replan_period: replan_period = -1 is out of range: "
       "must be >= 0 s"},
      {"generator:\n  planner: {every: 1}\n",
       "mpc_vehicle.yaml:13: generator.planner.every: unknown key (allowed: mode, replan_period, latency)"},
  };
  for (const auto& c : cases) EXPECT_EQ(errorOf(c.sections), c.error) << c.sections;
}

}  // namespace
}  // namespace slung::io
