#include "slung/model/validation.hpp"

#include <cmath>
#include <sstream>

namespace slung::model {
namespace {

enum class Bound { Positive, NonNegative };

constexpr int kMinRotors = 1, kMaxRotors = 16;

void check(std::vector<ParamError>& errors, const std::string& field, double value, Bound bound,
           const char* unit) {
  const bool ok = std::isfinite(value) && (bound == Bound::Positive ? value > 0.0 : value >= 0.0);
  if (ok) return;
  std::ostringstream msg;
  msg << field << " = " << value << " is out of range: must be "
      << (std::isfinite(value) ? "" : "a finite number ")
      << (bound == Bound::Positive ? "> 0" : ">= 0") << (*unit ? " " : "") << unit;
  errors.push_back({field, value, msg.str()});
}

std::string join(const std::vector<ParamError>& errors) {
  std::string s;
  for (const auto& e : errors) {
    if (!s.empty()) s += "; ";
    s += e.message;
  }
  return s;
}

}  // namespace

std::vector<ParamError> validate(const VehicleParams& p) {
  std::vector<ParamError> e;
  check(e, "uav_mass", p.uav_mass, Bound::Positive, "kg");
  check(e, "payload_mass", p.payload_mass, Bound::Positive, "kg");
  check(e, "cable_length", p.cable_length, Bound::Positive, "m");
  check(e, "payload_drag", p.payload_drag, Bound::NonNegative, "N*s/m");
  check(e, "gravity", p.gravity, Bound::Positive, "m/s^2");
  const std::pair<const char*, const InnerLoopAxis*> axes[] = {
      {"pitch", &p.pitch}, {"roll", &p.roll}, {"yaw", &p.yaw}};
  for (const auto& [name, axis] : axes) {
    check(e, std::string(name) + ".gain", axis->gain, Bound::Positive, "");
    check(e, std::string(name) + ".time_constant", axis->time_constant, Bound::Positive, "s");
  }
  if (p.rotor_count < kMinRotors || p.rotor_count > kMaxRotors) {
    std::ostringstream msg;
    msg << "rotor_count = " << p.rotor_count << " is out of range: must be an integer in ["
        << kMinRotors << ", " << kMaxRotors << "]";
    e.push_back({"rotor_count", static_cast<double>(p.rotor_count), msg.str()});
  }
  check(e, "rotor_max_thrust", p.rotor_max_thrust, Bound::Positive, "N");
  // The capacity check needs every term it is made of to be valid first.
  if (e.empty()) {
    const double capacity = p.maxThrust(), hover = p.hoverThrust();
    if (!(capacity > hover)) {
      std::ostringstream msg;
      msg << "rotor_max_thrust = " << p.rotor_max_thrust << " is out of range: the rotors give "
          << p.rotor_count << " x " << p.rotor_max_thrust << " = " << capacity
          << " N, which must exceed the hover thrust (uav_mass + payload_mass) x gravity = "
          << hover << " N: must be > " << hover / p.rotor_count << " N";
      e.push_back({"rotor_max_thrust", p.rotor_max_thrust, msg.str()});
    }
  }
  return e;
}

InvalidParameters::InvalidParameters(std::vector<ParamError> errors)
    : std::invalid_argument("invalid vehicle parameters: " + join(errors)),
      errors_(std::move(errors)) {}

void requireValid(const VehicleParams& p) {
  auto errors = validate(p);
  if (!errors.empty()) throw InvalidParameters(std::move(errors));
}

}  // namespace slung::model
