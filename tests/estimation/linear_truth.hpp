#pragma once
// Ground truth for the estimator tests: the augmented linear model (the filter's own continuous
// A, B, c, built independently here) propagated exactly (ZOH) with process noise drawn from the
// exact discrete covariance (Van Loan's method), and noisy measurements.
#include "slung/estimation/swing_estimator.hpp"
#include "slung/model/discretization.hpp"
#include "slung/model/linearization.hpp"
#include "slung/model/matrix_exponential.hpp"
#include "slung/model/helpers.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Core>

#include <map>
#include <random>

namespace slung::test {

namespace est = slung::estimation;
constexpr int NZ = est::kNumStates;
using Vz = Eigen::Matrix<double, NZ, 1>;
using Mz = Eigen::Matrix<double, NZ, NZ>;

/// Continuous augmented model: hover linearisation + the force on the UAV (docs/conventions.md
/// equations) + an attitude offset flown on at heading 0 (the thrust leans by −o: the force
/// M_t·g·(−o_θ, o_φ)).
inline model::ContinuousLinear<NZ, model::iu::N> augmentedModel(const model::VehicleParams& p,
                                                                 bool force, bool offset = false) {
  namespace ix = model::ix;
  const model::LinearModel lin = model::hoverLinearization(p);
  model::ContinuousLinear<NZ, model::iu::N> m;
  m.A.topLeftCorner<ix::N, ix::N>() = lin.A;
  m.B.topRows<ix::N>() = lin.B;
  m.c.head<ix::N>() = lin.c;
  if (force) {
    m.A(ix::VX, est::iz::FX) = 1.0 / p.uav_mass;
    m.A(ix::DTHETA_L, est::iz::FX) = 1.0 / (p.uav_mass * p.cable_length);
    m.A(ix::VY, est::iz::FY) = 1.0 / p.uav_mass;
    m.A(ix::DPHI_L, est::iz::FY) = -1.0 / (p.uav_mass * p.cable_length);
    m.A(ix::VZ, est::iz::FZ) = 1.0 / p.totalMass();
  }
  if (offset) {
    const double w = p.totalMass() * p.gravity;
    m.A(ix::VX, est::iz::O_THETA) = -w / p.uav_mass;
    m.A(ix::DTHETA_L, est::iz::O_THETA) = -w / (p.uav_mass * p.cable_length);
    m.A(ix::VY, est::iz::O_PHI) = w / p.uav_mass;
    m.A(ix::DPHI_L, est::iz::O_PHI) = -w / (p.uav_mass * p.cable_length);
  }
  return m;
}

/// Q_c of the settings (diagonal), as the filter documents it.
inline Mz continuousNoise(const est::EstimatorSettings& s) {
  Vz q = Vz::Zero();
  q.head<model::ix::N>() = s.process_std.cwiseAbs2();
  if (s.estimate_force) q.segment<3>(est::iz::FX) = s.force_std.cwiseAbs2();
  if (s.estimate_attitude_bias) q.segment<2>(est::iz::B_THETA) = s.attitude_bias_std.cwiseAbs2();
  if (s.estimate_attitude_offset) q.segment<2>(est::iz::O_THETA) = s.attitude_offset_std.cwiseAbs2();
  return q.asDiagonal();
}

/// Exact Q_d = ∫₀ᵀ e^{Aτ} Q_c e^{Aᵀτ} dτ (Van Loan 1978): exp([−A Q; 0 Aᵀ]·T) = [· Φ⁻¹Q_d; 0 Φᵀ].
inline Mz vanLoan(const Mz& A, const Mz& Qc, double T) {
  using M2 = Eigen::Matrix<double, 2 * NZ, 2 * NZ>;
  M2 big = M2::Zero();
  big.topLeftCorner<NZ, NZ>() = -A * T;
  big.topRightCorner<NZ, NZ>() = Qc * T;
  big.bottomRightCorner<NZ, NZ>() = A.transpose() * T;
  M2 e;
  model::MatrixExponential<2 * NZ> expm;
  expm.compute(big, e);
  const Mz phi = e.bottomRightCorner<NZ, NZ>().transpose();
  Mz q = phi * e.topRightCorner<NZ, NZ>();
  return 0.5 * (q + q.transpose());
}

/// Truth propagated step by step; noise-free when `noise` is false.
class LinearTruth {
 public:
  LinearTruth(const model::VehicleParams& p, const est::EstimatorSettings& s, unsigned seed)
      : model_(augmentedModel(p, s.estimate_force, s.estimate_attitude_offset)), qc_(continuousNoise(s)), rng_(seed) {}

  Vz z = Vz::Zero();
  bool noise = true;

  void step(double dt, const model::Input& u) {
    const auto d = model::discretize(model_, dt);
    Vz w = Vz::Zero();
    if (noise) {
      auto it = cache_.find(dt);
      if (it == cache_.end()) it = cache_.emplace(dt, Eigen::LDLT<Mz>(vanLoan(model_.A, qc_, dt))).first;
      const Eigen::LDLT<Mz>& ldlt = it->second;  // semi-definite safe
      Vz n;
      for (int i = 0; i < NZ; ++i) n(i) = normal_(rng_);
      const Vz sq = ldlt.vectorD().cwiseMax(0.0).cwiseSqrt();
      w = ldlt.transpositionsP().transpose() * (Mz(ldlt.matrixL()) * sq.cwiseProduct(n));
    }
    z = d.A * z + d.B * u + d.c + w;
  }
  double gauss() { return normal_(rng_); }
  const model::ContinuousLinear<NZ, model::iu::N>& model() const { return model_; }

 private:
  model::ContinuousLinear<NZ, model::iu::N> model_;
  Mz qc_;
  std::map<double, Eigen::LDLT<Mz>> cache_;
  std::mt19937 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
};

}  // namespace slung::test
