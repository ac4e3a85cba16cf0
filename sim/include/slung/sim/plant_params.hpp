#pragma once
// Physical description of the simulated vehicle: an F450-class quadrotor (thesis 6.1), its four
// rotors, the cable and the payload. Everything the MJCF model is generated from.
#include "slung/common/validation.hpp"

#include <Eigen/Core>

#include <array>

namespace slung::sim {

/// One rotor of the X-configuration quadrotor.
struct Rotor {
  Eigen::Vector2d position = Eigen::Vector2d::Zero();  ///< (x, y) in the body frame [m]
  int spin = 1;  ///< +1: spins counter-clockwise seen from above, −1: clockwise
};

struct PlantParams {
  // --- UAV rigid body (DJI F450 class, thesis 6.1) ---
  double uav_mass = 2.0;  ///< [kg], > 0
  Eigen::Vector3d uav_inertia{0.0217, 0.0217, 0.040};  ///< principal inertia (Ixx, Iyy, Izz) [kg·m²]
  double arm_length = 0.225;  ///< centre to rotor axis [m] (450 mm diagonal)
  /// Quadratic airframe drag f = −c·|v_a|·v_a with v_a the airspeed [N/(m/s)²], ≥ 0.
  double uav_drag_coeff = 0.05;

  // --- rotors: thrust f = k_f·ω², drag torque τ = k_m·ω² ---
  double rotor_thrust_coeff = 9.5e-6;   ///< k_f [N/(rad/s)²], > 0
  double rotor_torque_coeff = 1.52e-7;  ///< k_m [N·m/(rad/s)²], ≥ 0 (k_m/k_f = 0.016 m)
  /// Rotor speed limit [rad/s]: k_f·ω_max² = 9.5 N per rotor, 38 N in all. A scenario sets it
  /// from the vehicle file's thrust capacity (Scenario::syncPlantWithVehicle, setRotorMaxThrust),
  /// so the rotors saturate at the thrust the controller was told.
  double rotor_max_speed = 1000.0;
  double rotor_min_speed = 100.0;  ///< idle speed [rad/s], ≥ 0, < max
  double motor_time_constant = 0.03;  ///< first-order rotor speed response [s], > 0

  // --- cable and payload ---
  double payload_mass = 0.5;    ///< [kg], ≥ 0; 0 means no cable and no payload in the model
  double cable_length = 1.0;    ///< attachment point to payload centre [m], > 0
  /// Attachment point below the UAV's centre of mass [m] (a few cm: a hook under the frame).
  double cable_attach_offset = 0.03;
  /// Number of straight segments of the cable (1: one massless tendon; n > 1: a rope of n
  /// tendons joined by n−1 point masses sharing rope_mass).
  int cable_segments = 1;
  double rope_mass = 0.02;  ///< total mass of the joints of a multi-segment rope [kg]
  /// Stiffness of the cable's one-sided length limit (MuJoCo solreflimit's time constant) [s],
  /// ≥ 2·timestep; default 0.01. Small: the cable snaps taut almost rigidly.
  double cable_time_constant = 0.01;
  double cable_damping_ratio = 1.0;  ///< damping ratio of that limit [-], > 0; default 1
  double payload_radius = 0.05;    ///< sphere radius [m], > 0
  double payload_drag_coeff = 0.47;  ///< sphere drag coefficient C_d [-], ≥ 0
  double air_density = 1.225;      ///< ρ [kg/m³], ≥ 0

  // --- integration ---
  double timestep = 0.002;  ///< physics step [s], in (0, 0.01]
  double gravity = 9.81;    ///< [m/s²], > 0

  /// Rotors of the X configuration (PX4 quad-X order: front-right, back-left, front-left,
  /// back-right; 1 and 2 counter-clockwise).
  std::array<Rotor, 4> rotors() const;
  /// Maximum thrust of one rotor k_f·ω_max² [N].
  double rotorMaxThrust() const { return rotor_thrust_coeff * rotor_max_speed * rotor_max_speed; }
  /// Sets rotor_max_speed so that one rotor gives `thrust` [N] at full speed (k_f unchanged).
  void setRotorMaxThrust(double thrust);
  /// Idle thrust of one rotor k_f·ω_min² [N].
  double rotorMinThrust() const { return rotor_thrust_coeff * rotor_min_speed * rotor_min_speed; }
  /// Mass hanging from the UAV: payload plus rope joints [kg].
  double suspendedMass() const;
  /// Thrust that holds UAV and suspended mass at rest, (uav_mass + suspendedMass())·gravity [N].
  double hoverThrust() const { return (uav_mass + suspendedMass()) * gravity; }
};

/// Every parameter outside its range (slung/common/validation.hpp); empty when valid.
FieldErrors validate(const PlantParams& p);
/// Throws ValidationError when validate(p) is not empty; returns p.
const PlantParams& requireValid(const PlantParams& p);

}  // namespace slung::sim
