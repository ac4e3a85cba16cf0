// Every bad parameter gives its documented message (field, value, allowed range).
#include "slung/model/dynamics.hpp"
#include "slung/model/validation.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>

namespace slung::model {
namespace {

using ::testing::HasSubstr;

struct Case {
  const char* name;
  std::function<void(VehicleParams&)> set;
  const char* message;
};

TEST(Validation, DefaultsAreValid) { EXPECT_TRUE(validate(VehicleParams{}).empty()); }

TEST(Validation, ThrustCapacityIsRotorCountTimesRotorThrust) {
  VehicleParams p;
  EXPECT_DOUBLE_EQ(p.maxThrust(), 38.0);  // the F450 of the thesis: 4 x 9.5 N
  p.rotor_count = 6;
  p.rotor_max_thrust = 7.0;
  EXPECT_DOUBLE_EQ(p.maxThrust(), 42.0);
  // 1.0 kg on the 2 kg vehicle hovers at 29.43 N, 77 % of 38 N: still valid.
  p = VehicleParams{};
  p.payload_mass = 1.0;
  EXPECT_TRUE(validate(p).empty());
}

TEST(Validation, EachBadFieldHasItsMessage) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  const Case cases[] = {
      {"uav_mass zero", [](VehicleParams& p) { p.uav_mass = 0.0; }, "uav_mass = 0 is out of range: must be > 0 kg"},
      {"uav_mass negative", [](VehicleParams& p) { p.uav_mass = -2.0; }, "uav_mass = -2 is out of range: must be > 0 kg"},
      {"payload_mass negative", [](VehicleParams& p) { p.payload_mass = -1.0; }, "payload_mass = -1 is out of range: must be > 0 kg"},
      {"payload_mass zero", [](VehicleParams& p) { p.payload_mass = 0.0; }, "payload_mass = 0 is out of range: must be > 0 kg"},
      {"payload_mass nan", [nan](VehicleParams& p) { p.payload_mass = nan; }, "payload_mass = nan is out of range: must be a finite number > 0 kg"},
      {"cable_length zero", [](VehicleParams& p) { p.cable_length = 0.0; }, "cable_length = 0 is out of range: must be > 0 m"},
      {"cable_length inf", [inf](VehicleParams& p) { p.cable_length = inf; }, "cable_length = inf is out of range: must be a finite number > 0 m"},
      {"payload_drag negative", [](VehicleParams& p) { p.payload_drag = -0.1; }, "payload_drag = -0.1 is out of range: must be >= 0 N*s/m"},
      {"gravity zero", [](VehicleParams& p) { p.gravity = 0.0; }, "gravity = 0 is out of range: must be > 0 m/s^2"},
      {"pitch gain zero", [](VehicleParams& p) { p.pitch.gain = 0.0; }, "pitch.gain = 0 is out of range: must be > 0"},
      {"pitch T zero", [](VehicleParams& p) { p.pitch.time_constant = 0.0; }, "pitch.time_constant = 0 is out of range: must be > 0 s"},
      {"roll T negative", [](VehicleParams& p) { p.roll.time_constant = -0.15; }, "roll.time_constant = -0.15 is out of range: must be > 0 s"},
      {"roll gain nan", [nan](VehicleParams& p) { p.roll.gain = nan; }, "roll.gain = nan is out of range: must be a finite number > 0"},
      {"yaw T zero", [](VehicleParams& p) { p.yaw.time_constant = 0.0; }, "yaw.time_constant = 0 is out of range: must be > 0 s"},
      {"rotor_count zero", [](VehicleParams& p) { p.rotor_count = 0; }, "rotor_count = 0 is out of range: must be an integer in [1, 16]"},
      {"rotor_count 17", [](VehicleParams& p) { p.rotor_count = 17; }, "rotor_count = 17 is out of range: must be an integer in [1, 16]"},
      {"rotor_max_thrust zero", [](VehicleParams& p) { p.rotor_max_thrust = 0.0; }, "rotor_max_thrust = 0 is out of range: must be > 0 N"},
      {"rotor_max_thrust nan", [nan](VehicleParams& p) { p.rotor_max_thrust = nan; }, "rotor_max_thrust = nan is out of range: must be a finite number > 0 N"},
      // 2 kg + 2 kg hover at 39.24 N: more than the four 9.5 N rotors give.
      {"capacity below hover", [](VehicleParams& p) { p.payload_mass = 2.0; },
       "rotor_max_thrust = 9.5 is out of range: the rotors give 4 x 9.5 = 38 N, which must exceed the "
       "hover thrust (uav_mass + payload_mass) x gravity = 39.24 N: must be > 9.81 N"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.name);
    VehicleParams p;
    c.set(p);
    const auto errors = validate(p);
    ASSERT_EQ(errors.size(), 1u);
    EXPECT_EQ(errors[0].message, c.message);
    EXPECT_THAT(std::string(c.message), HasSubstr(errors[0].field + " = "));
    EXPECT_THROW(Dynamics{p}, ValidationError);
  }
}

TEST(Validation, ReportsAllErrorsAtOnce) {
  VehicleParams p;
  p.uav_mass = -1.0;
  p.cable_length = 0.0;
  try {
    requireValid(p);
    FAIL() << "no exception";
  } catch (const ValidationError& e) {
    ASSERT_EQ(e.errors().size(), 2u);
    EXPECT_EQ(e.errors()[0].field, "uav_mass");
    EXPECT_EQ(e.errors()[0].value, -1.0);
    EXPECT_EQ(e.errors()[1].field, "cable_length");
    EXPECT_THAT(e.what(), HasSubstr("uav_mass = -1 is out of range: must be > 0 kg; "
                                    "cable_length = 0 is out of range: must be > 0 m"));
  }
}

}  // namespace
}  // namespace slung::model
