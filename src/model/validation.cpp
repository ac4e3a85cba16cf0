#include "slung/model/validation.hpp"

#include <sstream>

namespace slung::model {

namespace {
constexpr int kMinRotors = 1, kMaxRotors = 16;
}  // namespace

FieldErrors validate(const VehicleParams& p) {
  FieldChecker c;
  c.positive("uav_mass", p.uav_mass, "kg");
  c.positive("payload_mass", p.payload_mass, "kg");
  c.positive("cable_length", p.cable_length, "m");
  c.nonNegative("payload_drag", p.payload_drag, "N*s/m");
  c.positive("gravity", p.gravity, "m/s^2");
  const std::pair<const char*, const InnerLoopAxis*> axes[] = {
      {"pitch", &p.pitch}, {"roll", &p.roll}, {"yaw", &p.yaw}};
  for (const auto& [name, axis] : axes) {
    c.positive(std::string(name) + ".gain", axis->gain);
    c.positive(std::string(name) + ".time_constant", axis->time_constant, "s");
  }
  c.check("rotor_count", p.rotor_count, p.rotor_count >= kMinRotors && p.rotor_count <= kMaxRotors,
          "an integer in [" + std::to_string(kMinRotors) + ", " + std::to_string(kMaxRotors) + "]");
  c.positive("rotor_max_thrust", p.rotor_max_thrust, "N");
  // The capacity check needs every term it is made of to be valid first.
  if (c.errors().empty()) {
    const double capacity = p.maxThrust(), hover = p.hoverThrust();
    if (!(capacity > hover)) {
      std::ostringstream msg;
      msg << "rotor_max_thrust = " << p.rotor_max_thrust << " is out of range: the rotors give "
          << p.rotor_count << " x " << p.rotor_max_thrust << " = " << capacity
          << " N, which must exceed the hover thrust (uav_mass + payload_mass) x gravity = "
          << hover << " N: must be > " << hover / p.rotor_count << " N";
      c.fail("rotor_max_thrust", p.rotor_max_thrust, msg.str());
    }
  }
  return c.take();
}

const VehicleParams& requireValid(const VehicleParams& p) {
  throwIfInvalid("VehicleParams", validate(p));
  return p;
}

}  // namespace slung::model
