// Velocity estimate of the SE(3) baseline from position fixes.
#include "slung/control/se3_velocity_estimator.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/LU>
#include <cmath>
#include <random>

namespace slung::control {
namespace {

TEST(Se3VelocityEstimator, IsUnbiasedAndConsistentWithItsCovarianceOnNoisyFixes) {
  Se3VelocityEstimatorSettings p;
  p.use_thrust_input = false;
  Se3VelocityEstimator est(p);
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0.0, p.position_std);
  // The truth is the filter's own process: white acceleration of density q (piecewise
  // constant over a step, variance q/dt) on top of a constant velocity.
  const double dt = 0.01;
  std::normal_distribution<double> accel(0.0, std::sqrt(p.accel_noise_psd / dt));
  Eigen::Vector3d x_true = Eigen::Vector3d::Zero(), v_true(1.5, -0.5, 0.2);
  est.reset(Eigen::Vector3d::Zero());
  Eigen::Vector3d err_sum = Eigen::Vector3d::Zero();
  double sq_sum = 0.0;
  int n = 0;
  for (int k = 1; k <= 3000; ++k) {  // 30 s at 100 Hz
    const Eigen::Vector3d a(accel(rng), accel(rng), accel(rng));
    x_true += dt * v_true + 0.5 * dt * dt * a;
    v_true += dt * a;
    est.predict(dt, Eigen::Vector3d::Zero());
    est.correct(x_true + Eigen::Vector3d(noise(rng), noise(rng), noise(rng)));
    if (k > 200) {
      const Eigen::Vector3d err = est.velocity() - v_true;
      err_sum += err;
      sq_sum += err.squaredNorm() / 3.0;
      ++n;
    }
  }
  // Unbiased, and the empirical per-axis variance matches the filter's P_vv (±35 %: samples
  // are strongly correlated, so the effective sample count is only a few hundred).
  EXPECT_LT((err_sum / n).norm(), 0.05);
  const double p_vv = est.covariance()(1, 1);
  EXPECT_NEAR(sq_sum / n, p_vv, 0.35 * p_vv);
}

TEST(Se3VelocityEstimator, KnownAccelerationRemovesTheLagOfAnAcceleratingVehicle) {
  const Eigen::Vector3d acc(3.0, 0.0, 0.0);
  auto finalError = [&](bool use_input) {
    Se3VelocityEstimatorSettings p;
    p.use_thrust_input = use_input;
    Se3VelocityEstimator est(p);
    est.reset(Eigen::Vector3d::Zero());
    for (int k = 1; k <= 200; ++k) {
      const double t = 0.01 * k;
      est.predict(0.01, acc);
      est.correct(0.5 * acc * t * t);  // noise-free fixes
    }
    return (est.velocity() - acc * 2.0).norm();
  };
  const double with_input = finalError(true);
  const double without = finalError(false);
  EXPECT_LT(with_input, 1e-3);
  EXPECT_GT(without, 0.05);  // a constant-velocity model lags a ramp in velocity
}

TEST(Se3VelocityEstimator, CovarianceStaysSymmetricPositiveDefinite) {
  Se3VelocityEstimator est;
  est.reset(Eigen::Vector3d::Zero());
  for (int k = 0; k < 1000; ++k) {
    est.predict(k % 7 == 0 ? 0.2 : 0.004, Eigen::Vector3d::Zero());  // irregular rate
    if (k % 3 == 0) est.correct(Eigen::Vector3d::Zero());
  }
  const Eigen::Matrix2d P = est.covariance();
  EXPECT_NEAR(P(0, 1), P(1, 0), 1e-15);
  EXPECT_GT(P(0, 0), 0.0);
  EXPECT_GT(P.determinant(), 0.0);
}

TEST(Se3VelocityEstimator, RejectsBadParametersNamingTheField) {
  Se3VelocityEstimatorSettings p;
  p.accel_noise_psd = 0.0;
  EXPECT_THAT(joinMessages(validate(p)),
              ::testing::HasSubstr("accel_noise_psd = 0 is out of range"));
  EXPECT_THROW(Se3VelocityEstimator{p}, std::invalid_argument);
}

}  // namespace
}  // namespace slung::control
