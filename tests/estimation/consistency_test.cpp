// Consistency on the linear model with known noise: the normalised estimation error squared
// (NEES) averaged over Monte-Carlo runs lies within its chi-square bounds; a filter told the
// wrong noise fails the same check (so the check has power).
#include "linear_truth.hpp"
#include "slung/model/helpers.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace {

using namespace slung;
using test::Mz;
using test::NZ;
using test::Vz;

/// Wilson–Hilferty approximation of the chi-square quantile for k degrees of freedom.
double chi2Quantile(double k, double z_score) {
  const double a = 2.0 / (9.0 * k);
  return k * std::pow(1.0 - a + z_score * std::sqrt(a), 3);
}

struct NeesResult {
  double mean = 0;           // over all steps and runs
  double fraction_inside = 0;  // steps whose run-average lies in the 95 % band
  double lo = 0, hi = 0;
};

NeesResult runMonteCarlo(const estimation::EstimatorSettings& truth_settings,
                         const estimation::EstimatorSettings& filter_settings, int runs, int steps) {
  const model::VehicleParams params;
  std::vector<double> nees(steps, 0.0);
  std::mt19937 jitter(7);
  std::uniform_int_distribution<int> pick(0, 2);
  const double dts[3] = {0.008, 0.010, 0.012};  // asynchronous, jittered ticks
  for (int r = 0; r < runs; ++r) {
    test::LinearTruth truth(params, truth_settings, 100 + r);
    estimation::SwingEstimator kf(params, filter_settings);
    // Start both from the filter's prior: truth drawn from N(ẑ₀, P₀).
    Mz p0 = Mz::Zero();
    Vz sd = Vz::Zero();
    sd << 0.01, 0.01, 0.01, 0.1, 0.1, 0.2, 0.2, 0.2, 0.3, 0.3, 0.02, 0.02, 0.5, 0.5, 0.5, 0.01, 0.01,
        0.01, 0.01;
    if (!filter_settings.estimate_force) sd.segment<3>(estimation::iz::FX).setZero();
    if (!filter_settings.estimate_attitude_bias) sd.segment<2>(estimation::iz::B_THETA).setZero();
    if (!filter_settings.estimate_attitude_offset) sd.segment<2>(estimation::iz::O_THETA).setZero();
    p0.diagonal() = sd.cwiseAbs2();
    Vz z0 = Vz::Zero();
    z0(model::ix::Z) = 2.0;
    for (int i = 0; i < NZ; ++i) truth.z(i) = z0(i) + sd(i) * truth.gauss();
    model::Input u = model::hoverInput(params);
    kf.setEstimate(0.0, z0, p0, u);
    double t = 0.0, next_position = 0.1;
    for (int k = 0; k < steps; ++k) {
      const double dt = dts[pick(jitter)];
      // A gentle excitation so the swing is not only noise.
      u(model::iu::THETA_D) = 0.05 * std::sin(2.0 * t);
      u(model::iu::PHI_D) = 0.05 * std::cos(1.3 * t);
      truth.step(dt, u);
      t += dt;
      const Eigen::Vector2d att(truth.z(model::ix::THETA) + truth.z(estimation::iz::B_THETA) +
                                    filter_settings.attitude_std(0) * truth.gauss(),
                                truth.z(model::ix::PHI) + truth.z(estimation::iz::B_PHI) +
                                    filter_settings.attitude_std(1) * truth.gauss());
      EXPECT_TRUE(estimation::accepted(kf.updateAttitude(t, att(1), att(0), 0.0)));
      if (t >= next_position) {  // position slower than attitude (10 Hz vs ~100 Hz)
        next_position += 0.1;
        Eigen::Vector3d p = truth.z.head<3>();
        for (int i = 0; i < 3; ++i) p(i) += filter_settings.position_std(i) * truth.gauss();
        EXPECT_TRUE(estimation::accepted(kf.updatePosition(t, p)));
      }
      EXPECT_TRUE(estimation::accepted(kf.predict(t, u)));
      // NEES over the states the filter carries (disabled disturbance states are fixed at 0).
      Vz e = truth.z - kf.augmentedState();
      std::vector<int> idx;
      for (int i = 0; i < NZ; ++i)
        if (kf.covariance()(i, i) > 0.0) idx.push_back(i);
      Eigen::MatrixXd P(idx.size(), idx.size());
      Eigen::VectorXd ee(idx.size());
      for (std::size_t i = 0; i < idx.size(); ++i) {
        ee(i) = e(idx[i]);
        for (std::size_t j = 0; j < idx.size(); ++j) P(i, j) = kf.covariance()(idx[i], idx[j]);
      }
      nees[k] += ee.dot(P.ldlt().solve(ee)) / runs;
    }
  }
  int dof = 12 + (filter_settings.estimate_force ? 3 : 0) + (filter_settings.estimate_attitude_bias ? 2 : 0) +
            (filter_settings.estimate_attitude_offset ? 2 : 0);
  NeesResult res;
  res.lo = chi2Quantile(dof * runs, -1.96) / runs;
  res.hi = chi2Quantile(dof * runs, 1.96) / runs;
  int inside = 0;
  for (double v : nees) {
    res.mean += v / steps;
    if (v >= res.lo && v <= res.hi) ++inside;
  }
  res.fraction_inside = double(inside) / steps;
  return res;
}

estimation::EstimatorSettings fullSettings() {
  estimation::EstimatorSettings s;
  s.estimate_force = true;
  s.estimate_attitude_bias = true;
  return s;
}

TEST(Consistency, NeesWithinChiSquareBoundsOverMonteCarloRuns) {
  const auto s = fullSettings();
  const NeesResult r = runMonteCarlo(s, s, 40, 300);
  // 95 % band per step: about 5 % of the steps fall outside by chance.
  EXPECT_GE(r.fraction_inside, 0.85) << "mean NEES " << r.mean << " band [" << r.lo << ", " << r.hi << "]";
  EXPECT_GT(r.mean, r.lo);
  EXPECT_LT(r.mean, r.hi);
}

TEST(Consistency, DefaultSettingsAreConsistentToo) {
  const estimation::EstimatorSettings s;  // force on, bias off
  const NeesResult r = runMonteCarlo(s, s, 40, 300);
  EXPECT_GE(r.fraction_inside, 0.85) << "mean NEES " << r.mean;
}

TEST(Consistency, WrongProcessNoiseIsDetected) {
  // The truth is 10× noisier than the filter believes: the NEES must leave its band.
  auto truth = fullSettings();
  truth.process_std *= 10.0;
  const NeesResult r = runMonteCarlo(truth, fullSettings(), 20, 200);
  EXPECT_GT(r.mean, r.hi);
  EXPECT_LT(r.fraction_inside, 0.5);
}

}  // namespace
