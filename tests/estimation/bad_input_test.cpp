// Each bad input gives its status, changes nothing it should not, and the filter stays usable.
#include "slung/estimation/swing_estimator.hpp"
#include "slung/model/helpers.hpp"

#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace {

using namespace slung;
using estimation::EstimatorStatus;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

struct Running {
  model::VehicleParams p;
  estimation::SwingEstimator kf{p};
  double t = 0.0;
  /// 1 s of nominal hover at 100 Hz / 10 Hz.
  void fly(double seconds) {
    const int n = static_cast<int>(std::lround(seconds / 0.01));
    for (int k = 0; k < n; ++k) {
      t += 0.01;
      EXPECT_TRUE(estimation::accepted(kf.updateAttitude(t, 0.0, 0.0, 0.0)));
      if (k % 10 == 0) {
        EXPECT_TRUE(estimation::accepted(kf.updatePosition(t, Eigen::Vector3d(1, 2, 3))));
      }
      EXPECT_TRUE(estimation::accepted(kf.predict(t, model::hoverInput(p))));
    }
  }
};

TEST(BadInput, FirstSamplesInitialise) {
  Running r;
  EXPECT_FALSE(r.kf.ready());
  EXPECT_EQ(r.kf.updatePosition(0.0, Eigen::Vector3d(1, 2, 3)), EstimatorStatus::Initialised);
  EXPECT_FALSE(r.kf.ready());
  EXPECT_EQ(r.kf.updateAttitude(0.0, 0.01, 0.02, 0.0), EstimatorStatus::Initialised);
  EXPECT_TRUE(r.kf.ready());
  EXPECT_DOUBLE_EQ(r.kf.state()(model::ix::X), 1.0);
  EXPECT_DOUBLE_EQ(r.kf.state()(model::ix::THETA), 0.02);
  EXPECT_EQ(r.kf.updatePosition(0.1, Eigen::Vector3d(1, 2, 3)), EstimatorStatus::Ok);
}

TEST(BadInput, NonFiniteIsRejectedAndChangesNothing) {
  Running r;
  r.fly(1.0);
  const auto z = r.kf.augmentedState();
  const auto P = r.kf.covariance();
  const double t = r.kf.time();
  EXPECT_EQ(r.kf.updatePosition(r.t + 0.01, Eigen::Vector3d(kNaN, 0, 0)), EstimatorStatus::RejectedNonFinite);
  EXPECT_EQ(r.kf.updatePosition(kInf, Eigen::Vector3d(0, 0, 0)), EstimatorStatus::RejectedNonFinite);
  EXPECT_EQ(r.kf.updateAttitude(r.t + 0.01, 0.0, kInf, 0.0), EstimatorStatus::RejectedNonFinite);
  EXPECT_EQ(r.kf.updateAttitude(r.t + 0.01, 0.0, 0.0, kNaN), EstimatorStatus::RejectedNonFinite);
  model::Input u = model::hoverInput(r.p);
  u(model::iu::F) = kNaN;
  EXPECT_EQ(r.kf.predict(r.t + 0.01, u), EstimatorStatus::RejectedNonFinite);
  EXPECT_EQ(r.kf.predict(kNaN), EstimatorStatus::RejectedNonFinite);
  EXPECT_EQ(r.kf.augmentedState(), z);
  EXPECT_EQ(r.kf.covariance(), P);
  EXPECT_EQ(r.kf.time(), t);
  EXPECT_EQ(r.kf.counters().rejected_non_finite, 6);
  r.fly(0.5);
  EXPECT_TRUE(r.kf.state().allFinite());
  EXPECT_NEAR(r.kf.state()(model::ix::X), 1.0, 0.01);
}

TEST(BadInput, TimeBackwardsIsRejected) {
  Running r;
  r.fly(1.0);
  const auto z = r.kf.augmentedState();
  EXPECT_EQ(r.kf.updatePosition(r.t - 0.05, Eigen::Vector3d(1, 2, 3)), EstimatorStatus::RejectedTimeBackwards);
  EXPECT_EQ(r.kf.updateAttitude(r.t - 0.001, 0, 0, 0), EstimatorStatus::RejectedTimeBackwards);
  EXPECT_EQ(r.kf.predict(r.t - 1.0, model::hoverInput(r.p)), EstimatorStatus::RejectedTimeBackwards);
  EXPECT_EQ(r.kf.augmentedState(), z);
  r.fly(0.5);
  EXPECT_EQ(r.kf.counters().rejected_time_backwards, 3);
}

