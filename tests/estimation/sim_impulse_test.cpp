// The filter beside the SE(3) baseline on the MuJoCo plant (thesis 6.2): after an impulse on the
// payload at hover (scenarios/hover_impulse.yaml, 6.2.2) the estimate converges — with the
// accelerometer within 1·T_l (the aim; the thesis took 1.5·T_l), without it slower; in
// steady wind the force estimate recovers the drag, and an attitude offset is recovered as its
// equivalent force.
#include "slung/control/observed_controller.hpp"
#include "slung/sim/controller_factory.hpp"
#include "slung/sim/runner.hpp"
#include "slung/sim/scenario_yaml.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

namespace {

using namespace slung;

sim::ScenarioFile impulseScenario() {
  sim::ScenarioFile f = sim::loadScenario(std::string(SLUNG_SOURCE_DIR) + "/scenarios/hover_impulse.yaml");
  f.scenario.observe = true;  // the filter beside se3
  f.scenario.duration = 12.0;  // kick at 3 s, ~4.5 periods after
  return f;
}

TEST(SimImpulse, WithTheAccelerometerTheEstimateConvergesWithinOnePeriod) {
  const sim::ScenarioFile f = impulseScenario();
  auto c = sim::makeController(f.scenario.controller, sim::contextFor(f));
  const sim::Result r = sim::runScenario(f.scenario, *c);
  ASSERT_TRUE(r.metrics.est_converge_time.has_value());
  std::printf("hover_impulse + se3 + filter: est_err mean %.4f max %.4f rad, converged in %.2f T_l\n",
              *r.metrics.est_err_mean, *r.metrics.est_err_max, *r.metrics.est_converge_time);
  EXPECT_GT(r.metrics.swing_max, 0.2);  // the kick did swing the payload
  EXPECT_LT(*r.metrics.est_converge_time, 1.0);
  EXPECT_LT(*r.metrics.est_err_mean, 0.03);
  // The kick at 3 s is found within about 0.2 s (the error peaks then: the swing grew unseen);
  // from half a second after it the fitted jump holds the error low, with no overshoot.
  double peak_after_kick = 0.0, max_from_half_second = 0.0;
  for (const auto& row : r.log) {
    const double e = std::hypot(row.est_phi_l - row.phi_l, row.est_theta_l - row.theta_l);
    if (row.t >= 3.0) peak_after_kick = std::max(peak_after_kick, e);
    if (row.t >= 3.5) max_from_half_second = std::max(max_from_half_second, e);
  }
  std::printf("error after the kick: peak %.3f rad, from 0.5 s on %.3f rad\n", peak_after_kick, max_from_half_second);
  EXPECT_LT(peak_after_kick, 0.8 * r.metrics.swing_max);
  EXPECT_LT(max_from_half_second, 0.25 * r.metrics.swing_max);
}

TEST(SimImpulse, WithoutTheAccelerometerItIsSlower) {
  sim::ScenarioFile f = impulseScenario();
  f.scenario.sensors.accelerometer.enabled = false;
  auto c = sim::makeController(f.scenario.controller, sim::contextFor(f));
  const sim::Result r = sim::runScenario(f.scenario, *c);
  ASSERT_TRUE(r.metrics.est_err_mean.has_value());
  std::printf("hover_impulse, position + attitude only: est_err mean %.4f max %.4f rad, converged in %s T_l\n",
              *r.metrics.est_err_mean, *r.metrics.est_err_max,
              r.metrics.est_converge_time ? std::to_string(*r.metrics.est_converge_time).c_str() : "never");
  EXPECT_LT(*r.metrics.est_err_mean, 0.07);
  EXPECT_LT(*r.metrics.est_err_max, 1.05 * r.metrics.swing_max);
  // Slower but it still converges before the run ends.
  ASSERT_TRUE(r.metrics.est_converge_time.has_value());
  EXPECT_GT(*r.metrics.est_converge_time, 1.5);
}

TEST(SimImpulse, FromMotionCaptureAloneItConvergesWithinOnePeriod) {
  // Position at 100 Hz / 1 mm, attitude, no accelerometer: the kick shows in the fixes in time.
  sim::ScenarioFile f = sim::loadScenario(std::string(SLUNG_SOURCE_DIR) + "/scenarios/estimator_impulse_mocap.yaml");
  f.scenario.duration = 10.0;
  auto c = sim::makeController(f.scenario.controller, sim::contextFor(f));
  const sim::Result r = sim::runScenario(f.scenario, *c);
  ASSERT_TRUE(r.metrics.est_converge_time.has_value());
  std::printf("estimator_impulse_mocap: est_err mean %.4f rad, converged in %.2f T_l\n",
              *r.metrics.est_err_mean, *r.metrics.est_converge_time);
  EXPECT_GT(r.metrics.swing_max, 0.2);
  EXPECT_LT(*r.metrics.est_converge_time, 1.0);
}

/// Hovers `duration` s with the filter beside se3 and returns the filter's total force estimate [N]
/// (f̂ and the attitude offset's force at the heading: at one heading only their sum is seen).
Eigen::Vector3d hoverForceEstimate(const sim::Scenario& base, double duration,
                                   Eigen::Vector2d* offset_reading = nullptr) {
  sim::Scenario s = base;
  s.forces.clear();
  s.duration = duration;
  auto ctx = sim::contextFor(s, "");
  ctx.observe = true;
  auto c = sim::makeController("se3", ctx);
  sim::runScenario(s, *c);
  const auto& obs = dynamic_cast<const control::ObservedController&>(*c);
  if (offset_reading) *offset_reading = obs.estimator().equivalentAttitudeOffset();
  return obs.estimator().totalForce();  // at one heading the wind and an offset are one force
}

TEST(SimDisturbance, RecoversASteadyWindForce) {
  sim::Scenario s = impulseScenario().scenario;
  s.wind.mean = Eigen::Vector3d(5.0, 0.0, 0.0);
  const Eigen::Vector3d f = hoverForceEstimate(s, 20.0);
  // Drag at hover: UAV c·|w|·w plus the payload sphere's ½ρC_dA·|w|·w.
  const double area = M_PI * s.plant.payload_radius * s.plant.payload_radius;
  const double drag = (s.plant.uav_drag_coeff + 0.5 * s.plant.air_density * s.plant.payload_drag_coeff * area) * 25.0;
  std::printf("wind 5 m/s: force estimate (%.3f, %.3f, %.3f) N, drag %.3f N\n", f.x(), f.y(), f.z(), drag);
  EXPECT_NEAR(f.x(), drag, 0.15 * drag);
  EXPECT_NEAR(f.y(), 0.0, 0.1);
}

// The flight controller flies on its attitude estimate, the true attitude rotated by the offset
// (sim/src/runner.cpp): with +0.04 rad of pitch offset it reads θ_true + 0.04, so it holds the
// commanded pitch at θ_true = θ_d − 0.04 and the thrust leans back by 0.04 rad — to the filter a
// force −M_t·g·0.04 along x, which equivalentAttitudeOffset() reads back as +0.04 (the sign
// matters: a flight controller flying on −0.04 pushes the other way).
TEST(SimDisturbance, RecoversAnAttitudeOffsetAsItsEquivalentForce) {
  for (const double offset_pitch : {0.04, -0.04}) {
    SCOPED_TRACE(offset_pitch);
    sim::Scenario s = impulseScenario().scenario;
    s.sensors.attitude_offset = Eigen::Vector3d(0.0, offset_pitch, 0.0);  // (φ, θ, ψ): pitch mis-mounted
    Eigen::Vector2d offset;  // (θ, φ)
    const Eigen::Vector3d f = hoverForceEstimate(s, 20.0, &offset);
    std::printf("attitude offset (θ, φ) = (%.2f, 0): read as (%.4f, %.4f) rad, force x %.3f N\n",
                offset_pitch, offset(0), offset(1), f.x());
    EXPECT_NEAR(offset(0), offset_pitch, 0.008);
    EXPECT_NEAR(offset(1), 0.0, 0.008);
  }
}

}  // namespace
