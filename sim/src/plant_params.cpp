#include "slung/sim/plant_params.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

namespace slung::sim {
namespace {

void require(bool ok, const char* field, double value, const char* allowed) {
  if (ok) return;
  std::ostringstream msg;
  msg << "plant parameter '" << field << "' = " << value << " is invalid: must be " << allowed;
  throw std::invalid_argument(msg.str());
}

bool finite(double v) { return std::isfinite(v); }

}  // namespace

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

void PlantParams::validate() const {
  require(finite(uav_mass) && uav_mass > 0.0, "uav_mass", uav_mass, "> 0 kg");
  for (int i = 0; i < 3; ++i) {
    require(finite(uav_inertia[i]) && uav_inertia[i] > 0.0, "uav_inertia", uav_inertia[i],
            "> 0 kg·m² on every axis");
  }
  require(finite(arm_length) && arm_length > 0.0, "arm_length", arm_length, "> 0 m");
  require(finite(uav_drag_coeff) && uav_drag_coeff >= 0.0, "uav_drag_coeff", uav_drag_coeff,
          ">= 0 N/(m/s)²");
  require(finite(rotor_thrust_coeff) && rotor_thrust_coeff > 0.0, "rotor_thrust_coeff",
          rotor_thrust_coeff, "> 0 N/(rad/s)²");
  require(finite(rotor_torque_coeff) && rotor_torque_coeff >= 0.0, "rotor_torque_coeff",
          rotor_torque_coeff, ">= 0 N·m/(rad/s)²");
  require(finite(rotor_max_speed) && rotor_max_speed > 0.0, "rotor_max_speed", rotor_max_speed,
          "> 0 rad/s");
  require(finite(rotor_min_speed) && rotor_min_speed >= 0.0 && rotor_min_speed < rotor_max_speed,
          "rotor_min_speed", rotor_min_speed, "in [0, rotor_max_speed) rad/s");
  require(finite(motor_time_constant) && motor_time_constant > 0.0, "motor_time_constant",
          motor_time_constant, "> 0 s");
  require(finite(payload_mass) && payload_mass >= 0.0, "payload_mass", payload_mass, ">= 0 kg");
  require(finite(cable_length) && cable_length > 0.0, "cable_length", cable_length, "> 0 m");
  require(finite(cable_attach_offset) && cable_attach_offset >= 0.0 && cable_attach_offset < 0.5,
          "cable_attach_offset", cable_attach_offset, "in [0, 0.5) m");
  require(cable_segments >= 1 && cable_segments <= 50, "cable_segments", cable_segments,
          "an integer in [1, 50]");
  require(finite(rope_mass) && (cable_segments == 1 || rope_mass > 0.0), "rope_mass", rope_mass,
          "> 0 kg when cable_segments > 1");
  require(finite(cable_timeconst) && cable_timeconst >= 2.0 * timestep, "cable_timeconst",
          cable_timeconst, ">= 2·timestep s (MuJoCo cannot resolve a stiffer limit)");
  require(finite(cable_dampratio) && cable_dampratio > 0.0, "cable_dampratio", cable_dampratio,
          "> 0");
  require(finite(payload_radius) && payload_radius > 0.0 && payload_radius < cable_length,
          "payload_radius", payload_radius, "in (0, cable_length) m");
  require(finite(payload_drag_coeff) && payload_drag_coeff >= 0.0, "payload_drag_coeff",
          payload_drag_coeff, ">= 0");
  require(finite(air_density) && air_density >= 0.0, "air_density", air_density, ">= 0 kg/m³");
  require(finite(timestep) && timestep > 0.0 && timestep <= 0.01, "timestep", timestep,
          "in (0, 0.01] s");
  require(finite(gravity) && gravity > 0.0, "gravity", gravity, "> 0 m/s²");
}

}  // namespace slung::sim
