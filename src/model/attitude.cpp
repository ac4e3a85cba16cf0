#include "slung/model/attitude.hpp"

#include <algorithm>
#include <cmath>

namespace slung::model {

Eigen::Matrix3d rotationFromEuler(const Eigen::Vector3d& rpy) noexcept {
  const double cf = std::cos(rpy.x()), sf = std::sin(rpy.x());
  const double ct = std::cos(rpy.y()), st = std::sin(rpy.y());
  const double cp = std::cos(rpy.z()), sp = std::sin(rpy.z());
  Eigen::Matrix3d R;
  R << cp * ct, cp * st * sf - sp * cf, cp * st * cf + sp * sf,
       sp * ct, sp * st * sf + cp * cf, sp * st * cf - cp * sf,
       -st, ct * sf, ct * cf;
  return R;
}

Eigen::Vector3d eulerFromRotation(const Eigen::Matrix3d& R) noexcept {
  // asin argument clamped: round-off can push |R31| a hair past 1.
  const double pitch = std::asin(std::clamp(-R(2, 0), -1.0, 1.0));
  return {std::atan2(R(2, 1), R(2, 2)), pitch, std::atan2(R(1, 0), R(0, 0))};
}

Eigen::Vector3d thrustDirection(double roll, double pitch, double yaw) noexcept {
  const double sr = std::sin(roll), cr = std::cos(roll);
  const double sq = std::sin(pitch), cq = std::cos(pitch);
  const double sy = std::sin(yaw), cy = std::cos(yaw);
  return {cy * sq * cr + sy * sr, sy * sq * cr - cy * sr, cq * cr};
}

Eigen::Vector3d attitudeFromThrustVector(const Eigen::Vector3d& f, double yaw) noexcept {
  // In the heading frame (rotated by −ψ about z) the body z axis is Ry(θ)Rx(φ)e_z
  // = (cos φ sin θ, −sin φ, cos φ cos θ).
  const double c = std::cos(yaw), s = std::sin(yaw);
  const double fx = c * f.x() + s * f.y();
  const double fy = -s * f.x() + c * f.y();
  const double fz = f.z();
  return {std::atan2(-fy, std::hypot(fx, fz)), std::atan2(fx, fz), yaw};
}

Eigen::Vector2d cableAngles(const Eigen::Vector3d& r) noexcept {
  return {std::atan2(r.y(), -r.z()), std::atan2(-r.x(), std::hypot(r.y(), r.z()))};
}

}  // namespace slung::model
