// SE(3) baseline ticks without a plant: initialisation, bad input, limits, no allocation.
#include "slung/control/se3_controller.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

#include "alloc_counter.hpp"
#include "slung/model/attitude.hpp"

namespace slung::control {
namespace {

using ::testing::HasSubstr;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

Measurement at(double t, const Eigen::Vector3d& p, const Eigen::Vector3d& att = {0, 0, 0}) {
  Measurement m;
  m.t = t;
  m.position = p;
  m.attitude = att;
  return m;
}

bool finite(const Command& c) {
  return std::isfinite(c.roll) && std::isfinite(c.pitch) && std::isfinite(c.yaw) &&
         std::isfinite(c.thrust);
}

TEST(Se3Controller, BeforeAnyWaypointItHoldsTheFirstMeasuredPosition) {
  const model::VehicleParams vehicle;
  Se3Controller c(vehicle);
  EXPECT_EQ(c.name(), "se3");
  const Eigen::Vector3d p0(1, -2, 3);
  for (int k = 0; k < 50; ++k) {
    const Output out = c.update(at(0.01 * k, p0, {0, 0, 0.4}));
    EXPECT_EQ(out.status, Status::NotInitialised);
    EXPECT_EQ(out.reference_position, p0);
    EXPECT_NEAR(out.command.roll, 0.0, 1e-12);
    EXPECT_NEAR(out.command.pitch, 0.0, 1e-12);
    EXPECT_NEAR(out.command.yaw, 0.4, 1e-12);  // keeps the measured heading
    EXPECT_NEAR(out.command.thrust, vehicle.hoverThrust(), 1e-9);
  }
  // Displaced from the hold point: it pushes back towards it.
  const Output out = c.update(at(0.5, p0 + Eigen::Vector3d(0.5, 0, 0), {0, 0, 0}));
  EXPECT_LT(out.command.pitch, 0.0);  // −x correction is negative pitch at ψ = 0
}

TEST(Se3Controller, WithoutAnyPositionFixItCommandsLevelHover) {
  const model::VehicleParams vehicle;
  Se3Controller c(vehicle);
  Measurement m = at(0.0, {0, 0, 1});
  m.position_valid = false;
  const Output out = c.update(m);
  EXPECT_EQ(out.status, Status::NotInitialised);
  EXPECT_EQ(out.command.roll, 0.0);
  EXPECT_EQ(out.command.pitch, 0.0);
  EXPECT_NEAR(out.command.thrust, vehicle.hoverThrust(), 1e-9);
}

TEST(Se3Controller, NaNMeasurementGivesAFiniteCommandAndBadMeasurement) {
  Se3Controller c(model::VehicleParams{});
  c.update(at(0.0, {0, 0, 2}));
  const std::vector<Waypoint> wps = {{1.0, Eigen::Vector3d(3, 0, 2), 0.0}};
  ASSERT_TRUE(c.setWaypoints(wps));
  for (int k = 1; k <= 60; ++k) c.update(at(0.01 * k, {0, 0, 2}));
  const Eigen::Vector3d v_before = c.estimatedVelocity();

  const Output a = c.update(at(0.61, {kNaN, 0, 2}));
  EXPECT_EQ(a.status, Status::BadMeasurement);
  EXPECT_TRUE(finite(a.command));
  EXPECT_TRUE(c.estimatedPosition().allFinite());
  EXPECT_TRUE(c.estimatedVelocity().allFinite());
  EXPECT_LT((c.estimatedVelocity() - v_before).norm(), 0.2);  // propagated, not reset

  const Output b = c.update(at(0.62, {0, 0, 2}, {kNaN, 0, 0}));
  EXPECT_EQ(b.status, Status::BadMeasurement);
  EXPECT_TRUE(finite(b.command));

  // A NaN time stamp: the last command is repeated...
  const Output last = c.update(at(0.63, {0, 0, 2}));
  EXPECT_EQ(last.status, Status::Ok);
  const Output d = c.update(at(kNaN, {0, 0, 2}));
  EXPECT_EQ(d.status, Status::BadMeasurement);
  EXPECT_EQ(d.command.pitch, last.command.pitch);
  EXPECT_EQ(d.command.thrust, last.command.thrust);
  // ... for bad_measurement_hold_ticks ticks, then it levels out.
  Output e;
  for (int k = 0; k < c.settings().bad_measurement_hold_ticks + 1; ++k)
    e = c.update(at(kNaN, {kNaN, kNaN, kNaN}, {kNaN, kNaN, kNaN}));
  EXPECT_EQ(e.status, Status::BadMeasurement);
  EXPECT_EQ(e.command.roll, 0.0);
  EXPECT_EQ(e.command.pitch, 0.0);
  EXPECT_NEAR(e.command.thrust, model::VehicleParams{}.hoverThrust(), 1e-9);
  // Time going backwards is a bad measurement too; good data afterwards recovers.
  EXPECT_EQ(c.update(at(0.5, {0, 0, 2})).status, Status::BadMeasurement);
  EXPECT_EQ(c.update(at(0.64, {0, 0, 2})).status, Status::Ok);
}

TEST(Se3Controller, MissingFixesAreNormalPredictionOnly) {
  Se3Controller c(model::VehicleParams{});
  c.update(at(0.0, {0, 0, 2}));
  const std::vector<Waypoint> wps = {{0.01, Eigen::Vector3d(0, 0, 2), 0.0}};
  ASSERT_TRUE(c.setWaypoints(wps));
  Measurement m = at(0.01, {0, 0, 2});
  m.position_valid = false;
  m.attitude_valid = false;
  EXPECT_EQ(c.update(m).status, Status::Ok);
}

TEST(Se3Controller, CommandStaysInsideTheTiltConeAndThrustLimits) {
  Se3Settings p;
  p.tilt_max = 0.3;
  p.thrust_max = 30.0;
  Se3Controller c(model::VehicleParams{}, p);
  c.update(at(0.0, {0, 0, 2}));
  // Far away and far too soon: everything saturates.
  const std::vector<Waypoint> wps = {{0.01, Eigen::Vector3d(100, -50, 40), 0.0}};
  ASSERT_TRUE(c.setWaypoints(wps));
  double max_tilt = 0.0, max_thrust = 0.0, min_thrust = 1e9;
  for (int k = 1; k <= 300; ++k) {
    // The vehicle does not move (a stuck plant): errors grow, the command must stay bounded.
    const Output out = c.update(at(0.01 * k, {0, 0, 2}));
    ASSERT_TRUE(finite(out.command));
    const Eigen::Vector3d b3 =
        model::thrustDirection(Eigen::Vector3d{out.command.roll, out.command.pitch, out.command.yaw});
    max_tilt = std::max(max_tilt, std::acos(std::clamp(b3.z(), -1.0, 1.0)));
    max_thrust = std::max(max_thrust, out.command.thrust);
    min_thrust = std::min(min_thrust, out.command.thrust);
  }
  EXPECT_LE(max_tilt, 0.3 + 1e-9);
  EXPECT_GT(max_tilt, 0.29);  // the limit is reached
  EXPECT_LE(max_thrust, 30.0);
  EXPECT_GE(min_thrust, p.thrust_min);
}

TEST(Se3Controller, SetWaypointsRejectsThePastRelativeToTheLastMeasurement) {
  Se3Controller c(model::VehicleParams{});
  c.update(at(10.0, {0, 0, 2}));
  const std::vector<Waypoint> past = {{9.5, Eigen::Vector3d(1, 0, 2), 0.0}};
  EXPECT_FALSE(c.setWaypoints(past));
  EXPECT_THAT(c.lastError(), HasSubstr("waypoint 0: t = 9.5 s is in the past (current time 10 s)"));
  // Old reference (hold) kept.
  EXPECT_EQ(c.update(at(10.01, {0, 0, 2})).status, Status::NotInitialised);
  const std::vector<Waypoint> ok = {{11.0, Eigen::Vector3d(1, 0, 2), 0.0}};
  EXPECT_TRUE(c.setWaypoints(ok));
  EXPECT_EQ(c.lastError(), "");
  EXPECT_EQ(c.update(at(10.02, {0, 0, 2})).status, Status::Ok);
}

TEST(Se3Controller, RejectsBadParametersNamingFieldValueAndRange) {
  const model::VehicleParams vehicle;  // hover thrust 24.525 N
  auto message = [&](Se3Settings p) {
    try {
      Se3Controller c(vehicle, p);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no exception");
  };
  Se3Settings p;
  p.kv.y() = -1.0;
  EXPECT_THAT(message(p), HasSubstr("kv[1] = -1 is out of range: must be >= 0"));
  p = {};
  p.thrust_max = 20.0;
  EXPECT_THAT(message(p), HasSubstr("thrust_max = 20 is out of range: must be > hover thrust"));
  EXPECT_THAT(message(p), HasSubstr("24.525"));
  p = {};
  p.tilt_max = 2.0;
  EXPECT_THAT(message(p), HasSubstr("tilt_max = 2 is out of range: must be in (0, 1.4]"));
  p = {};
  p.reference.v_max = 0.0;
  EXPECT_THAT(message(p), HasSubstr("reference.v_max = 0"));
  p = {};
  p.estimator.position_std = kNaN;
  EXPECT_THAT(message(p), HasSubstr("estimator.position_std"));
  model::VehicleParams heavy;
  heavy.uav_mass = -2.0;
  EXPECT_THAT(joinMessages(validate(Se3Settings{}, heavy)), HasSubstr("vehicle.uav_mass = -2"));
  EXPECT_TRUE(validate(Se3Settings{}, vehicle).empty());
}

TEST(Se3Controller, UpdateAllocatesNothing) {
  Se3Controller c(model::VehicleParams{});
  const std::vector<Waypoint> wps = {{1.0, Eigen::Vector3d(5, 0, 2), 0.5},
                                     {3.0, Eigen::Vector3d(5, 5, 3), -0.5}};
  c.update(at(0.0, {0, 0, 2}));
  ASSERT_TRUE(c.setWaypoints(wps));
  std::size_t allocations = 0;
  {
    slung::test::AllocationScope scope;
    for (int k = 1; k <= 400; ++k) {
      Measurement m = at(0.01 * k, {0.01 * k, 0, 2}, {0.01, 0.02, 0.0});
      m.position_valid = k % 5 == 0;  // 20 Hz fixes
      if (k == 100) m.position.x() = kNaN;
      if (k == 200) m.t = kNaN;
      c.update(m);
    }
    allocations = scope.count();
  }
  EXPECT_EQ(allocations, 0u);
}

}  // namespace
}  // namespace slung::control
