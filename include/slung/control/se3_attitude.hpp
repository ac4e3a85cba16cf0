#pragma once
// Attitude helpers of the SE(3) baseline: Tait-Bryan angles (docs/conventions.md: R_WB = Rz(ψ)·Ry(θ)·Rx(φ))
// and the conversion of a desired thrust vector + heading into the attitude set-point that the
// flight controller's inner loop tracks.
#include <Eigen/Core>

namespace slung::control {

/// R_WB = Rz(ψ)·Ry(θ)·Rx(φ) from (roll φ, pitch θ, yaw ψ) [rad].
Eigen::Matrix3d rotationFromRollPitchYaw(const Eigen::Vector3d& rpy) noexcept;

/// Body z axis in W, R_WB·e3 = (cos φ sin θ cos ψ + sin φ sin ψ, cos φ sin θ sin ψ − sin φ cos ψ,
/// cos φ cos θ), without building R.
Eigen::Vector3d bodyZFromRollPitchYaw(const Eigen::Vector3d& rpy) noexcept;

/// (roll φ, pitch θ, yaw ψ) [rad] of R in the Tait-Bryan convention above; θ ∈ [−π/2, π/2].
Eigen::Vector3d rollPitchYawFromRotation(const Eigen::Matrix3d& R) noexcept;

/// Desired attitude whose body z axis points along the thrust vector f (in W, any length > 0)
/// and whose Tait-Bryan yaw is exactly ψ_d: with f' = Rz(−ψ_d)·f,
///   θ_d = atan2(f'_x, f'_z),  φ_d = atan2(−f'_y, sqrt(f'_x² + f'_z²)).
/// This is Lee et al.'s desired rotation R_d = [b1_d b2_d b3_d], b3_d = f/|f|, with the heading
/// fixed in the yaw-pitch-roll sense (their b1_d is the projection of the heading direction onto
/// the plane ⟂ b3_d, which gives the same b3_d and a slightly different Tait-Bryan yaw when
/// tilted). Returns (φ_d, θ_d, ψ_d); f must be finite with f_z > 0 (the caller ensures it).
Eigen::Vector3d attitudeFromThrustVector(const Eigen::Vector3d& f, double yaw) noexcept;

}  // namespace slung::control
