// Vehicle files: the shipped file loads to the thesis's vehicle, and each malformed or
// out-of-range file gives its documented error.
#include "slung/io/vehicle_yaml.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>

namespace slung::io {
namespace {

const std::string kGood =
    "vehicle:\n"                                      // 1
    "  uav_mass: 2.0\n"                               // 2
    "  payload_mass: 0.5\n"                           // 3
    "  cable_length: 1.0\n"                           // 4
    "  payload_drag: 0.0\n"                           // 5
    "  gravity: 9.81\n"                               // 6
    "  pitch: {gain: 1.0, time_constant: 0.15}\n"     // 7
    "  roll: {gain: 1.0, time_constant: 0.15}\n"      // 8
    "  yaw: {gain: 1.0, time_constant: 0.15}\n";      // 9

std::string writeTemp(const std::string& name, const std::string& text) {
  const std::string path = (std::filesystem::path(::testing::TempDir()) / name).string();
  std::ofstream(path) << text;
  return path;
}

std::string replaced(const std::string& text, const std::string& from, const std::string& to) {
  return std::regex_replace(text, std::regex(from), to);
}

std::string errorOf(const std::string& text) {
  const std::string path = writeTemp("vehicle.yaml", text);
  try {
    loadVehicleParams(path);
  } catch (const YamlError& e) {
    // Strip the temp directory so the expectations read as in the docs.
    std::string what = e.what();
    return what.substr(what.find("vehicle.yaml"));
  }
  return "no error";
}

TEST(VehicleYaml, ShippedF450IsTheThesisVehicle) {
  const model::VehicleParams p = loadVehicleParams(std::string(SLUNG_SOURCE_DIR) + "/config/f450.yaml");
  EXPECT_DOUBLE_EQ(p.uav_mass, 2.0);
  EXPECT_DOUBLE_EQ(p.payload_mass, 0.5);
  EXPECT_DOUBLE_EQ(p.cable_length, 1.0);
  EXPECT_DOUBLE_EQ(p.gravity, 9.81);
  // Inner-loop K, T are the values `slung identify` fitted on the simulated flight (config comment).
  EXPECT_DOUBLE_EQ(p.pitch.time_constant, 0.163);
  EXPECT_DOUBLE_EQ(p.roll.time_constant, 0.154);
  EXPECT_EQ(findDefaultVehicleFile(SLUNG_SOURCE_DIR, ""),
            (std::filesystem::path(SLUNG_SOURCE_DIR) / "config/f450.yaml").lexically_normal().string());
  EXPECT_EQ(errorOf(kGood), "no error");
}

TEST(VehicleYaml, EachMalformedFileHasItsError) {
  struct Case {
    std::string text, error;
  };
  const Case cases[] = {
      {replaced(kGood, "  payload_mass: 0.5\n", ""), "vehicle.yaml:1: vehicle.payload_mass: missing required key"},
      {replaced(kGood, "0.5\n", "heavy\n"), "vehicle.yaml:3: vehicle.payload_mass: expected a number, got 'heavy'"},
      {replaced(kGood, "0.5\n", "-1\n"),
       "vehicle.yaml:3: vehicle.payload_mass: payload_mass = -1 is out of range: must be > 0 kg"},
      {replaced(kGood, "cable_length: 1.0", "cable_length: 0"),
       "vehicle.yaml:4: vehicle.cable_length: cable_length = 0 is out of range: must be > 0 m"},
      {replaced(kGood, "uav_mass: 2.0", "uav_mass: .nan"),
       "vehicle.yaml:2: vehicle.uav_mass: uav_mass = nan is out of range: must be a finite number > 0 kg"},
      {replaced(kGood, "roll: \\{gain: 1.0, time_constant: 0.15\\}", "roll: {gain: 1.0, time_constant: -0.1}"),
       "vehicle.yaml:8: vehicle.roll.time_constant: roll.time_constant = -0.1 is out of range: must be > 0 s"},
      {replaced(kGood, "pitch: \\{gain: 1.0", "pitch: {gain: [1]"),
       "vehicle.yaml:7: vehicle.pitch.gain: expected a number, got a sequence"},
      {replaced(kGood, "yaw: \\{gain: 1.0, ", "yaw: {"), "vehicle.yaml:9: vehicle.yaw.gain: missing required key"},
      {kGood + "  mass: 3\n", "vehicle.yaml:10: vehicle.mass: unknown key (allowed: uav_mass, payload_mass, "
                              "cable_length, payload_drag, gravity, pitch, roll, yaw)"},
      {kGood + "controller: {}\n",
       "vehicle.yaml:10: controller: unknown key (allowed: vehicle, estimator, mpc, generator, se3, autopilot, thrust_model)"},
      {"mpc: {}\n", "vehicle.yaml:1: vehicle: missing required key"},
      {"vehicle: 3\n", "vehicle.yaml:1: vehicle: expected a mapping, got '3'"},
      {kGood + "  gravity: 9.8\n", "vehicle.yaml:10: vehicle.gravity: duplicate key"},
      {"vehicle: [\n", "vehicle.yaml:2: YAML syntax error: end of sequence flow not found"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.text);
    EXPECT_EQ(errorOf(c.text), c.error);
  }
}

TEST(VehicleYaml, OtherSectionsAreLeftToTheirLoaders) {
  const std::string path = writeTemp("with_sections.yaml", kGood + "mpc:\n  horizon: 100\n");
  const YamlFile file = openVehicleFile(path);
  EXPECT_DOUBLE_EQ(readVehicleParams(file.root().map("vehicle")).uav_mass, 2.0);
  EXPECT_EQ(file.root().optionalMap("mpc")->get<int>("horizon"), 100);
  EXPECT_FALSE(file.root().optionalMap("estimator").has_value());
}

}  // namespace
}  // namespace slung::io
