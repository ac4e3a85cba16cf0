// The estimator: section: defaults when absent, every key read, errors name file, line and key.
#include "slung/io/estimator_yaml.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace {

using namespace slung;
using ::testing::HasSubstr;

io::YamlMap section(const std::string& text) {
  static std::vector<io::YamlFile> keep;  // the maps share the parsed document
  keep.push_back(io::YamlFile::parse(text, "test.yaml"));
  return keep.back().root().map("estimator");
}

TEST(EstimatorYaml, ShippedVehicleFileLoads) {
  const auto s = io::loadEstimatorSettings(std::string(SLUNG_SOURCE_DIR) + "/config/f450.yaml");
  EXPECT_DOUBLE_EQ(s.position_latency, 0.05);
  EXPECT_TRUE(s.estimate_force);
  EXPECT_DOUBLE_EQ(s.process_std(model::ix::DTHETA_L), 0.05);
  EXPECT_DOUBLE_EQ(s.process_std(model::ix::VX), 0.03);
}

TEST(EstimatorYaml, EveryKeyIsRead) {
  const auto s = io::readEstimatorSettings(section(
      "estimator:\n"
      "  process_std: [1,2,3,4,5,6,7,8,9,10,11,12]\n"
      "  position_std: [0.1, 0.2, 0.3]\n"
      "  attitude_std: [0.01, 0.02]\n"
      "  position_latency: 0.02\n"
      "  estimate_force: false\n"
      "  force_std: [1, 1, 1]\n"
      "  force_adapt_max_scale: 2.5\n"
      "  force_adapt_time: 4\n"
      "  estimate_attitude_bias: true\n"
      "  attitude_bias_std: [0.003, 0.004]\n"
      "  start_at_rest: false\n"
      "  at_rest_std: {velocity: 0.2, swing: 0.04, swing_rate: 0.3}\n"
      "  initial_std: {position: 2, swing: 0.5, velocity: 3, swing_rate: 4, attitude: 0.2, force: 5, attitude_bias: 0.1}\n"
      "  max_gap: 1.5\n"
      "  dt_reuse_tolerance: 0.0\n"
      "  discretization: euler\n"
      "  specific_force_std: [0.3, 0.4]\n"
      "  cable_tension_from_accelerometer: false\n"
      "  cable_tension_time_constant: 0.7\n"
      "  detect_kicks: false\n"
      "  kick_threshold: 5\n"
      "  kick_window: 0.3\n"
      "  kick_confirm: 0.2\n"
      "  hover_speed: 0.7\n"
      "  hover_velocity_scale: 0.5\n"
      "  hover_position_scale: 2\n"
      "  kick_holdoff: 1\n"));
  EXPECT_DOUBLE_EQ(s.process_std(11), 12.0);
  EXPECT_DOUBLE_EQ(s.position_std(2), 0.3);
  EXPECT_DOUBLE_EQ(s.attitude_std(1), 0.02);
  EXPECT_DOUBLE_EQ(s.position_latency, 0.02);
  EXPECT_FALSE(s.estimate_force);
  EXPECT_DOUBLE_EQ(s.force_adapt_max_scale, 2.5);
  EXPECT_DOUBLE_EQ(s.force_adapt_time, 4.0);
  EXPECT_TRUE(s.estimate_attitude_bias);
  EXPECT_DOUBLE_EQ(s.attitude_bias_std(1), 0.004);
  EXPECT_FALSE(s.start_at_rest);
  EXPECT_DOUBLE_EQ(s.at_rest_velocity_std, 0.2);
  EXPECT_DOUBLE_EQ(s.at_rest_swing_std, 0.04);
  EXPECT_DOUBLE_EQ(s.at_rest_swing_rate_std, 0.3);
  EXPECT_DOUBLE_EQ(s.initial_swing_rate_std, 4.0);
  EXPECT_DOUBLE_EQ(s.initial_attitude_bias_std, 0.1);
  EXPECT_DOUBLE_EQ(s.max_gap, 1.5);
  EXPECT_EQ(s.discretization, model::Discretization::Euler);
  EXPECT_DOUBLE_EQ(s.specific_force_std(0), 0.3);
  EXPECT_DOUBLE_EQ(s.specific_force_std(1), 0.4);
  EXPECT_FALSE(s.cable_tension_from_accelerometer);
  EXPECT_DOUBLE_EQ(s.cable_tension_time_constant, 0.7);
  EXPECT_FALSE(s.detect_kicks);
  EXPECT_DOUBLE_EQ(s.kick_threshold, 5.0);
  EXPECT_DOUBLE_EQ(s.kick_window, 0.3);
  EXPECT_DOUBLE_EQ(s.kick_confirm, 0.2);
  EXPECT_DOUBLE_EQ(s.hover_speed, 0.7);
  EXPECT_DOUBLE_EQ(s.hover_velocity_scale, 0.5);
  EXPECT_DOUBLE_EQ(s.hover_position_scale, 2.0);
  EXPECT_DOUBLE_EQ(s.kick_holdoff, 1.0);
}

TEST(EstimatorYaml, OverridesKeepTheBaseForAbsentKeys) {
  estimation::EstimatorSettings base;
  base.max_gap = 2.0;
  base.position_latency = 0.05;
  const auto s = io::readEstimatorSettings(section("estimator:\n  position_latency: 0.01\n"), base);
  EXPECT_DOUBLE_EQ(s.position_latency, 0.01);
  EXPECT_DOUBLE_EQ(s.max_gap, 2.0);
}

TEST(EstimatorYaml, ErrorsNameFileLineAndKey) {
  try {
    io::readEstimatorSettings(section("estimator:\n  max_gap: 0.5\n  position_std: [0.1, 0.2]\n"));
    FAIL();
  } catch (const io::YamlError& e) {
    EXPECT_THAT(e.what(), HasSubstr("test.yaml:3: estimator.position_std: expected 3 numbers, got 2"));
  }
  try {
    io::readEstimatorSettings(section("estimator:\n  attitude_std: [0.1, -0.2]\n"));
    FAIL();
  } catch (const io::YamlError& e) {
    EXPECT_THAT(e.what(), HasSubstr("test.yaml:2: estimator.attitude_std: attitude_std[1] = -0.2 is out of range"));
  }
  try {
    io::readEstimatorSettings(section("estimator:\n  initial_std: {swing: 0}\n"));
    FAIL();
  } catch (const io::YamlError& e) {
    EXPECT_THAT(e.what(), HasSubstr("estimator.initial_std.swing: initial_swing_std = 0 is out of range"));
  }
  try {
    io::readEstimatorSettings(section("estimator:\n  at_rest_std: {velocity: 0.1, swing: -0.05}\n"));
    FAIL();
  } catch (const io::YamlError& e) {
    EXPECT_THAT(e.what(), HasSubstr("estimator.at_rest_std.swing: at_rest_swing_std = -0.05 is out of range"));
  }
  EXPECT_THROW(io::readEstimatorSettings(section("estimator:\n  at_rest_std: {speed: 0.1}\n")), io::YamlError);
  try {
    io::readEstimatorSettings(section("estimator:\n  kick_threshold: -0.5\n"));
    FAIL();
  } catch (const io::YamlError& e) {
    EXPECT_THAT(e.what(), HasSubstr("test.yaml:2: estimator.kick_threshold: kick_threshold = -0.5 is out of range: must be > 0"));
  }
  EXPECT_THROW(io::readEstimatorSettings(section("estimator:\n  gain: 1\n")), io::YamlError);
  EXPECT_THROW(io::readEstimatorSettings(section("estimator:\n  discretization: rk4\n")), io::YamlError);
}

}  // namespace
