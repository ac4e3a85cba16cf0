// Two failures of the envelope sweep (docs/sweep.md), each flown as a scenario and held to the
// sweep's criterion: a timed move with a half turn on an attitude offset is on time (the filter's
// body-frame offset states), and a hover with a payload lighter than told on an attitude offset
// keeps its steady error below 5 cm (the time update tilts the thrust held, as the accelerometer
// model does). Both cases are the sweep's own (cases 136 and 287 of sweeps/envelope.yaml, seed
// 2024), without gusts.
#include "slung/sim/controller_factory.hpp"
#include "slung/sim/runner.hpp"
#include "slung/sim/scenario_yaml.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <string>

namespace slung::sim {
namespace {

const char* kHalfTurnOnOffset = R"(
name: half_turn_on_offset
vehicle: ../config/f450.yaml
controller: mpc
duration: 14
seed: 4242
initial: {at_rest: true}
reference:
  type: waypoints
  points:
    - {t: 0, position: [0, 0, 5], yaw: 0}
    - {t: 2, position: [0, 0, 5], yaw: 0}
    - {t: 8.72, position: [4.96, 0, 5], yaw: -3.02}
disturbances:
  wind: {speed: 3.3, direction: 0.66, gust_std: [0, 0, 0], gust_time_constant: 2}
sensors:
  position: {rate: 10, noise_std: 0.01, latency: 0.05}
  attitude: {rate: 100, noise_std: 0.005, offset: [-0.0327, 0.0391, 0]}
estimator: {position_std: [0.01, 0.01, 0.01], position_latency: 0.05}
cable_length: 2.76
payload_mass: 0.504
plant: {cable_length_scale: 1.21, payload_mass_scale: 0.844}
)";

const char* kHoverMassErrorOnOffset = R"(
name: hover_mass_error_on_offset
vehicle: ../config/f450.yaml
controller: mpc
duration: 25
seed: 4242
initial: {at_rest: true}
reference: {type: waypoints, points: [{t: 0, position: [0, 0, 5]}]}
disturbances:
  wind: {speed: 2.7, direction: 1.5, gust_std: [0, 0, 0], gust_time_constant: 2}
sensors:
  position: {rate: 10, noise_std: 0.01, latency: 0.05}
  attitude: {rate: 100, noise_std: 0.005, offset: [0.0313, 0.0414, 0]}
estimator: {position_std: [0.01, 0.01, 0.01], position_latency: 0.05}
cable_length: 2.35
payload_mass: 0.49
plant: {cable_length_scale: 0.92, payload_mass_scale: 0.545}
)";

// Case 239 (another seed): a payload 1.48x heavier than told on a cable 1.29x longer, a figure-8
// faster than the limits in 6.7 m/s of wind: the rotors' 38 N carry the 31 N it weighs with
// little to spare.
const char* kHeavyAtTheThrustLimit = R"(
name: heavy_at_the_thrust_limit
vehicle: ../config/f450.yaml
controller: mpc
duration: 20
seed: 475948
initial: {at_rest: true}
reference: {type: figure8, centre: [0, 0, 5], amplitude: [10, 5], laps: 2, ramp: 3, start: 2, period: 14.9005}
disturbances:
  wind: {speed: 6.67758, direction: -1.30375, gust_std: [0.376, 0.376, 0.188], gust_time_constant: 2}
sensors:
  position: {rate: 100, noise_std: 0.001, latency: 0}
  attitude: {rate: 100, noise_std: 0.005, offset: [-0.0067, -0.0499, 0]}
estimator: {position_std: [0.001, 0.001, 0.001], position_latency: 0}
cable_length: 2.40758
payload_mass: 0.791147
plant: {cable_length_scale: 1.28587, payload_mass_scale: 1.47888}
)";

/// force_std > 0 replaces the force's random walk [N/√s].
Result fly(const std::string& text, bool offset_states = true, double force_std = -1.0) {
  ScenarioFile f = parseScenario(text, "envelope_case", std::string(SLUNG_SOURCE_DIR) + "/scenarios");
  f.scenario.estimator.estimate_attitude_offset = offset_states;
  if (force_std > 0.0) f.scenario.estimator.force_std.setConstant(force_std);
  auto c = makeController(f.scenario.controller, contextFor(f));
  return runScenario(f.scenario, *c);
}

