#include "slung/control/se3_attitude.hpp"

#include <algorithm>
#include <cmath>

namespace slung::control {

Eigen::Matrix3d rotationFromRollPitchYaw(const Eigen::Vector3d& rpy) noexcept {
  const double cf = std::cos(rpy.x()), sf = std::sin(rpy.x());
  const double ct = std::cos(rpy.y()), st = std::sin(rpy.y());
  const double cp = std::cos(rpy.z()), sp = std::sin(rpy.z());
  Eigen::Matrix3d R;
  R << cp * ct, cp * st * sf - sp * cf, cp * st * cf + sp * sf,
       sp * ct, sp * st * sf + cp * cf, sp * st * cf - cp * sf,
       -st, ct * sf, ct * cf;
  return R;
}

Eigen::Vector3d bodyZFromRollPitchYaw(const Eigen::Vector3d& rpy) noexcept {
  const double cf = std::cos(rpy.x()), sf = std::sin(rpy.x());
  const double ct = std::cos(rpy.y()), st = std::sin(rpy.y());
  const double cp = std::cos(rpy.z()), sp = std::sin(rpy.z());
  return {cp * st * cf + sp * sf, sp * st * cf - cp * sf, ct * cf};
}

Eigen::Vector3d rollPitchYawFromRotation(const Eigen::Matrix3d& R) noexcept {
  // asin argument clamped: round-off can push |R31| a hair past 1.
  const double pitch = std::asin(std::clamp(-R(2, 0), -1.0, 1.0));
  const double roll = std::atan2(R(2, 1), R(2, 2));
  const double yaw = std::atan2(R(1, 0), R(0, 0));
  return {roll, pitch, yaw};
}

Eigen::Vector3d attitudeFromThrustVector(const Eigen::Vector3d& f, double yaw) noexcept {
  // Express f in the heading frame (rotate by −ψ about z); there b3 = Ry(θ)Rx(φ)e3
  // = (cos φ sin θ, −sin φ, cos φ cos θ).
  const double c = std::cos(yaw), s = std::sin(yaw);
  const double fx = c * f.x() + s * f.y();
  const double fy = -s * f.x() + c * f.y();
  const double fz = f.z();
  const double pitch = std::atan2(fx, fz);
  const double roll = std::atan2(-fy, std::hypot(fx, fz));
  return {roll, pitch, yaw};
}

}  // namespace slung::control
