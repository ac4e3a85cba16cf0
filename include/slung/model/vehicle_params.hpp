#pragma once
// Physical parameters of UAV + cable + payload and of the closed inner attitude loop.
// Defaults are the thesis's vehicle: 2 kg F450-class UAV, 0.5 kg payload on a 1 m cable, four
// rotors of 9.5 N (38 N: the 2.5 kg hover at 64 % of it).
// Allowed ranges are enforced by validate() in validation.hpp (every field must be finite).
#include <string>

namespace slung::model {

/// First-order closed-loop response of one attitude axis: G(s) = K / (T·s + 1) (thesis 2.7).
struct InnerLoopAxis {
  double gain = 1.0;            ///< K [-], steady-state gain, > 0
  double time_constant = 0.15;  ///< T [s], > 0
};

struct VehicleParams {
  double uav_mass = 2.0;      ///< m_uav [kg], > 0
  double payload_mass = 0.5;  ///< m_l [kg], > 0 (the load angles have no inertia without a load)
  double cable_length = 1.0;  ///< l [m], > 0
  double payload_drag = 0.0;  ///< d [N·s/m], ≥ 0: linear air drag on the payload, f = −d·v_l
  double gravity = 9.81;      ///< g [m/s²], > 0
  InnerLoopAxis pitch;        ///< θ loop
  InnerLoopAxis roll;         ///< φ loop
  InnerLoopAxis yaw;          ///< ψ loop (yaw variant only)
  /// Thrust capacity: number of rotors [-], an integer in [1, 16], and the largest thrust one
  /// rotor gives (at full throttle, the battery under load) [N], > 0. Their product must exceed
  /// the hover thrust M_t·g. Every thrust limit of the MPC, the generator and its re-timing is
  /// derived from maxThrust(), and the simulator saturates its rotors at the same number.
  int rotor_count = 4;
  double rotor_max_thrust = 9.5;

  /// Total mass M_t = m_uav + m_l [kg].
  double totalMass() const { return uav_mass + payload_mass; }
  /// Hover thrust M_t·g [N].
  double hoverThrust() const { return totalMass() * gravity; }
  /// Largest collective thrust the rotors give, rotor_count·rotor_max_thrust [N].
  double maxThrust() const { return rotor_count * rotor_max_thrust; }
};

}  // namespace slung::model
