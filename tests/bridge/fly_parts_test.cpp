// The bridge's small parts: newton → normalised thrust and back, the hover-throttle estimate,
// the clock mapping, and the vehicle-file sections' errors.
#include "slung/bridge/fly.hpp"
#include "slung/bridge/fly_settings.hpp"
#include "slung/bridge/thrust_model.hpp"
#include "slung/bridge/time_sync.hpp"
#include "slung/io/yaml_reader.hpp"
#include "temp_file.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>

namespace slung::bridge {
namespace {

TEST(ThrustModel, HoverForceGivesTheHoverThrottleAndTheCurveInverts) {
  for (const double k : {0.0, 0.3, 1.0}) {
    ThrustModelSettings s;
    s.hover_throttle = 0.6;
    s.curve = k;
    ThrustModel m(s, 24.5);
    EXPECT_NEAR(m.normalised(24.5), 0.6, 1e-12) << "k " << k;
    for (double u = 0.1; u < 0.9; u += 0.1) EXPECT_NEAR(m.normalised(m.force(u)), u, 1e-9) << "k " << k;
    EXPECT_EQ(m.normalised(1e6), s.max);
    EXPECT_EQ(m.normalised(-5.0), s.min);
    EXPECT_NEAR(m.normalised(std::nan("")), 0.6, 1e-12);
  }
}

TEST(ThrustModel, BadSettingsNameTheField) {
  ThrustModelSettings s;
  s.hover_throttle = 1.2;
  EXPECT_NE(joinMessages(validate(s)).find("hover_throttle = 1.2"), std::string::npos);
  s = {};
  s.max = s.min;
  EXPECT_NE(joinMessages(validate(s)).find("max = "), std::string::npos);
  EXPECT_THROW(ThrustModel(s, 10.0), std::invalid_argument);
}

TEST(ThrustModel, AngleBoostCompensationUndoesArduCoptersBoost) {
  // ArduCopter's boost as its documentation states it: the throttle over cos(roll)·cos(pitch).
  const auto boosted = [](double u, double roll, double pitch) { return u / (std::cos(roll) * std::cos(pitch)); };
  for (const double roll : {0.0, 0.2, -0.35}) {
    for (const double pitch : {0.0, 0.3}) {
      const double u = angleBoostCompensated(0.6, roll, pitch, 0.05, 1.0);
      EXPECT_NEAR(boosted(u, roll, pitch), 0.6, 1e-12) << roll << " " << pitch;
    }
  }
  EXPECT_LT(angleBoostCompensated(0.6, 0.3, 0.0, 0.05, 1.0), 0.6);  // not the identity
  EXPECT_EQ(angleBoostCompensated(0.06, 1.2, 1.2, 0.05, 1.0), 0.05);  // within the clamp
}

TEST(HoverThrottleEstimator, ConvergesToTheTrueHoverThrottle) {
  // The vehicle really hovers at 0.55 while the file says 0.65: the commanded 0.65 accelerates
  // it upwards; the estimate must find 0.55 from the acceleration.
  ThrustModelSettings s;
  s.hover_throttle = 0.65;
  ThrustModel m(s, 24.5);
  HoverThrottleEstimator e(m);
  const double g = 9.81, truth = 0.55;
  for (int i = 0; i < 3000; ++i) {
    const double u = m.hoverThrottle();  // what the controller would send to hover
    const double a_z = g * (u / truth - 1.0);
    e.update(u, 1.0, a_z, g, 0.01);
  }
  EXPECT_NEAR(m.hoverThrottle(), truth, 0.005);
  EXPECT_GT(e.samplesUsed(), 2000);
  EXPECT_FALSE(e.update(0.6, 1.0, 5.0, g, 0.01)) << "accelerating hard: not a hover sample";
  EXPECT_FALSE(e.update(0.6, std::cos(0.8), 0.0, g, 0.01)) << "tilted: not a hover sample";
}

TEST(TimeSync, StampsGiveTheLeastDelayedOffsetAndTimesyncWins) {
  TimeSync ts;
  EXPECT_FALSE(ts.valid());
  ts.addStamp(100.0, 5.03);  // 30 ms late
  ts.addStamp(100.1, 5.11);  // 10 ms late: better
  ts.addStamp(100.2, 5.25);
  EXPECT_EQ(ts.source(), TimeSync::Source::Stamps);
  EXPECT_NEAR(ts.offset(), 5.11 - 100.1, 1e-12);
  // TIMESYNC: request sent at 6.000 s, answered with 101.0 s, back at 6.004 s.
  ts.addTimesync(101'000'000'000, 6'000'000'000, 6.004);
  EXPECT_EQ(ts.source(), TimeSync::Source::Timesync);
  EXPECT_NEAR(ts.offset(), 6.002 - 101.0, 1e-9);
  EXPECT_NEAR(ts.toLocal(101.0), 6.002, 1e-9);
  ts.addTimesync(102'000'000'000, 7'000'000'000, 7.050);  // a slower exchange does not replace it
  EXPECT_NEAR(ts.offset(), 6.002 - 101.0, 1e-9);
  ts.addStamp(3.0, 8.0);  // the autopilot rebooted: start over
  EXPECT_EQ(ts.source(), TimeSync::Source::Stamps);
  EXPECT_NEAR(ts.offset(), 5.0, 1e-12);
}

const char* kVehicle = R"(vehicle:
  uav_mass: 2.0
  payload_mass: 0.5
  cable_length: 1.0
  payload_drag: 0.0
  gravity: 9.81
  rotor_count: 4
  rotor_max_thrust: 9.5
  pitch: {gain: 1.0, time_constant: 0.15}
  roll: {gain: 1.0, time_constant: 0.15}
  yaw: {gain: 1.0, time_constant: 0.15}
)";

TEST(FlySettings, ReadsTheSectionsAndRejectsBadValuesAtTheirLine) {
  const test::TempFile ok("vehicle.yaml", std::string(kVehicle) +
      "autopilot:\n  type: ardupilot\n  position_timeout: 0.3\nthrust_model:\n  hover_throttle: 0.4\n");
  const VehicleFileBridge b = loadBridgeSettings(ok.path());
  EXPECT_EQ(b.autopilot.type, AutopilotType::ArduPilot);
  EXPECT_EQ(b.autopilot.mode, OffboardMode::GuidedNoGps);
  EXPECT_EQ(b.autopilot.position_timeout, 0.3);
  EXPECT_EQ(b.thrust.hover_throttle, 0.4);

  const test::TempFile bad("vehicle.yaml", std::string(kVehicle) +
      "autopilot:\n  type: px4\n  attitude_timeout: 9\nthrust_model:\n  hover_throttle: 0.4\n");
  try {
    loadBridgeSettings(bad.path());
    FAIL() << "accepted attitude_timeout 9";
  } catch (const io::YamlError& e) {
    EXPECT_EQ(e.line(), 14) << e.what();
    EXPECT_NE(std::string(e.what()).find("attitude_timeout = 9 is out of range"), std::string::npos) << e.what();
  }

  const test::TempFile wrong("vehicle.yaml", std::string(kVehicle) +
      "autopilot:\n  type: px5\nthrust_model:\n  hover_throttle: 0.4\n");
  try {
    loadBridgeSettings(wrong.path());
    FAIL() << "accepted type px5";
  } catch (const io::YamlError& e) {
    EXPECT_NE(std::string(e.what()).find("'px5' is not allowed: use px4, ardupilot"), std::string::npos) << e.what();
  }
}

TEST(FlySettings, ModesAndNames) {
  EXPECT_TRUE(isMode(AutopilotType::Px4, OffboardMode::Offboard, 6u << 16));
  EXPECT_FALSE(isMode(AutopilotType::Px4, OffboardMode::Offboard, 3u << 16));
  EXPECT_EQ(modeName(AutopilotType::Px4, (4u << 16) | (3u << 24)), "AUTO.LOITER");
  EXPECT_TRUE(isMode(AutopilotType::ArduPilot, OffboardMode::GuidedNoGps, 20));
  EXPECT_EQ(modeName(AutopilotType::ArduPilot, 5), "LOITER");
}

TEST(Mission, PointsAndErrors) {
  const test::TempFile ok("mission.yaml", "points:\n  - {t: 0, position: [0, 0, 2]}\n  - {t: 3, position: [5, 0, 2], yaw: 1}\n");
  const auto wps = loadMission(ok.path());
  ASSERT_EQ(wps.size(), 2u);
  EXPECT_EQ(wps[1].position.x(), 5.0);
  EXPECT_EQ(wps[1].yaw, 1.0);
  const test::TempFile bad("mission.yaml", "points:\n  - {t: 2, position: [0, 0, 2]}\n  - {t: 1, position: [5, 0, 2]}\n");
  try {
    loadMission(bad.path());
    FAIL();
  } catch (const io::YamlError& e) {
    EXPECT_EQ(e.line(), 3) << e.what();
  }
}

}  // namespace
}  // namespace slung::bridge