/// The sweep's on_time: the first tick after the leg starts (2 s) within 0.1 m of the waypoint,
/// less its time [s]; infinity when never.
double lateness(const Result& r, const Eigen::Vector3d& p, double t_wp) {
  for (const auto& row : r.log)
    if (row.t > 2.0 && (Eigen::Vector3d(row.x, row.y, row.z) - p).norm() <= 0.1) return row.t - t_wp;
  return std::numeric_limits<double>::infinity();
}

TEST(MpcEnvelope, AHalfTurnOnAnAttitudeOffsetArrivesOnTime) {
  // The offset the flight controller flies on turns with the UAV: after the half turn its force
  // in W has flipped (2·M_t·g·0.05 ≈ 2.7 N), which the world-frame force estimate alone learnt
  // at its random walk's pace while the swing estimate took the error (measured: 3.3 s late
  // at 0.05 N/√s). The offset states make the arrival independent of that pace: on time with
  // the default walk and with the slow one, late with the slow one and no offset states.
  const Eigen::Vector3d wp(4.96, 0.0, 5.0);
  const Result on = fly(kHalfTurnOnOffset, true);
  const Result slow = fly(kHalfTurnOnOffset, true, 0.05);
  const Result off = fly(kHalfTurnOnOffset, false, 0.05);
  const double late_on = lateness(on, wp, 8.72), late_slow = lateness(slow, wp, 8.72), late_off = lateness(off, wp, 8.72);
  std::printf("half turn on a 3 deg offset: %.2f s late with the offset states, %.2f s on a 0.05 N/sqrt(s) force walk, "
              "%.2f s on it without them\n", late_on, late_slow, late_off);
  EXPECT_LE(late_on, 0.5);  // docs/sweep.md on_time
  EXPECT_LE(late_slow, 0.5);
  EXPECT_GT(late_off, 1.0);  // the states are what makes the difference
  EXPECT_LE(on.metrics.swing_max, 0.35);
}

TEST(MpcEnvelope, AHoverWithALighterPayloadOnAnAttitudeOffsetHasNoSteadyError) {
  // 45 % lighter than told on a 3 deg offset (measured before the thrust term in the time
  // update: 6.2 cm, the filter's position drifting against its accelerometer model).
  const Result r = fly(kHoverMassErrorOnOffset);
  ASSERT_FALSE(r.log.empty());
  const double t_end = r.log.back().t;
  double sum = 0.0;
  int n = 0;
  for (const auto& row : r.log) {
    if (row.t < t_end - 10.0) continue;
    sum += std::sqrt(row.x * row.x + row.y * row.y + (row.z - 5.0) * (row.z - 5.0));
    ++n;
  }
  const double steady = sum / n;
  std::printf("hover, payload -45 %%, 3 deg offset: mean |p - target| over the last 10 s %.3f m\n", steady);
  EXPECT_LT(steady, 0.05);  // docs/sweep.md steady_error
}

TEST(MpcEnvelope, AHeavyPayloadAtTheThrustLimitHoldsItsAltitude) {
  // The rotors lift by the thrust's vertical component: with the plan's tilt kept at the thrust
  // limit this vehicle sank 0.9 m in 14 s (and into the ground later, on 2 of 6 seeds). The
  // command gives lift the priority (docs/mpc.md, "Command thrust").
  const Result r = fly(kHeavyAtTheThrustLimit);
  ASSERT_FALSE(r.log.empty());
  double z_min = 1e9, thrust_max = 0.0;
  for (const auto& row : r.log) {
    z_min = std::min(z_min, row.z);
    thrust_max = std::max(thrust_max, row.cmd_thrust);
  }
  std::printf("heavy payload at the thrust limit: lowest %.2f m of 5 m, peak command %.1f N\n", z_min, thrust_max);
  EXPECT_GT(z_min, 4.6);
  EXPECT_LE(thrust_max, 38.0);
  EXPECT_NEAR(thrust_max, 38.0, 1e-9);  // it is at the limit, or the test tests nothing
}

}  // namespace
}  // namespace slung::sim
