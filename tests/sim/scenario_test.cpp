// Scenario files: the shipped ones load, bad ones are rejected with file, line, key, value and
// what is allowed; the controller factory knows the baseline.
#include "slung/io/yaml_reader.hpp"
#include "slung/sim/controller_factory.hpp"
#include "slung/sim/plant.hpp"
#include "slung/sim/inner_loop.hpp"
#include "slung/sim/scenario_yaml.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <unistd.h>

namespace slung::sim {
namespace {

using ::testing::HasSubstr;
const std::string kScenarios = std::string(SLUNG_SOURCE_DIR) + "/scenarios";

std::string errorOf(const std::string& text) {
  try {
    parseScenario(text, "bad.yaml", kScenarios);
  } catch (const std::exception& e) {
    return e.what();
  }
  return "(accepted)";
}

TEST(Scenario, ShippedScenariosLoad) {
  for (const char* name : {"figure8", "hover_impulse", "forward_step", "step_30m", "long_cable_step"}) {
    SCOPED_TRACE(name);
    const ScenarioFile f = loadScenario(kScenarios + "/" + name + ".yaml");
    EXPECT_EQ(f.scenario.name, name);
    EXPECT_EQ(f.scenario.controller, "se3");
    EXPECT_NO_THROW(requireValid(f.scenario));
  }
  const ScenarioFile f8 = loadScenario(kScenarios + "/figure8.yaml");
  // The fixed figure-8: x = 10·sin(2πt/20), y = 5·sin(4πt/20) at constant height.
  EXPECT_NEAR(f8.scenario.reference.target(5.0).x(), 10.0, 1e-12);
  EXPECT_NEAR(f8.scenario.reference.target(2.5).y(), 5.0, 1e-12);
  EXPECT_NEAR(f8.scenario.reference.target(13.0).z(), 2.0, 1e-12);
  EXPECT_DOUBLE_EQ(f8.scenario.reference.lastChangeTime(), 40.0);
  const ScenarioFile lc = loadScenario(kScenarios + "/long_cable_step.yaml");
  EXPECT_DOUBLE_EQ(lc.scenario.plant.cable_length, 2.5);
  EXPECT_DOUBLE_EQ(lc.scenario.vehicle.cable_length, 2.5);
  ASSERT_TRUE(lc.scenario.initial_position.has_value());  // no preview: starts at `from`
  EXPECT_EQ(lc.scenario.reference.waypoints().size(), 1u);
}

TEST(Scenario, BadValueNamesFileLineKeyValueAndRange) {
  const std::string e = errorOf("vehicle: ../config/f450.yaml\nduration: -5\nreference: {type: figure8}\n");
  EXPECT_THAT(e, HasSubstr("bad.yaml:2"));
  EXPECT_THAT(e, HasSubstr("duration"));
  EXPECT_THAT(e, HasSubstr("-5"));
  EXPECT_THAT(e, HasSubstr("(0, 3600] s"));
}

TEST(Scenario, UnknownKeysTypesAndNamesAreRejected) {
  EXPECT_THAT(errorOf("vehicle: ../config/f450.yaml\nreference: {type: figure8}\nwind: 3\n"),
              HasSubstr("unknown key"));
  EXPECT_THAT(errorOf("vehicle: ../config/f450.yaml\nreference: {type: circle}\n"),
              HasSubstr("allowed are figure8, step, waypoints"));
  EXPECT_THAT(errorOf("vehicle: ../config/f450.yaml\ncontroller: pid\nreference: {type: figure8}\n"),
              HasSubstr("'pid' is not a controller: allowed are se3"));
  EXPECT_THAT(errorOf("vehicle: ../config/f450.yaml\nreference: {type: step, to: [1, 2]}\n"),
              HasSubstr("expected 3 numbers"));
  EXPECT_THAT(errorOf("vehicle: nowhere.yaml\nreference: {type: figure8}\n"), HasSubstr("does not exist"));
  EXPECT_THAT(errorOf("vehicle: ../config/f450.yaml\nreference:\n  type: waypoints\n  points:\n"
                      "    - {t: 2, position: [0, 0, 2]}\n    - {t: 1, position: [1, 0, 2]}\n"),
              HasSubstr("times must increase strictly"));
  EXPECT_THAT(errorOf("vehicle: ../config/f450.yaml\nreference: {type: figure8}\n"
                      "inner_loop: {rate: 300}\n"),
              HasSubstr("divisor"));
  EXPECT_THAT(errorOf("vehicle: ../config/f450.yaml\nreference: {type: figure8}\n"
                      "disturbances: {forces: [{type: impulse, time: 1}]}\n"),
              HasSubstr("impulse: is required"));
  EXPECT_THAT(errorOf("reference: {type: figure8}\npayload_mass: heavy\n"), HasSubstr("expected a number"));
}

TEST(Scenario, ParsesDisturbancesAndSensors) {
  const ScenarioFile f = parseScenario(
      "vehicle: ../config/f450.yaml\nreference: {type: step, from: [0, 0, 2], to: [5, 0, 2], time: 1}\n"
      "disturbances:\n  wind: {mean: [1, 0, 0], gust_std: [0.5, 0.5, 0.1], gust_time_constant: 3}\n"
      "  forces:\n    - {type: impulse, time: 2, impulse: [0.5, 0, 0], duration: 0.05}\n"
      "    - {type: step, target: uav, time: 3, force: [0, 1, 0], duration: 2}\n"
      "sensors:\n  position: {rate: 20, noise_std: 0.02, latency: 0.1, outages: [{from: 4, to: 5}]}\n"
      "  attitude: {offset: [0.01, -0.02, 0]}\n",
      "ok.yaml", kScenarios);
  const Scenario& s = f.scenario;
  EXPECT_DOUBLE_EQ(s.wind.mean.x(), 1.0);
  EXPECT_DOUBLE_EQ(s.wind.gust_time_constant, 3.0);
  ASSERT_EQ(s.forces.size(), 2u);
  EXPECT_EQ(s.forces[1].target, ScriptedForce::Target::Uav);
  // The impulse applied over its pulse is exactly the impulse, at any step size.
  Eigen::Vector3d total = Eigen::Vector3d::Zero();
  for (double t = 1.9; t < 2.2; t += 0.003) total += s.forces[0].forceOver(t, 0.003) * 0.003;
  EXPECT_NEAR(total.x(), 0.5, 1e-9);
  EXPECT_DOUBLE_EQ(s.sensors.position.rate_hz, 20.0);
  ASSERT_EQ(s.sensors.position.outages.size(), 1u);
  EXPECT_DOUBLE_EQ(s.sensors.attitude_offset.y(), -0.02);
  // Step: hold, then jump.
  EXPECT_DOUBLE_EQ(s.reference.target(0.99).x(), 0.0);
  EXPECT_DOUBLE_EQ(s.reference.target(1.5).x(), 5.0);
}

TEST(Scenario, WindBySpeedAndDirection) {
  const ScenarioFile f = parseScenario(
      "vehicle: ../config/f450.yaml\nreference: {type: figure8}\n"
      "disturbances: {wind: {speed: 4, direction: 1.0, gust_std: [0.5, 0.5, 0]}}\n",
      "ok.yaml", kScenarios);
  EXPECT_NEAR(f.scenario.wind.mean.x(), 4.0 * std::cos(1.0), 1e-12);
  EXPECT_NEAR(f.scenario.wind.mean.y(), 4.0 * std::sin(1.0), 1e-12);
  EXPECT_EQ(f.scenario.wind.mean.z(), 0.0);
  const std::string head = "vehicle: ../config/f450.yaml\nreference: {type: figure8}\n";
  EXPECT_THAT(errorOf(head + "disturbances: {wind: {mean: [1, 0, 0], speed: 2}}\n"),
              HasSubstr("speed: cannot be given with mean"));
  EXPECT_THAT(errorOf(head + "disturbances: {wind: {direction: 2}}\n"), HasSubstr("direction: needs speed"));
  EXPECT_THAT(errorOf(head + "disturbances:\n  wind: {speed: -1}\n"),
              HasSubstr("bad.yaml:4: disturbances.wind.speed: -1 is out of range: must be in [0, 100] m/s"));
}

TEST(Scenario, PlantMismatchAsRatios) {
  const ScenarioFile f = parseScenario(
      "vehicle: ../config/f450.yaml\ncable_length: 2.0\npayload_mass: 0.8\nreference: {type: figure8}\n"
      "plant: {cable_length_scale: 1.3, payload_mass_scale: 0.5}\n",
      "ok.yaml", kScenarios);
  EXPECT_DOUBLE_EQ(f.scenario.vehicle.cable_length, 2.0);  // what the controller is told
  EXPECT_DOUBLE_EQ(f.scenario.vehicle.payload_mass, 0.8);
  EXPECT_DOUBLE_EQ(f.scenario.plant.cable_length, 2.6);   // what MuJoCo flies
  EXPECT_DOUBLE_EQ(f.scenario.plant.payload_mass, 0.4);
  const std::string head = "vehicle: ../config/f450.yaml\nreference: {type: figure8}\n";
  EXPECT_THAT(errorOf(head + "plant: {cable_length: 1.2, cable_length_scale: 1.1}\n"),
              HasSubstr("cable_length_scale: cannot be given with plant.cable_length"));
  EXPECT_THAT(errorOf(head + "plant:\n  payload_mass_scale: -0.5\n"),
              HasSubstr("bad.yaml:4: plant.payload_mass_scale: -0.5 is out of range: must be in [0, 10]"));
  EXPECT_THAT(errorOf(head + "plant: {cable_length_scale: 0}\n"), HasSubstr("must be in (0, 10]"));
}

TEST(Scenario, AtRestInTheMeanWind) {
  const ScenarioFile f = parseScenario(
      "vehicle: ../config/f450.yaml\npayload_mass: 0.2\nreference: {type: figure8}\n"
      "initial: {at_rest: true}\ndisturbances: {wind: {speed: 6, direction: -2.0}}\n"
      "plant: {payload_mass_scale: 0.5}\n",
      "ok.yaml", kScenarios);
  // The true (0.1 kg) payload's resting angle, not the told one's.
  const RestingState expected = restingState(f.scenario.plant, f.scenario.wind.mean, 0.0);
  EXPECT_GT(expected.payload_angles.norm(), 0.05);
  EXPECT_GT(expected.uav_tilt.norm(), 0.05);
  EXPECT_EQ(f.scenario.initial_payload_angles, expected.payload_angles);
  EXPECT_EQ(f.scenario.initial_tilt, expected.uav_tilt);
  EXPECT_THAT(errorOf("vehicle: ../config/f450.yaml\nreference: {type: figure8}\n"
                      "initial: {at_rest: true, payload_angles: [0, 0]}\n"),
              HasSubstr("at_rest: cannot be true with initial.payload_angles"));
}

TEST(Scenario, RotorsSaturateAtTheVehiclesThrustCapacity) {
  const auto capacity = [](const Scenario& s) {
    return static_cast<double>(s.plant.rotors().size()) * s.plant.rotorMaxThrust();
  };
  const ScenarioFile f = loadScenario(kScenarios + "/figure8.yaml");
  EXPECT_NEAR(capacity(f.scenario), f.scenario.vehicle.maxThrust(), 1e-9);
  EXPECT_NEAR(capacity(f.scenario), 38.0, 1e-9);
  // What the mixer delivers at a full-throttle request is that same number.
  InnerLoop loop(f.scenario.inner_loop, f.scenario.plant);
  control::Command full;
  full.thrust = 100.0;
  double total = 0.0;
  for (double t : loop.update(full, Eigen::Quaterniond::Identity(), Eigen::Vector3d::Zero())) total += t;
  EXPECT_NEAR(total, 38.0, 1e-9);

  // A hexacopter of 6 x 8 N is flown as the quad-X of the same 48 N.
  const std::string hexa = (std::filesystem::path(::testing::TempDir()) /
                            ("slung_hexa_" + std::to_string(::getpid()) + ".yaml")).string();
  {
    std::ifstream in(std::string(SLUNG_SOURCE_DIR) + "/config/f450.yaml");
    std::stringstream text;
    text << in.rdbuf();
    std::string v = text.str();
    v.replace(v.find("rotor_count: 4"), 14, "rotor_count: 6");
    v.replace(v.find("rotor_max_thrust: 9.5"), 21, "rotor_max_thrust: 8.0");
    std::ofstream(hexa) << v;
  }
  const std::string ref = "reference: {type: figure8}\n";
  EXPECT_NEAR(capacity(parseScenario("vehicle: " + hexa + "\n" + ref, "h.yaml", kScenarios).scenario), 48.0, 1e-9);
  // Another k_f keeps the capacity; a rotor speed limit of its own is a plant mismatch on purpose.
  EXPECT_NEAR(capacity(parseScenario(ref + "plant: {rotor_thrust_coeff: 1.9e-5}\n", "k.yaml", kScenarios).scenario),
              38.0, 1e-9);
  EXPECT_NEAR(capacity(parseScenario(ref + "plant: {rotor_max_speed: 900}\n", "m.yaml", kScenarios).scenario),
              4 * 9.5e-6 * 900 * 900, 1e-9);
  std::filesystem::remove(hexa);
  // A payload the rotors cannot lift is refused, naming the capacity.
  EXPECT_THAT(errorOf(ref + "payload_mass: 1.9\n"),
              HasSubstr("rotor_max_thrust = 9.5 is out of range: the rotors give 4 x 9.5 = 38 N, which must "
                        "exceed the hover thrust (uav_mass + payload_mass) x gravity = 38.259 N"));
}

TEST(ControllerFactory, BuildsTheBaselineAndRejectsUnknownNames) {
  const auto c = makeController("se3", ControllerContext{});
  EXPECT_EQ(c->name(), "se3");
  EXPECT_THROW(makeController("nope", ControllerContext{}), std::invalid_argument);
}

}  // namespace
}  // namespace slung::sim
