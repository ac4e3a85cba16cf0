#include "slung/sim/mixer.hpp"

#include <Eigen/LU>

#include <algorithm>
#include <limits>

namespace slung::sim {

Mixer::Mixer(const PlantParams& p) : f_min_(p.rotorMinThrust()), f_max_(p.rotorMaxThrust()) {
  const double kappa = p.rotor_torque_coeff / p.rotor_thrust_coeff;
  const auto rotors = p.rotors();
  for (int i = 0; i < 4; ++i) {
    const auto& r = rotors[static_cast<std::size_t>(i)];
    // Thrust f along body z at (x, y, 0): torque (y·f, −x·f); reaction torque −spin·κ·f.
    allocation_.col(i) << 1.0, r.position.y(), -r.position.x(), -r.spin * kappa;
  }
  inverse_ = allocation_.inverse();
}

Eigen::Vector4d Mixer::wrench(const std::array<double, 4>& thrust) const {
  return allocation_ * Eigen::Map<const Eigen::Vector4d>(thrust.data());
}

std::array<double, 4> Mixer::mix(double collective, const Eigen::Vector3d& torque,
                                 bool* saturated) const {
  bool cut = false;
  Eigen::Vector4d rp = inverse_ * Eigen::Vector4d(0.0, torque.x(), torque.y(), 0.0);
  const Eigen::Vector4d thrust_part = inverse_ * Eigen::Vector4d(collective, 0.0, 0.0, 0.0);
  const Eigen::Vector4d yaw = inverse_ * Eigen::Vector4d(0.0, 0.0, 0.0, torque.z());
  const double range = f_max_ - f_min_;
  const double spread = rp.maxCoeff() - rp.minCoeff();
  if (spread > range) {  // roll/pitch alone do not fit: keep their direction, cut their size
    rp *= range / spread;
    cut = true;
  }
  Eigen::Vector4d f = thrust_part + rp;
  // Shift the collective (give up thrust) so that roll/pitch fit.
  const double low = f_min_ - f.minCoeff();
  const double high = f.maxCoeff() - f_max_;
  if (low > 0.0) { f.array() += low; cut = true; }
  else if (high > 0.0) { f.array() -= high; cut = true; }
  // Yaw gets the largest share λ ∈ [0, 1] that keeps every rotor in range.
  double lambda = 1.0;
  for (int i = 0; i < 4; ++i) {
    if (yaw[i] > 0.0) lambda = std::min(lambda, std::max(0.0, (f_max_ - f[i]) / yaw[i]));
    if (yaw[i] < 0.0) lambda = std::min(lambda, std::max(0.0, (f_min_ - f[i]) / yaw[i]));
  }
  if (lambda < 1.0) cut = true;
  f += lambda * yaw;
  std::array<double, 4> out{};
  for (int i = 0; i < 4; ++i) out[static_cast<std::size_t>(i)] = std::clamp(f[i], f_min_, f_max_);
  if (saturated) *saturated = cut;
  return out;
}

}  // namespace slung::sim