TEST(BadInput, RepeatedTimestampIsRejectedPerSensor) {
  Running r;
  r.fly(1.0);
  // The last tick fused both sensors at r.t: a second sample with that stamp is a duplicate.
  EXPECT_EQ(r.kf.updateAttitude(r.t, 0.0, 0.0, 0.0), EstimatorStatus::RepeatedTimestamp);
  // Position was last fused at an earlier tick; a new fix at the filter's time is fine.
  EXPECT_EQ(r.kf.updatePosition(r.t, Eigen::Vector3d(1, 2, 3)), EstimatorStatus::Ok);
  EXPECT_EQ(r.kf.updatePosition(r.t, Eigen::Vector3d(1, 2, 3)), EstimatorStatus::RepeatedTimestamp);
  // A command at the same time just replaces the held input.
  EXPECT_EQ(r.kf.predict(r.t, model::hoverInput(r.p)), EstimatorStatus::Ok);
}

// The start is hovering at rest (start_at_rest); a gap forgets: velocity and swing go back to
// initial_std's deviations, not to the at-rest ones.
TEST(BadInput, TheStartIsAtRestAndAGapForgets) {
  const estimation::EstimatorSettings defaults;
  for (const bool at_rest : {true, false}) {
    estimation::EstimatorSettings s;
    s.start_at_rest = at_rest;
    estimation::SwingEstimator kf(model::VehicleParams{}, s);
    const auto sd = [&](int i) { return std::sqrt(kf.covariance()(i, i)); };
    EXPECT_DOUBLE_EQ(sd(model::ix::VY), at_rest ? defaults.at_rest_velocity_std : defaults.initial_velocity_std);
    EXPECT_DOUBLE_EQ(sd(model::ix::THETA_L), at_rest ? defaults.at_rest_swing_std : defaults.initial_swing_std);
    EXPECT_DOUBLE_EQ(sd(model::ix::DPHI_L), at_rest ? defaults.at_rest_swing_rate_std : defaults.initial_swing_rate_std);
    EXPECT_DOUBLE_EQ(sd(estimation::iz::FX), defaults.initial_force_std);  // the force: as wide either way
    kf.updateAttitude(0.0, 0.0, 0.0, 0.0);
    kf.updatePosition(0.0, Eigen::Vector3d(0, 0, 2));
    EXPECT_EQ(kf.updateAttitude(2.0, 0.0, 0.0, 0.0), EstimatorStatus::GapReset);
    EXPECT_DOUBLE_EQ(sd(model::ix::VX), defaults.initial_velocity_std);
    EXPECT_DOUBLE_EQ(sd(model::ix::PHI_L), defaults.initial_swing_std);
  }
}

TEST(BadInput, GapOfSecondsResetsAndRecovers) {
  Running r;
  r.fly(5.0);
  const double var_before = r.kf.covariance()(model::ix::THETA_L, model::ix::THETA_L);
  r.t += 3.0;  // three seconds without anything
  EXPECT_EQ(r.kf.updateAttitude(r.t, 0.0, 0.0, 0.0), EstimatorStatus::GapReset);
  EXPECT_EQ(r.kf.counters().gap_reset, 1);
  EXPECT_GT(r.kf.covariance()(model::ix::THETA_L, model::ix::THETA_L), 10 * var_before);
  EXPECT_DOUBLE_EQ(r.kf.state()(model::ix::VX), 0.0);
  r.fly(5.0);
  EXPECT_NEAR(r.kf.state()(model::ix::X), 1.0, 0.02);
  EXPECT_NEAR(r.kf.payloadAngles().norm(), 0.0, 0.01);
  EXPECT_LT(r.kf.covariance()(model::ix::THETA_L, model::ix::THETA_L), 2 * var_before);
}

TEST(BadInput, CovarianceStaysSymmetricPositiveDefiniteOverLongRuns) {
  Running r;
  r.fly(300.0);  // 5 minutes at 100 Hz
  const auto& P = r.kf.covariance();
  EXPECT_EQ((P - P.transpose()).cwiseAbs().maxCoeff(), 0.0);
  // Positive definite on the carried states (the attitude-bias states are off by default).
  const Eigen::Matrix<double, 15, 15> Pc = P.topLeftCorner<15, 15>();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 15, 15>> eig(Pc);
  EXPECT_GT(eig.eigenvalues().minCoeff(), 0.0);
  EXPECT_EQ(r.kf.counters().covariance_reset, 0);
}

TEST(BadInput, ResetReturnsToConstructedState) {
  Running r;
  r.fly(1.0);
  r.kf.reset();
  EXPECT_FALSE(r.kf.ready());
  EXPECT_TRUE(std::isnan(r.kf.time()));
  EXPECT_EQ(r.kf.updatePosition(5.0, Eigen::Vector3d(0, 0, 0)), EstimatorStatus::Initialised);
}

}  // namespace
