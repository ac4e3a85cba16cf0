#include "slung/bridge/frames.hpp"

#include <cmath>

namespace slung::bridge {
namespace {
const double kHalfSqrt2 = std::sqrt(0.5);
Eigen::Quaterniond positiveW(Eigen::Quaterniond q) noexcept {
  if (q.w() < 0.0) q.coeffs() = -q.coeffs();
  return q;
}
}  // namespace

Eigen::Vector3d nedFromEnu(const Eigen::Vector3d& v) noexcept { return {v.y(), v.x(), -v.z()}; }
Eigen::Vector3d enuFromNed(const Eigen::Vector3d& v) noexcept { return {v.y(), v.x(), -v.z()}; }
Eigen::Vector3d frdFromFlu(const Eigen::Vector3d& v) noexcept { return {v.x(), -v.y(), -v.z()}; }
Eigen::Vector3d fluFromFrd(const Eigen::Vector3d& v) noexcept { return {v.x(), -v.y(), -v.z()}; }

Eigen::Quaterniond nedFrdFromEnuFlu(const Eigen::Quaterniond& q) noexcept {
  const Eigen::Quaterniond ned_enu(0.0, kHalfSqrt2, kHalfSqrt2, 0.0);
  const Eigen::Quaterniond flu_frd(0.0, 1.0, 0.0, 0.0);
  return positiveW(ned_enu * q * flu_frd);
}

Eigen::Quaterniond enuFluFromNedFrd(const Eigen::Quaterniond& q) noexcept {
  // Both fixed rotations are their own inverses (180° turns).
  const Eigen::Quaterniond enu_ned(0.0, kHalfSqrt2, kHalfSqrt2, 0.0);
  const Eigen::Quaterniond frd_flu(0.0, 1.0, 0.0, 0.0);
  return positiveW(enu_ned * q * frd_flu);
}

double wrapAngle(double a) noexcept {
  a = std::remainder(a, 2.0 * M_PI);  // [−π, π]
  return a <= -M_PI ? a + 2.0 * M_PI : a;
}
double yawNedFromEnu(double yaw_enu) noexcept { return wrapAngle(M_PI / 2.0 - yaw_enu); }
double yawEnuFromNed(double yaw_ned) noexcept { return wrapAngle(M_PI / 2.0 - yaw_ned); }

Eigen::Quaterniond quaternionFromEuler(const Eigen::Vector3d& rpy) noexcept {
  return positiveW(Eigen::AngleAxisd(rpy.z(), Eigen::Vector3d::UnitZ()) *
                   Eigen::AngleAxisd(rpy.y(), Eigen::Vector3d::UnitY()) *
                   Eigen::AngleAxisd(rpy.x(), Eigen::Vector3d::UnitX()));
}

Eigen::Vector3d eulerFromQuaternion(const Eigen::Quaterniond& q) noexcept {
  const Eigen::Matrix3d R = q.normalized().toRotationMatrix();
  // R = Rz(ψ)Ry(θ)Rx(φ): R(2,0) = −sin θ; asin clamped against rounding beyond ±1.
  const double s = std::fmax(-1.0, std::fmin(1.0, -R(2, 0)));
  return {std::atan2(R(2, 1), R(2, 2)), std::asin(s), std::atan2(R(1, 0), R(0, 0))};
}

}  // namespace slung::bridge
