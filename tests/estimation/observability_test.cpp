// The disturbance model is observable from position + attitude; the payload force that the
// header says was left out is not (together with the UAV force), which is why it was left out.
#include "linear_truth.hpp"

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

TEST(Observability, SwingForceAndAttitudeBiasAreObservable) {
  const model::VehicleParams p;
  const Eigen::MatrixXd A = test::augmentedModel(p, true).A;
  EXPECT_EQ(observabilityRank(A, measurementMatrix(NZ, true)), NZ);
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
