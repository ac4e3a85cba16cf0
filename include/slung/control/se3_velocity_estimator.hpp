#pragma once
// Velocity estimate of the SE(3) baseline from position fixes alone (the measurement carries no
// velocity): a linear Kalman filter per world axis on [p, v] with the acceleration that the
// commanded thrust should produce as a known input,
//   p_{k+1} = p_k + dt·v_k + dt²/2·a_k,  v_{k+1} = v_k + dt·a_k,
//   a_k = F_{k}·R(φ, θ, ψ)·e3 / M_t − g·e3        (payload treated as extra mass only),
// driven by white acceleration noise of spectral density q (everything the model ignores: cable
// pull, drag, wind, thrust error), and y = p + noise (σ_p). Noise is isotropic and the axes are
// decoupled, so one 2×2 covariance serves all three axes. Fixed-size maths: no allocation.
#include <Eigen/Core>

#include <string>

namespace slung::control {

struct Se3VelocityEstimatorParams {
  double position_noise_std = 0.02;  ///< σ_p [m] of a position fix (RTK GPS class), > 0
  /// q [m²/s³]: spectral density of the unmodelled acceleration, > 0. Larger → less lag, more
  /// noise. Default: the cable's pull during a swing (≈ m_l·g·sin θ_l / m_uav ≈ 1 m/s²) is
  /// tracked within ≈ 0.1 s (filter bandwidth (q/(σ_p²·dt))^¼ ≈ 19 rad/s at 100 Hz fixes).
  double accel_noise_psd = 0.5;
  /// σ_v [m/s] at the first fix, > 0: the vehicle is expected to be about still when the
  /// controller starts; larger values let the first noisy fixes kick the velocity estimate.
  double initial_velocity_std = 0.3;
  bool use_thrust_input = true;  ///< false: constant-velocity model (input a_k ignored)
};

/// "" when valid, else a message naming the field, its value and the allowed range.
std::string validationError(const Se3VelocityEstimatorParams& p);

class Se3VelocityEstimator {
 public:
  explicit Se3VelocityEstimator(const Se3VelocityEstimatorParams& params = {});

  /// Starts at position p [m] with zero velocity.
  void reset(const Eigen::Vector3d& p) noexcept;
  bool initialised() const { return initialised_; }
  /// Propagates by dt [s] ≥ 0 with the known acceleration a [m/s²] (ignored unless
  /// use_thrust_input).
  void predict(double dt, const Eigen::Vector3d& a) noexcept;
  /// Fuses a position fix y [m] (finite).
  void correct(const Eigen::Vector3d& y) noexcept;

  const Eigen::Vector3d& position() const { return p_; }
  const Eigen::Vector3d& velocity() const { return v_; }
  /// Per-axis covariance of [p, v] (same for every axis).
  const Eigen::Matrix2d& covariance() const { return P_; }

 private:
  Se3VelocityEstimatorParams params_;
  Eigen::Vector3d p_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d v_ = Eigen::Vector3d::Zero();
  Eigen::Matrix2d P_ = Eigen::Matrix2d::Identity();
  bool initialised_ = false;
};

}  // namespace slung::control
