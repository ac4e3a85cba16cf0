#pragma once
// Generalised likelihood ratio (GLR) detector for a jump in a Kalman filter's state (Willsky &
// Jones, "A generalized likelihood ratio approach to the detection and estimation of jumps in
// linear systems", IEEE TAC 1976), used by the swing estimator for a knock on the payload.
//
// Hypothesis "at time θ the true state jumped by E·ν" (E: N×J directions, ν unknown). The filter
// itself keeps running as if nothing happened; a jump then shows in its state error as F_k·ν
// and in its innovations as G_k·ν with, for every time update Φ and measurement update (H, K):
//   F ← Φ F  (predict),   G = H F,   F ← F − K G  (update),   F = E at θ.
// Over the innovations r_k (covariance S_k) since θ the log-likelihood ratio of "jump ν̂" against
// "no jump" is l = bᵀ C⁻¹ b with b = Σ Gᵀ S⁻¹ r, C = Σ Gᵀ S⁻¹ G, maximised by ν̂ = C⁻¹ b
// (least squares, covariance C⁻¹). Without a jump l is χ²(J)-distributed, so a threshold on l
// is a false-alarm rate. A detected jump corrects the filter: z += F ν̂, P += F C⁻¹ Fᵀ, i.e.
// by its estimated size — not by raising a variance and letting the next samples re-fit it,
// which on noisy samples overshoots.
//
// The onset θ is unknown: a hypothesis is opened every `spacing` seconds and the last K are
// kept (a window of K·spacing). Fixed sizes, no allocation.
#include <Eigen/Cholesky>
#include <Eigen/Core>

#include <array>
#include <limits>

namespace slung::estimation {

template <int N, int J, int K>
class JumpDetector {
 public:
  using Directions = Eigen::Matrix<double, N, J>;
  using StateVec = Eigen::Matrix<double, N, 1>;
  using StateCov = Eigen::Matrix<double, N, N>;
  using JumpVec = Eigen::Matrix<double, J, 1>;

  /// E [N×J]: the directions a jump can take (columns of the identity for chosen states).
  explicit JumpDetector(const Directions& E = Directions::Zero()) : E_(E) { clear(); }

  /// Forgets every hypothesis (after a correction, a reset, or outside the watched regime).
  void clear() noexcept {
    for (Hypothesis& h : hyp_) h.active = false;
    last_open_ = -std::numeric_limits<double>::infinity();
  }

  /// Opens "the jump happened at t" if the newest hypothesis is at least `spacing` [s] old,
  /// replacing the oldest. Call after the time update to t, before t's measurement updates.
  void open(double t, double spacing) noexcept {
    if (t - last_open_ < spacing) return;
    Hypothesis& h = hyp_[next_];
    next_ = (next_ + 1) % K;
    h.F = E_;
    h.b.setZero();
    h.C.setZero();
    h.onset = t;
    h.active = true;
    last_open_ = t;
  }

  /// Time update of the filter with transition Φ.
  void propagate(const StateCov& Phi) noexcept {
    for (Hypothesis& h : hyp_)
      if (h.active) {
        const Directions F = h.F;
        h.F.noalias() = Phi * F;
      }
  }

  /// Measurement update of the filter: innovation r, H, gain Kf and the Cholesky factor of S.
  template <int M>
  void observe(const Eigen::Matrix<double, M, 1>& r, const Eigen::Matrix<double, M, N>& H,
               const Eigen::Matrix<double, N, M>& Kf,
               const Eigen::LLT<Eigen::Matrix<double, M, M>>& S) noexcept {
    for (Hypothesis& h : hyp_)
      if (h.active) {
        const Eigen::Matrix<double, M, J> G = H * h.F;
        const Eigen::Matrix<double, M, J> SiG = S.solve(G);
        h.b.noalias() += SiG.transpose() * r;
        h.C.noalias() += G.transpose() * SiG;
        h.F.noalias() -= Kf * G;
      }
  }

  /// The most likely jump so far. Returns l = bᵀC⁻¹b (0 when no hypothesis has information yet).
  double best(int* index) const noexcept {
    double l_max = 0.0;
    *index = -1;
    for (int i = 0; i < K; ++i) {
      const Hypothesis& h = hyp_[i];
      if (!h.active) continue;
      const Eigen::LLT<Eigen::Matrix<double, J, J>> llt(h.C);
      if (llt.info() != Eigen::Success || !(h.C.diagonal().minCoeff() > 0.0)) continue;
      const double l = h.b.dot(llt.solve(h.b));
      if (l > l_max) {
        l_max = l;
        *index = i;
      }
    }
    return l_max;
  }

  /// Hypothesis i's jump estimate ν̂ = C⁻¹b (i from best()).
  JumpVec estimate(int i) const noexcept {
    const Eigen::LLT<Eigen::Matrix<double, J, J>> llt(hyp_[i].C);
    return llt.solve(hyp_[i].b);
  }

  /// Applies hypothesis i's jump estimate ν̂ = C⁻¹b: z += F ν̂, P += F C⁻¹ Fᵀ; returns ν̂ and
  /// clears every hypothesis (their innovations were the uncorrected filter's).
  JumpVec apply(int i, StateVec& z, StateCov& P) noexcept {
    const Hypothesis& h = hyp_[i];
    const Eigen::LLT<Eigen::Matrix<double, J, J>> llt(h.C);
    const JumpVec nu = llt.solve(h.b);
    z.noalias() += h.F * nu;
    const Directions FCi = llt.solve(h.F.transpose()).transpose();  // F C⁻¹
    P.noalias() += FCi * h.F.transpose();
    P = 0.5 * (P + P.transpose()).eval();
    clear();
    return nu;
  }

  /// Onset time of hypothesis i [s].
  double onset(int i) const noexcept { return hyp_[i].onset; }

 private:
  struct Hypothesis {
    Directions F = Directions::Zero();
    JumpVec b = JumpVec::Zero();
    Eigen::Matrix<double, J, J> C = Eigen::Matrix<double, J, J>::Zero();
    double onset = 0.0;
    bool active = false;
  };
  Directions E_;
  std::array<Hypothesis, K> hyp_{};
  int next_ = 0;
  double last_open_ = -std::numeric_limits<double>::infinity();
};

}  // namespace slung::estimation
