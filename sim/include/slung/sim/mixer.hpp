#pragma once
// Quad-X mixer: collective thrust and body torques → four rotor thrusts, with PX4-like
// saturation priorities (roll/pitch first, then collective, yaw last).
#include "slung/sim/plant_params.hpp"

#include <Eigen/Core>

#include <array>

namespace slung::sim {

class Mixer {
 public:
  /// Builds the allocation matrix from the rotor layout of `p` (thrust range, k_m/k_f).
  explicit Mixer(const PlantParams& p);

  /// Rotor thrusts [N] within [f_min, f_max] for collective F [N] and body torque τ [N·m].
  /// When the request does not fit: roll/pitch torque is scaled down only if its spread alone
  /// exceeds the thrust range; the collective is shifted (given up) to keep roll/pitch; yaw gets
  /// what headroom remains. `saturated` (optional) reports whether anything was cut.
  std::array<double, 4> mix(double collective, const Eigen::Vector3d& torque,
                            bool* saturated = nullptr) const;

  /// Forward map: thrusts → (F, τx, τy, τz).
  Eigen::Vector4d wrench(const std::array<double, 4>& thrust) const;

 private:
  Eigen::Matrix4d allocation_;  ///< [F τx τy τz]ᵀ = A·f
  Eigen::Matrix4d inverse_;
  double f_min_, f_max_;
};

}  // namespace slung::sim
