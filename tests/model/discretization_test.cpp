// Matrix exponential, Euler and ZOH discretisation, and the Euler-vs-ZOH prediction figures.
#include "slung/model/discretization.hpp"
#include "slung/model/helpers.hpp"
#include "slung/model/prediction_error.hpp"
#include "test_vehicles.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

namespace slung::model {
namespace {

// exp of [[0,−ωt],[ωt,0]] is a rotation by ωt, for norms that hit every Padé degree and squaring.
TEST(MatrixExponential, RotationGeneratorAtEveryDegree) {
  MatrixExponential<2> expm;
  for (double angle : {1e-3, 0.1, 0.5, 1.5, 4.0, 30.0, 200.0}) {
    Eigen::Matrix2d a, e;
    a << 0, -angle, angle, 0;
    ASSERT_TRUE(expm.compute(a, e));
    Eigen::Matrix2d ref;
    ref << std::cos(angle), -std::sin(angle), std::sin(angle), std::cos(angle);
    EXPECT_LT((e - ref).cwiseAbs().maxCoeff(), 1e-13 * std::max(1.0, angle)) << angle;
  }
}

TEST(MatrixExponential, DiagonalNilpotentAndInverse) {
  MatrixExponential<3> expm;
  Eigen::Matrix3d a = Eigen::Vector3d(-3.0, 0.5, 2.0).asDiagonal(), e;
  ASSERT_TRUE(expm.compute(a, e));
  EXPECT_NEAR(e(0, 0), std::exp(-3.0), 1e-15);
  EXPECT_NEAR(e(2, 2), std::exp(2.0), 1e-13);
  a << 0, 1, 2, 0, 0, 3, 0, 0, 0;  // nilpotent: exp = I + a + a²/2 exactly
  ASSERT_TRUE(expm.compute(a, e));
  const Eigen::Matrix3d ref = Eigen::Matrix3d::Identity() + a + 0.5 * a * a;
  EXPECT_LT((e - ref).cwiseAbs().maxCoeff(), 1e-14);
  // exp(a)·exp(−a) = I for a random dense matrix of norm ≈ 10 (squarings used).
  MatrixExponential<6> expm6;
  Eigen::Matrix<double, 6, 6> b = Eigen::Matrix<double, 6, 6>::Random() * 3.0, eb, ebm;
  ASSERT_TRUE(expm6.compute(b, eb));
  ASSERT_TRUE(expm6.compute(-b, ebm));
  EXPECT_LT((eb * ebm - Eigen::Matrix<double, 6, 6>::Identity()).cwiseAbs().maxCoeff(), 1e-9);
  a(0, 0) = std::nan("");
  EXPECT_FALSE(expm.compute(a, e));
}

// The block evaluation equals the plain exponential of the formed augmented matrix at norms
// that select every Padé degree and several squarings.
TEST(MatrixExponential, AugmentedBlocksEqualTheFullAugmentedMatrix) {
  VehicleParams p;
  p.payload_drag = 0.2;
  const LinearModel m = hoverLinearization(p);
  Eigen::Matrix<double, 12, 12> f = m.A;
  f(0, 3) = 0.7;  // break the sparsity a little
  Eigen::Matrix<double, 12, 4> g;
  g << m.B, m.c;
  g(1, 2) = -0.3;
  AugmentedExponential<12, 4> blocks;
  MatrixExponential<16> full;
  for (double T : {1e-4, 2e-3, 0.01, 0.03, 0.05, 0.15, 0.6, 3.0}) {
    Eigen::Matrix<double, 16, 16> aug = Eigen::Matrix<double, 16, 16>::Zero(), e;
    aug.topLeftCorner<12, 12>() = T * f;
    aug.topRightCorner<12, 4>() = T * g;
    ASSERT_TRUE(full.compute(aug, e));
    Eigen::Matrix<double, 12, 12> phi;
    Eigen::Matrix<double, 12, 4> gamma;
    ASSERT_TRUE(blocks.compute(T * f, T * g, phi, gamma));
    const double scale = std::max(1.0, e.cwiseAbs().maxCoeff());
    EXPECT_LT((phi - e.topLeftCorner<12, 12>()).cwiseAbs().maxCoeff(), 1e-13 * scale) << T;
    EXPECT_LT((gamma - e.topRightCorner<12, 4>()).cwiseAbs().maxCoeff(), 1e-13 * scale) << T;
    EXPECT_LT((e.bottomRightCorner<4, 4>() - Eigen::Matrix4d::Identity()).cwiseAbs().maxCoeff(), 1e-13);
  }
}

TEST(Discretization, EulerIsTheThesisFormula) {
  const LinearModel m = hoverLinearization(VehicleParams{});
  const DiscreteModel d = discretize(m, 0.05, Discretization::Euler);
  EXPECT_LT((d.A - (Eigen::Matrix<double, ix::N, ix::N>::Identity() + 0.05 * m.A)).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_LT((d.B - 0.05 * m.B).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_LT((d.c - 0.05 * m.c).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_DOUBLE_EQ(d.dt, 0.05);
}

// ZOH is exact for the linear system with constant input: compare with fine RK4 of ẋ = Ax+Bu+c,
// on the thesis's vehicle and on the other one (test_vehicles.hpp).
TEST(Discretization, ZohIsExactForTheLinearModel) {
  VehicleParams thesis;
  thesis.payload_drag = 0.2;
  VehicleParams other = test::otherVehicle();
  other.payload_drag = 0.3;
  other.pitch = {0.95, 0.13};
  for (const VehicleParams& p : {thesis, other}) {
    SCOPED_TRACE(p.cable_length);
    const LinearModel m = hoverLinearization(p);
    State x0;
    x0 << 0.1, -0.2, 1.0, 0.1, 0.2, 0.3, -0.1, 0.05, -0.2, 0.4, 0.05, -0.03;
    const Input u(0.1, -0.05, 25.0);
    for (double T : {0.01, 0.05, 0.15, 1.0}) {
      const DiscreteModel d = discretize(m, T, Discretization::ZeroOrderHold);
      State x = x0;
      const int n = 2000;
      const double h = T / n;
      auto f = [&](const State& s) -> State { return m.A * s + m.B * u + m.c; };
      for (int k = 0; k < n; ++k) {
        const State k1 = f(x), k2 = f(x + 0.5 * h * k1), k3 = f(x + 0.5 * h * k2), k4 = f(x + h * k3);
        x += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
      }
      const State zoh = d.A * x0 + d.B * u + d.c;
      EXPECT_LT((zoh - x).norm(), 1e-11 * std::max(1.0, x.norm())) << "T = " << T;
    }
    // Hover input keeps hover: the affine term is carried through.
    const DiscreteModel d = discretize(m, 0.05);
    EXPECT_LT((d.A * State::Zero() + d.B * hoverInput(p) + d.c).norm(), 1e-13);
  }
  Discretizer<ix::N, iu::N> disc(hoverLinearization(thesis));
  DiscreteModel out;
  EXPECT_FALSE(disc.discretize(0.0, out));
  EXPECT_FALSE(disc.discretize(std::nan(""), out));
}

// The measurement that picks the default (docs/model.md): 1 m cable, T = 50 ms, a swinging
// state, prediction with the hover model against RK4 of the nonlinear model.
TEST(Discretization, ZohPredictsBetterThanEulerAtFiftyMilliseconds) {
  const VehicleParams p;  // 2 kg, 0.5 kg, 1 m
  const Dynamics model(p);
  const LinearModel lin = hoverLinearization(p);
  State x0 = State::Zero();
  x0(ix::THETA_L) = 0.2;
  x0(ix::PHI_L) = -0.1;
  const Input u = hoverInput(p);
  const PredictionComparison euler =
      comparePrediction(model, discretize(lin, 0.05, Discretization::Euler), x0, u, 100);
  const PredictionComparison zoh =
      comparePrediction(model, discretize(lin, 0.05, Discretization::ZeroOrderHold), x0, u, 100);
  ASSERT_EQ(euler.status, ModelStatus::Ok);
  for (auto [name, c] : {std::pair{"euler", euler}, std::pair{"zoh", zoh}}) {
    std::printf("%-5s 1 step: pos %.3e m, angles %.3e rad | max over 100 steps: pos %.3e m, angles %.3e rad\n",
                name, c.one_step.position, c.one_step.angles, c.n_steps.position, c.n_steps.angles);
  }
  EXPECT_LT(zoh.one_step.state, euler.one_step.state);
  EXPECT_LT(zoh.n_steps.angles, 0.2 * euler.n_steps.angles);
  EXPECT_EQ(kDefaultDiscretization, Discretization::ZeroOrderHold);
}

}  // namespace
}  // namespace slung::model
