#pragma once
// Attitude geometry, the one source for every module (plant, inner loop, runner, SE(3) baseline,
// filter): Tait-Bryan angles (roll φ, pitch θ, yaw ψ) [rad] with R_WB = Rz(ψ)·Ry(θ)·Rx(φ), the
// thrust direction, the attitude that points the thrust along a vector, and the cable angles of a
// cable vector (docs/conventions.md). noexcept, allocation-free; W is ENU-like, z up.
#include <Eigen/Core>

namespace slung::model {

/// R_WB = Rz(ψ)·Ry(θ)·Rx(φ) from rpy = (φ, θ, ψ) [rad].
Eigen::Matrix3d rotationFromEuler(const Eigen::Vector3d& rpy) noexcept;

/// (φ, θ, ψ) [rad] of R in the convention above; θ ∈ [−π/2, π/2].
Eigen::Vector3d eulerFromRotation(const Eigen::Matrix3d& R) noexcept;

/// Body z axis in W, R_WB·e_z = (cos φ sin θ cos ψ + sin φ sin ψ, cos φ sin θ sin ψ − sin φ cos ψ,
/// cos φ cos θ): the thrust direction, without building R.
Eigen::Vector3d thrustDirection(double roll, double pitch, double yaw) noexcept;
inline Eigen::Vector3d thrustDirection(const Eigen::Vector3d& rpy) noexcept {
  return thrustDirection(rpy.x(), rpy.y(), rpy.z());
}

/// Attitude whose body z axis points along f (in W, any length > 0, f_z > 0) and whose yaw is
/// exactly ψ: with f' = Rz(−ψ)·f, θ = atan2(f'_x, f'_z), φ = atan2(−f'_y, sqrt(f'_x² + f'_z²)).
/// Returns (φ, θ, ψ).
Eigen::Vector3d attitudeFromThrustVector(const Eigen::Vector3d& f, double yaw) noexcept;

/// Cable angles (φ_l, θ_l) [rad] of a vector r from the attachment point to the payload, so that
/// r/|r| = cableDirection(φ_l, θ_l) (helpers.hpp): φ_l = atan2(r_y, −r_z),
/// θ_l = atan2(−r_x, sqrt(r_y² + r_z²)).
Eigen::Vector2d cableAngles(const Eigen::Vector3d& r) noexcept;

}  // namespace slung::model
