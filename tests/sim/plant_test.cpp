// The MuJoCo plant on its own and in closed loop with the test-local controllers: hover at rest,
// free-swing period against the model, slack/taut cable, determinism.
#include "slung/control/se3_controller.hpp"
#include "slung/model/helpers.hpp"
#include "slung/sim/mjcf.hpp"
#include "slung/sim/plant.hpp"
#include "slung/sim/runner.hpp"
#include "test_controllers.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>
#include <vector>

namespace slung::sim {
namespace {

Scenario quietHover(double duration) {
  Scenario s;
  s.name = "hover";
  s.syncPlantWithVehicle();
  s.duration = duration;
  s.reference = Reference::fromWaypoints({{0.0, Eigen::Vector3d(0, 0, 3), 0.0}});
  return s;
}

TEST(Plant, RestsInHoverWithHoverThrust) {
  // Open-loop hover: level attitude, exactly the weight as thrust. Nothing should move.
  Scenario s = quietHover(3.0);
  testing::OpenLoop ctrl({0, 0, 0, s.vehicle.hoverThrust()});
  const Result r = runScenario(s, ctrl);
  const LogRow& last = r.log.back();
  EXPECT_NEAR(last.z, 3.0, 0.02);
  EXPECT_NEAR(last.x, 0.0, 1e-3);
  EXPECT_NEAR(last.y, 0.0, 1e-3);
  EXPECT_LT(std::hypot(last.phi_l, last.theta_l), 1e-3);
  EXPECT_EQ(last.cable_taut, 1.0);
  // Tension carries the payload's weight.
  EXPECT_NEAR(last.cable_tension, s.vehicle.payload_mass * s.vehicle.gravity, 0.05);
  EXPECT_EQ(r.physics_warnings, 0);
}

TEST(Plant, BaselineHoversWithThePayloadAtRest) {
  // Noise-free sensors (latency and rates as default): the plant and the inner loop alone must
  // not excite the swing. (With 1 cm GPS noise the baseline itself stirs it to ~0.1 rad.)
  Scenario s = quietHover(8.0);
  s.sensors.position.noise_std = 0.0;
  s.sensors.attitude.noise_std = 0.0;
  control::Se3Controller ctrl(s.vehicle);
  const Result r = runScenario(s, ctrl);
  for (const auto& row : r.log) {
    if (row.t < 3.0) continue;
    ASSERT_LT(std::hypot(row.x, row.y), 0.01) << "t = " << row.t;
    ASSERT_NEAR(row.z, 3.0, 0.01) << "t = " << row.t;
    ASSERT_LT(std::hypot(row.phi_l, row.theta_l), 0.005) << "t = " << row.t;
  }
  EXPECT_EQ(r.metrics.nan_commands, 0);
}

double freeSwingPeriod(double attach_offset) {
  Scenario s = quietHover(6.0);
  s.plant.cable_attach_offset = attach_offset;
  s.initial_payload_angles = {0.0, 0.05};
  testing::OpenLoop ctrl({0, 0, 0, s.vehicle.hoverThrust()});
  const Result r = runScenario(s, ctrl);
  // Upward zero crossings of θ_l, interpolated.
  std::vector<double> crossings;
  for (std::size_t i = 1; i < r.log.size(); ++i) {
    const double a = r.log[i - 1].theta_l, b = r.log[i].theta_l;
    if (a < 0.0 && b >= 0.0) crossings.push_back(r.log[i - 1].t + (r.log[i].t - r.log[i - 1].t) * a / (a - b));
  }
  EXPECT_GE(crossings.size(), 3u);
  if (crossings.size() < 2) return 0.0;
  return (crossings.back() - crossings.front()) / static_cast<double>(crossings.size() - 1);
}

TEST(Plant, FreeSwingHasTheModelsPeriod) {
  // Level attitude and hover thrust leave the UAV free horizontally: the swing frequency is
  // ω² = M_t·g/(m_uav·l) (docs/conventions.md), not the plain pendulum's.
  const model::VehicleParams v;
  const double expected = 2.0 * M_PI / model::swingFrequency(v);  // 1.794 s
  // Hook at the centre of mass: the model's assumption, so the periods agree closely.
  const double at_com = freeSwingPeriod(0.0);
  EXPECT_NEAR(at_com, expected, 0.005 * expected) << "measured " << at_com << " s, model " << expected << " s";
  // Hook 3 cm below (the default): the cable's torque on the UAV, held by a finite-stiffness
  // attitude loop, lengthens the period by ~2.5 % — still within a few percent of the model.
  const double hook = freeSwingPeriod(PlantParams{}.cable_attach_offset);
  EXPECT_NEAR(hook, expected, 0.035 * expected) << "measured " << hook << " s, model " << expected << " s";
  // And clearly not the fixed-pivot pendulum (2.006 s): the plant couples UAV and payload.
  EXPECT_GT(std::abs(at_com - model::pendulumPeriod(v)), 0.1);
}

TEST(Plant, CableGoesSlackAndTautAgain) {
  Scenario s = quietHover(4.0);
  ScriptedForce throw_up;
  throw_up.kind = ScriptedForce::Kind::Impulse;
  throw_up.start = 1.0;
  throw_up.duration = 0.02;
  throw_up.value = {0.0, 0.0, 2.0};  // 2 N·s up: the 0.5 kg payload leaves at ~4 m/s
  s.forces.push_back(throw_up);
  control::Se3Controller ctrl(s.vehicle);
  const Result r = runScenario(s, ctrl);
  double slack_from = -1.0, taut_again = -1.0, min_distance = 10.0;
  for (const auto& row : r.log) {
    const double d = std::sqrt(std::pow(row.payload_x - row.x, 2) + std::pow(row.payload_y - row.y, 2) +
                               std::pow(row.payload_z - row.z, 2));
    min_distance = std::min(min_distance, d);
    if (row.t > 1.0 && slack_from < 0 && row.cable_taut == 0.0) slack_from = row.t;
    if (slack_from > 0 && taut_again < 0 && row.cable_taut == 1.0) taut_again = row.t;
  }
  ASSERT_GT(slack_from, 0.0) << "the cable never went slack";
  ASSERT_GT(taut_again, slack_from) << "the cable never became taut again";
  EXPECT_LT(min_distance, 0.6) << "payload rose well above its hanging point";
  EXPECT_GT(taut_again - slack_from, 0.3);
  // Snaps taut: the constraint holds the length afterwards (stiff limit, < 1 cm stretch).
  const LogRow& last = r.log.back();
  const double d_end = std::sqrt(std::pow(last.payload_x - last.x, 2) + std::pow(last.payload_y - last.y, 2) +
                                 std::pow(last.payload_z - last.z, 2));
  EXPECT_NEAR(d_end, s.plant.cable_length + s.plant.cable_attach_offset, 0.01);
  EXPECT_EQ(r.metrics.nan_commands, 0);
}

TEST(Plant, SameSeedSameLogOtherSeedOtherLog) {
  auto run = [](std::uint64_t seed) {
    Scenario s = quietHover(2.0);
    s.seed = seed;
    s.wind.mean = {1.0, 0.0, 0.0};
    s.wind.gust_std = {0.5, 0.5, 0.2};
    s.sensors.position.dropout_probability = 0.1;
    control::Se3Controller ctrl(s.vehicle);
    std::ostringstream csv;
    writeLogCsv(csv, runScenario(s, ctrl).log);
    return csv.str();
  };
  const std::string a = run(7), b = run(7), c = run(8);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
}

TEST(Plant, MultiSegmentRopeHangsAtFullLength) {
  Scenario s = quietHover(2.0);
  s.plant.cable_segments = 5;
  testing::OpenLoop ctrl({0, 0, 0, (s.plant.uav_mass + s.plant.suspendedMass()) * s.plant.gravity});
  const Result r = runScenario(s, ctrl);
  const LogRow& last = r.log.back();
  // Five limits in series stretch a little more than one (< 2 cm in all).
  EXPECT_NEAR(last.z - last.payload_z, s.plant.cable_length + s.plant.cable_attach_offset, 0.02);
  EXPECT_NEAR(last.z, 3.0, 0.05);
}

TEST(Plant, MjcfIsGeneratedFromTheParameters) {
  PlantParams p;
  p.cable_length = 2.5;
  p.payload_mass = 0.7;
  const std::string xml = buildMjcf(p);
  EXPECT_NE(xml.find("range=\"0 2.5\""), std::string::npos);
  EXPECT_NE(xml.find("mass=\"0.69999999999999996\""), std::string::npos);
  Plant plant(p);
  EXPECT_NEAR(plant.truth().uav_position.z() - plant.truth().payload_position.z(), 2.5 + p.cable_attach_offset, 1e-9);
}

TEST(Plant, RejectsBadParameters) {
  PlantParams p;
  p.cable_length = -1.0;
  try {
    Plant plant(p);
    FAIL() << "accepted a negative cable length";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("cable_length"));
    EXPECT_THAT(e.what(), ::testing::HasSubstr("-1"));
  }
}

}  // namespace
}  // namespace slung::sim
