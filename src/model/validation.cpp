#include "slung/model/validation.hpp"

namespace slung::model {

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
  return c.take();
}

const VehicleParams& requireValid(const VehicleParams& p) {
  throwIfInvalid("VehicleParams", validate(p));
  return p;
}

}  // namespace slung::model
