#pragma once
// Frame conversions between slung and MAVLink autopilots, all in one place.
//
//   slung:    world ENU (x east, y north, z up),   body FLU (x forward, y left, z up)
//   MAVLink:  world NED (x north, y east, z down), body FRD (x forward, y right, z down)
//
// World vectors (positions [m], velocities [m/s], accelerations): v_NED = (y, x, −z) of v_ENU,
// the same map both ways. Body vectors (specific force, rates, thrust): v_FRD = (x, −y, −z) of
// v_FLU, likewise. Attitudes as quaternions (w, x, y, z) rotating body → world:
//   q_NED←FRD = q_NED←ENU ⊗ q_ENU←FLU ⊗ q_FLU←FRD,  q_NED←ENU = (0, √½, √½, 0), q_FLU←FRD = (0, 1, 0, 0).
// Headings: ψ_NED = π/2 − ψ_ENU (east = 0 in ENU, = π/2 in NED). slung's Euler angles are
// (φ, θ, ψ) with R_ENU←FLU = Rz(ψ)·Ry(θ)·Rx(φ); in NED/FRD the same attitude has roll φ,
// pitch −θ and yaw π/2 − ψ (a nose-down pitch is positive about FLU's left axis, negative about
// FRD's right axis).
#include <Eigen/Core>
#include <Eigen/Geometry>

namespace slung::bridge {

/// World vector ENU → NED (and NED → ENU: the map is its own inverse).
Eigen::Vector3d nedFromEnu(const Eigen::Vector3d& v_enu) noexcept;
Eigen::Vector3d enuFromNed(const Eigen::Vector3d& v_ned) noexcept;
/// Body vector FLU → FRD (and FRD → FLU).
Eigen::Vector3d frdFromFlu(const Eigen::Vector3d& v_flu) noexcept;
Eigen::Vector3d fluFromFrd(const Eigen::Vector3d& v_frd) noexcept;

/// Attitude q_ENU←FLU → q_NED←FRD, and back. The result has w ≥ 0.
Eigen::Quaterniond nedFrdFromEnuFlu(const Eigen::Quaterniond& q_enu_flu) noexcept;
Eigen::Quaterniond enuFluFromNedFrd(const Eigen::Quaterniond& q_ned_frd) noexcept;

/// Heading ψ_NED = π/2 − ψ_ENU [rad], wrapped to (−π, π]; and back.
double yawNedFromEnu(double yaw_enu) noexcept;
double yawEnuFromNed(double yaw_ned) noexcept;
/// Angle wrapped to (−π, π] [rad].
double wrapAngle(double a) noexcept;

/// slung's Euler angles (φ, θ, ψ) [rad] ↔ q_ENU←FLU, R = Rz(ψ)·Ry(θ)·Rx(φ).
Eigen::Quaterniond quaternionFromEuler(const Eigen::Vector3d& rpy) noexcept;
Eigen::Vector3d eulerFromQuaternion(const Eigen::Quaterniond& q) noexcept;

}  // namespace slung::bridge
