#include "slung/sim/plant_params.hpp"

#include <cmath>

namespace slung::sim {

std::array<Rotor, 4> PlantParams::rotors() const {
  const double d = arm_length / std::sqrt(2.0);
  return {{{Eigen::Vector2d(d, -d), 1},
           {Eigen::Vector2d(-d, d), 1},
           {Eigen::Vector2d(d, d), -1},
           {Eigen::Vector2d(-d, -d), -1}}};
}

void PlantParams::setRotorMaxThrust(double thrust) {
  rotor_max_speed = std::sqrt(thrust / rotor_thrust_coeff);
}

double PlantParams::suspendedMass() const {
  if (payload_mass <= 0.0) return 0.0;
  return payload_mass + (cable_segments > 1 ? rope_mass : 0.0);
}

FieldErrors validate(const PlantParams& p) {
  FieldChecker c;
  c.positive("uav_mass", p.uav_mass, "kg");
  c.eachPositive("uav_inertia", p.uav_inertia, "kg*m^2");
  c.positive("arm_length", p.arm_length, "m");
  c.nonNegative("uav_drag_coeff", p.uav_drag_coeff, "N/(m/s)^2");
  c.positive("rotor_thrust_coeff", p.rotor_thrust_coeff, "N/(rad/s)^2");
  c.nonNegative("rotor_torque_coeff", p.rotor_torque_coeff, "N*m/(rad/s)^2");
  c.positive("rotor_max_speed", p.rotor_max_speed, "rad/s");
  c.check("rotor_min_speed", p.rotor_min_speed,
          p.rotor_min_speed >= 0.0 && p.rotor_min_speed < p.rotor_max_speed,
          "in [0, rotor_max_speed)", "rad/s");
  c.positive("motor_time_constant", p.motor_time_constant, "s");
  c.nonNegative("payload_mass", p.payload_mass, "kg");
  c.positive("cable_length", p.cable_length, "m");
  c.check("cable_attach_offset", p.cable_attach_offset,
          p.cable_attach_offset >= 0.0 && p.cable_attach_offset < 0.5, "in [0, 0.5)", "m");
  c.inRange("cable_segments", p.cable_segments, 1, 50);
  c.check("rope_mass", p.rope_mass, p.cable_segments == 1 || p.rope_mass > 0.0,
          "> 0 when cable_segments > 1", "kg");
  c.check("cable_time_constant", p.cable_time_constant,
          p.cable_time_constant >= 2.0 * p.timestep,
          ">= 2*timestep (MuJoCo cannot resolve a stiffer limit)", "s");
  c.positive("cable_damping_ratio", p.cable_damping_ratio);
  c.check("payload_radius", p.payload_radius,
          p.payload_radius > 0.0 && p.payload_radius < p.cable_length, "in (0, cable_length)", "m");
  c.nonNegative("payload_drag_coeff", p.payload_drag_coeff);
  c.nonNegative("air_density", p.air_density, "kg/m^3");
  c.check("timestep", p.timestep, p.timestep > 0.0 && p.timestep <= 0.01, "in (0, 0.01]", "s");
  c.positive("gravity", p.gravity, "m/s^2");
  return c.take();
}

const PlantParams& requireValid(const PlantParams& p) {
  throwIfInvalid("PlantParams", validate(p));
  return p;
}

}  // namespace slung::sim
