#include "slung/estimation/heading.hpp"

#include <algorithm>
#include <cmath>

namespace slung::estimation {

Eigen::Vector2d worldTiltFromBody(double roll, double pitch, double yaw) noexcept {
  const double cr = std::cos(roll), sr = std::sin(roll);
  const double cp = std::cos(pitch), sp = std::sin(pitch);
  const double cy = std::cos(yaw), sy = std::sin(yaw);
  // Thrust axis n = Rz(ψ)·Ry(θ)·Rx(φ)·e_z; with ψ = 0 it is (sin θ_W cos φ_W, −sin φ_W, cos θ_W cos φ_W).
  const double nx = cy * sp * cr + sy * sr;
  const double ny = sy * sp * cr - cy * sr;
  const double nz = cp * cr;
  return {std::atan2(nx, nz), -std::asin(std::clamp(ny, -1.0, 1.0))};
}

Eigen::Vector2d bodyFromWorldTilt(double theta_w, double phi_w, double yaw) noexcept {
  const double nx = std::sin(theta_w) * std::cos(phi_w);
  const double ny = -std::sin(phi_w);
  const double nz = std::cos(theta_w) * std::cos(phi_w);
  const double cy = std::cos(yaw), sy = std::sin(yaw);
  // Undo the heading: n_b = Rz(−ψ)·n.
  const double bx = cy * nx + sy * ny;
  const double by = -sy * nx + cy * ny;
  return {std::atan2(bx, nz), -std::asin(std::clamp(by, -1.0, 1.0))};
}

model::Input inputFromCommand(double roll_d, double pitch_d, double yaw, double thrust) noexcept {
  const Eigen::Vector2d tilt = worldTiltFromBody(roll_d, pitch_d, yaw);
  model::Input u;
  u(model::iu::THETA_D) = tilt(0);
  u(model::iu::PHI_D) = tilt(1);
  u(model::iu::F) = thrust;
  return u;
}

}  // namespace slung::estimation
