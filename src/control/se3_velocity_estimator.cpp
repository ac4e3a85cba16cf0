#include "slung/control/se3_velocity_estimator.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace slung::control {

FieldErrors validate(const Se3VelocityEstimatorSettings& s) {
  FieldChecker c;
  c.positive("position_std", s.position_std, "m");
  c.positive("accel_noise_psd", s.accel_noise_psd, "m^2/s^3");
  c.positive("initial_velocity_std", s.initial_velocity_std, "m/s");
  return c.take();
}

const Se3VelocityEstimatorSettings& requireValid(const Se3VelocityEstimatorSettings& s) {
  throwIfInvalid("Se3VelocityEstimatorSettings", validate(s));
  return s;
}

Se3VelocityEstimator::Se3VelocityEstimator(const Se3VelocityEstimatorSettings& settings)
    : settings_(requireValid(settings)) {}

void Se3VelocityEstimator::reset(const Eigen::Vector3d& p) noexcept {
  p_ = p;
  v_.setZero();
  const double sp = settings_.position_std, sv = settings_.initial_velocity_std;
  P_ << sp * sp, 0.0, 0.0, sv * sv;
  initialised_ = true;
}

void Se3VelocityEstimator::predict(double dt, const Eigen::Vector3d& a) noexcept {
  if (!initialised_ || !(dt > 0.0)) return;
  if (settings_.use_thrust_input && a.allFinite()) {
    p_ += dt * v_ + 0.5 * dt * dt * a;
    v_ += dt * a;
  } else {
    p_ += dt * v_;
  }
  // P ← F P Fᵀ + Q, F = [1 dt; 0 1], Q = q·[dt³/3 dt²/2; dt²/2 dt] (white-acceleration model).
  Eigen::Matrix2d F;
  F << 1.0, dt, 0.0, 1.0;
  Eigen::Matrix2d Q;
  const double q = settings_.accel_noise_psd;
  Q << q * dt * dt * dt / 3.0, q * dt * dt / 2.0, q * dt * dt / 2.0, q * dt;
  P_ = F * P_ * F.transpose() + Q;
}

void Se3VelocityEstimator::correct(const Eigen::Vector3d& y) noexcept {
  if (!initialised_) {
    reset(y);
    return;
  }
  // Scalar update per axis, H = [1 0]: S = P00 + R, K = P(:,0)/S.
  const double r = settings_.position_std * settings_.position_std;
  const double S = P_(0, 0) + r;
  const Eigen::Vector2d K = P_.col(0) / S;
  const Eigen::Vector3d innovation = y - p_;
  p_ += K(0) * innovation;
  v_ += K(1) * innovation;
  // Joseph form keeps P symmetric positive definite under round-off.
  Eigen::Matrix2d IKH = Eigen::Matrix2d::Identity();
  IKH.col(0) -= K;
  P_ = IKH * P_ * IKH.transpose() + r * K * K.transpose();
}

}  // namespace slung::control
