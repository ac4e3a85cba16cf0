// The disturbance model is observable from position + attitude; the payload force that the
// header says was left out is not (together with the UAV force), which is why it was left out.
#include "linear_truth.hpp"
#include "test_vehicles.hpp"

#include <Eigen/Dense>
#include <gtest/gtest.h>

namespace {

using namespace slung;
using test::Mz;
using test::NZ;

int observabilityRank(const Eigen::MatrixXd& A, const Eigen::MatrixXd& H) {
  const int n = A.rows();
  Eigen::MatrixXd O(H.rows() * n, n);
  Eigen::MatrixXd Hk = H;
  for (int k = 0; k < n; ++k) {
    O.middleRows(k * H.rows(), H.rows()) = Hk;
    Hk = Hk * A;
  }
  // Scale columns so that the rank test is not fooled by units.
  for (int j = 0; j < n; ++j) O.col(j) /= std::max(O.col(j).norm(), 1e-300);
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(O);
  svd.setThreshold(1e-9);
  return static_cast<int>(svd.rank());
}

Eigen::MatrixXd measurementMatrix(int n, bool bias) {
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(5, n);
  H.block(0, 0, 3, 3).setIdentity();
  H(3, model::ix::THETA) = 1;
  H(4, model::ix::PHI) = 1;
  if (bias) {
    H(3, estimation::iz::B_THETA) = 1;
    H(4, estimation::iz::B_PHI) = 1;
  }
  return H;
}

/// A filter that has run one time update of `dt` seconds (its Φ is then the one for dt).
estimation::SwingEstimator afterOneStep(const model::VehicleParams& p, const estimation::EstimatorSettings& s,
                                        double dt) {
  estimation::SwingEstimator kf(p, s);
  kf.updateAttitude(0.0, 0.0, 0.0, 0.0);
  kf.updatePosition(0.0, Eigen::Vector3d(0, 0, 2));
  kf.predict(dt);
  return kf;
}

// On the filter's own discrete model Φ and its own measurement matrices (position fix with its
// latency term, attitude with the bias): the swing, the force and the attitude bias are
// observable. Φ for 0.2 s, so that its powers are far enough apart for a rank test (a 10 ms Φ is
// I + 0.01·A to first order); sampling does not lose observability here, since no two modes
// differ in frequency by a multiple of 2π/0.2 s. On both vehicles (test_vehicles.hpp).
TEST(Observability, SwingForceAndAttitudeBiasAreObservable) {
  estimation::EstimatorSettings s;
  s.estimate_attitude_bias = true;
  for (const model::VehicleParams& p : {model::VehicleParams{}, test::otherVehicle()}) {
    SCOPED_TRACE(p.cable_length);
    const estimation::SwingEstimator kf = afterOneStep(p, s, 0.2);
    ASSERT_DOUBLE_EQ(kf.lastTransition().dt, 0.2);
    Eigen::MatrixXd H(5, NZ);
    H << kf.positionMatrix(), kf.attitudeMatrix();
    // At one heading the attitude offset flown on and f_xy are one force: two directions are
    // unobservable (ObservabilityAcrossATurn: a turn separates them), every other state is.
    EXPECT_EQ(observabilityRank(kf.lastTransition().A, H), NZ - 2);
    // Without the attitude sample the tilt and the bias cannot be told apart from a force:
    // the rank drops (the test can fail).
    EXPECT_LT(observabilityRank(kf.lastTransition().A, kf.positionMatrix()), NZ);
  }
}

// The filter's Φ is the ZOH of the augmented model written out in linear_truth.hpp (hover
// linearisation + the force columns of the Lagrange equations), on both vehicles: the model the
// observability above holds for is the one the tests' truth runs on.
TEST(Observability, FiltersTransitionIsTheAugmentedModelsZoh) {
  for (const model::VehicleParams& p : {model::VehicleParams{}, test::otherVehicle()}) {
    SCOPED_TRACE(p.cable_length);
    const estimation::EstimatorSettings s;
    ASSERT_TRUE(s.estimate_force);
    const estimation::SwingEstimator kf = afterOneStep(p, s, 0.01);
    const auto expected =
        model::discretize(test::augmentedModel(p, true, s.estimate_attitude_offset), 0.01, s.discretization);
    EXPECT_LT((kf.lastTransition().A - expected.A).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_LT((kf.lastTransition().B - expected.B).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_LT((kf.lastTransition().c - expected.c).cwiseAbs().maxCoeff(), 1e-12);
  }
}

// The attitude offset the flight controller flies on turns with the UAV, the wind does not: from
// position and attitude over a hover at ψ = 0 and then one at ψ = π/2 every state is observable,
// the offset and f included (at one heading two directions are not).
TEST(Observability, ObservabilityAcrossATurn) {
  estimation::EstimatorSettings s;
  s.estimate_attitude_bias = true;
  const model::VehicleParams p;
  const auto stepAt = [&](double yaw) {
    estimation::SwingEstimator kf(p, s);
    kf.updateAttitude(0.0, 0.0, 0.0, yaw);
    kf.updatePosition(0.0, Eigen::Vector3d(0, 0, 2));
    kf.predict(0.2);
    return Eigen::MatrixXd(kf.lastTransition().A);
  };
  const Eigen::MatrixXd A0 = stepAt(0.0), A1 = stepAt(M_PI / 2);
  estimation::SwingEstimator kf(p, s);
  Eigen::MatrixXd H(5, NZ);
  H << kf.positionMatrix(), kf.attitudeMatrix();
  Eigen::MatrixXd O(2 * NZ * H.rows(), NZ);
  Eigen::MatrixXd M = Eigen::MatrixXd::Identity(NZ, NZ);
  for (int k = 0; k < 2 * NZ; ++k) {
    O.middleRows(k * H.rows(), H.rows()) = H * M;
    M = (k < NZ ? A0 : A1) * M;
  }
  for (int j = 0; j < NZ; ++j) O.col(j) /= std::max(O.col(j).norm(), 1e-300);
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(O);
  svd.setThreshold(1e-9);
  EXPECT_EQ(static_cast<int>(svd.rank()), NZ);
  EXPECT_EQ(observabilityRank(A0, H), NZ - 2);  // the same states at one heading
}

TEST(Observability, PayloadForceBesideUavForceIsNot) {
  const model::VehicleParams p;
  // 19 states: the 17 plus a force (x, y) on the payload: θ̈_l −= f/(m_l·l), φ̈_l += f/(m_l·l).
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(NZ + 2, NZ + 2);
  A.topLeftCorner(NZ, NZ) = test::augmentedModel(p, true).A;
  A(model::ix::DTHETA_L, NZ) = -1.0 / (p.payload_mass * p.cable_length);
  A(model::ix::DPHI_L, NZ + 1) = 1.0 / (p.payload_mass * p.cable_length);
  EXPECT_LT(observabilityRank(A, measurementMatrix(NZ + 2, false)), NZ + 2);
}

TEST(Observability, ForceMatrixMatchesThrustTilt) {
  // A UAV force along x acts like the thrust tilt M_t·g·θ (same columns of the hover model).
  const model::VehicleParams p;
  const estimation::SwingEstimator kf(p);
  const model::LinearModel lin = model::hoverLinearization(p);
  const double w = p.hoverThrust();
  for (int r : {int(model::ix::VX), int(model::ix::DTHETA_L)})
    EXPECT_NEAR(kf.forceInputMatrix()(r, 0), lin.A(r, model::ix::THETA) / w, 1e-12);
  for (int r : {int(model::ix::VY), int(model::ix::DPHI_L)})
    EXPECT_NEAR(kf.forceInputMatrix()(r, 1), -lin.A(r, model::ix::PHI) / w, 1e-12);
  EXPECT_NEAR(kf.forceInputMatrix()(model::ix::VZ, 2), lin.B(model::ix::VZ, model::iu::F), 1e-12);
}

}  // namespace
