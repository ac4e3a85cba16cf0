#pragma once
// Heading handling. The 12-state model is linearised at ψ = 0 (thesis 5.1), where body pitch and
// roll tilt the thrust in W's x and y. At any other heading the estimator works with the
// "world-aligned tilt": the (θ_W, φ_W) that point the thrust the same way with ψ = 0,
//   Rz(ψ)·Ry(θ)·Rx(φ)·e_z = Ry(θ_W)·Rx(φ_W)·e_z,
// so positions, velocities, payload angles and forces stay in W and the heading never enters the
// linear model. The inner loop is modelled per world axis, which is exact when the pitch and roll
// loops are alike and the heading changes slowly. At ψ = 0, (θ_W, φ_W) = (θ, φ).
// The MPC computes (θ_W,d, φ_W,d) and converts back with bodyFromWorldTilt at the current ψ.
#include "slung/model/state.hpp"

#include <Eigen/Core>

namespace slung::estimation {

/// (θ_W, φ_W) [rad] of attitude (roll φ, pitch θ, yaw ψ) [rad]. Allocation-free.
Eigen::Vector2d worldTiltFromBody(double roll, double pitch, double yaw) noexcept;

/// Inverse: body (pitch θ, roll φ) [rad] that give world tilt (θ_W, φ_W) at heading ψ.
Eigen::Vector2d bodyFromWorldTilt(double theta_w, double phi_w, double yaw) noexcept;

/// The model input u = (θ_W,d, φ_W,d, F) of a flight-controller command: the world-aligned tilt
/// [rad] of (roll_d, pitch_d) [rad] at heading ψ [rad], and the collective thrust F [N] as is.
/// The one command → input conversion: SlungController converts at the command's heading,
/// SwingEstimator::commandToInput (ObservedController) at the last measured one. Allocation-free.
model::Input inputFromCommand(double roll_d, double pitch_d, double yaw, double thrust) noexcept;

}  // namespace slung::estimation
