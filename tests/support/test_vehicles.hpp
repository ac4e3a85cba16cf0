#pragma once
// The second vehicle every model, filter, generator and MPC test repeats on. The thesis's
// vehicle (2 kg + 0.5 kg on 1 m) hides a missing or extra factor of l or l² (1 m), and the
// 2.5 m cable of the long-cable scenarios has l = M_t numerically; this one differs from both in
// every quantity the equations scale with: m_uav = 1.7 kg, m_l = 0.8 kg, l = 2.3 m, so
// M_t = 2.5 kg ≠ l, m_l·l = 1.84, m_uav·l = 3.91, T_l = 2π·sqrt(l/g) = 3.042 s.
#include "slung/model/vehicle_params.hpp"

namespace slung::test {

inline model::VehicleParams otherVehicle() {
  model::VehicleParams p;
  p.uav_mass = 1.7;
  p.payload_mass = 0.8;
  p.cable_length = 2.3;
  return p;
}

}  // namespace slung::test
