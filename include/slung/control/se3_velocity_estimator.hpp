#pragma once
// Velocity estimate of the SE(3) baseline from position fixes alone (the measurement carries no
// velocity): a linear Kalman filter per world axis on [p, v] with the acceleration that the
// commanded thrust should produce as a known input,
//   p_{k+1} = p_k + dt·v_k + dt²/2·a_k,  v_{k+1} = v_k + dt·a_k,
//   a_k = F_{k}·R(φ, θ, ψ)·e3 / M_t − g·e3        (payload treated as extra mass only),
// driven by white acceleration noise of spectral density q (everything the model ignores: cable
// pull, drag, wind, thrust error), and y = p + noise (σ_p). Noise is isotropic and the axes are
// decoupled, so one 2×2 covariance serves all three axes. Fixed-size maths: no allocation.
#include "slung/common/validation.hpp"

#include <Eigen/Core>

namespace slung::control {

struct Se3VelocityEstimatorSettings {
  double position_std = 0.02;  ///< σ_p of a position fix [m], > 0; default 0.02 (RTK GPS class)
  /// q: spectral density of the unmodelled acceleration [m²/s³], > 0; default 0.5. Larger →
  /// less lag, more noise. The default tracks the cable's pull during a swing (≈ m_l·g·sin θ_l /
  /// m_uav ≈ 1 m/s²) within ≈ 0.1 s (filter bandwidth (q/(σ_p²·dt))^¼ ≈ 19 rad/s at 100 Hz).
  double accel_noise_psd = 0.5;
  /// σ_v at the first fix [m/s], > 0; default 0.3: the vehicle is expected to be about still
  /// when the controller starts; larger values let the first noisy fixes kick the estimate.
  double initial_velocity_std = 0.3;
  /// Drive the prediction with the commanded thrust's acceleration; default true (false: a
  /// constant-velocity model).
  bool use_thrust_input = true;
};

/// Every setting outside its range (slung/common/validation.hpp); empty when valid.
FieldErrors validate(const Se3VelocityEstimatorSettings& s);
/// Throws ValidationError when validate(s) is not empty; returns s.
const Se3VelocityEstimatorSettings& requireValid(const Se3VelocityEstimatorSettings& s);

class Se3VelocityEstimator {
 public:
  /// Throws ValidationError when the settings are invalid.
  explicit Se3VelocityEstimator(const Se3VelocityEstimatorSettings& settings = {});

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
  Se3VelocityEstimatorSettings settings_;
  Eigen::Vector3d p_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d v_ = Eigen::Vector3d::Zero();
  Eigen::Matrix2d P_ = Eigen::Matrix2d::Identity();
  bool initialised_ = false;
};

}  // namespace slung::control
