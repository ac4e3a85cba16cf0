// The GLR jump detector on a double integrator (position measured, velocity jumps): without
// noise its fit is exact — the right onset wins, ν̂ is the true jump and the corrected filter
// state is the true state; with noise the statistic of "no jump" stays near its χ² mean.
#include "slung/estimation/jump_detector.hpp"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>

#include <random>

namespace {

using Detector = slung::estimation::JumpDetector<2, 1, 4>;
using Mat2 = Eigen::Matrix2d;
using Vec2 = Eigen::Vector2d;

struct Filter {  // a fixed-gain-free Kalman filter on p̈ = w, y = p + v
  Vec2 z = Vec2::Zero();
  Mat2 P = Mat2::Identity() * 1e-2;
  Mat2 Phi = (Mat2() << 1.0, 0.1, 0.0, 1.0).finished();
  Mat2 Q = (Mat2() << 1e-6, 0.0, 0.0, 1e-4).finished();
  Eigen::Matrix<double, 1, 2> H = (Eigen::Matrix<double, 1, 2>() << 1.0, 0.0).finished();
  double R = 1e-4;

  void predict(Detector& d) {
    z = Phi * z;
    P = Phi * P * Phi.transpose() + Q;
    d.propagate(Phi);
  }
  void update(double y, Detector& d) {
    Eigen::Matrix<double, 1, 1> S = H * P * H.transpose();
    S(0, 0) += R;
    const Eigen::LLT<Eigen::Matrix<double, 1, 1>> llt(S);
    const Eigen::Matrix<double, 2, 1> K = P * H.transpose() / S(0, 0);
    const Eigen::Matrix<double, 1, 1> r(y - H * z);
    d.observe<1>(r, H, K, llt);
    z += K * r(0);
    P = (Mat2::Identity() - K * H) * P;
  }
};

TEST(JumpDetector, NoiseFreeJumpIsFittedExactly) {
  Detector d((Eigen::Vector2d() << 0.0, 1.0).finished());  // a jump of the velocity
  Filter f;
  Vec2 truth = Vec2::Zero();  // the filter starts exact: any innovation is the jump's
  const double jump = 0.7;
  const int k_jump = 6;
  for (int k = 0; k < 12; ++k) {
    const double t = 0.1 * k;
    truth = f.Phi * truth;
    f.predict(d);
    if (k == k_jump) truth(1) += jump;  // the jump lands just before this step's measurement
    d.open(t, 0.15);                   // onsets at 0, 0.2, 0.4, 0.6, 0.8, 1.0 (the last 4 kept)
    f.update(truth(0), d);
  }
  int i = -1;
  const double l = d.best(&i);
  ASSERT_GE(i, 0);
  EXPECT_NEAR(d.onset(i), 0.6, 1e-12);  // the true onset wins
  EXPECT_GT(l, 100.0);
  const Mat2 P_before = f.P;
  const auto nu = d.apply(i, f.z, f.P);
  EXPECT_NEAR(nu(0), jump, 1e-9);
  EXPECT_NEAR(f.z(0), truth(0), 1e-9);
  EXPECT_NEAR(f.z(1), truth(1), 1e-9);
  EXPECT_GT(f.P(1, 1), P_before(1, 1));  // the fit's uncertainty is added
  EXPECT_EQ(d.best(&i), 0.0);            // and every hypothesis cleared
  EXPECT_EQ(i, -1);
}

TEST(JumpDetector, WithoutAJumpTheStatisticIsChiSquare) {
  // Consistent data (the filter's own noise): l of a fixed-onset hypothesis is χ²(1), mean 1.
  std::mt19937 rng(3);
  std::normal_distribution<double> n01(0.0, 1.0);
  double sum = 0.0;
  const int trials = 400;
  for (int trial = 0; trial < trials; ++trial) {
    Detector d((Eigen::Vector2d() << 0.0, 1.0).finished());
    Filter f;
    Vec2 truth(std::sqrt(f.P(0, 0)) * n01(rng), std::sqrt(f.P(1, 1)) * n01(rng));
    for (int k = 0; k < 20; ++k) {
      truth = f.Phi * truth;
      truth(0) += std::sqrt(f.Q(0, 0)) * n01(rng);
      truth(1) += std::sqrt(f.Q(1, 1)) * n01(rng);
      f.predict(d);
      d.open(0.0, 1.0);  // one hypothesis, opened at the first step only
      f.update(truth(0) + std::sqrt(f.R) * n01(rng), d);
    }
    int i = -1;
    sum += d.best(&i);
  }
  EXPECT_NEAR(sum / trials, 1.0, 0.25);  // 400 samples of χ²(1): standard error 0.07
}

}  // namespace
