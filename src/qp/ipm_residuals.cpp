// KKT residuals of the current iterate, the Farkas certificate of infeasible hard bounds and
// the objective.
#include "ipm_core.hpp"
#include "ipm_kernels.hpp"
#include "ipm_lanes.hpp"

#include <algorithm>
#include <cmath>

namespace slung::qp::detail {

template <int NX, int NU>
void Core<NX, NU>::residuals(const OcpQp& qp) {
  stageResiduals(qp);
  rowResiduals();
}

template <int NX, int NU>
void Core<NX, NU>::stageResiduals(const OcpQp& qp) {
  for (int k = 0; k <= N_; ++k) {
    if constexpr (kLaneStage<NX, NU>) {
      const bool dyn = k < N_;
      stageResidualsLanes<double, NX, NU>(
          dyn ? A(qp, k).data() : nullptr, dyn ? B(qp, k).data() : nullptr, Q(qp, k).data(),
          dyn ? S(qp, k).data() : nullptr, dyn ? R(qp, k).data() : nullptr,
          dyn ? bv(qp, k).data() : nullptr, qv(qp, k).data(), dyn ? rv(qp, k).data() : nullptr,
          x_[k].data(), dyn ? u_[k].data() : nullptr, dyn ? x_[k + 1].data() : nullptr,
          dyn ? pi_[k].data() : nullptr, k > 0 ? pi_[k - 1].data() : nullptr,
          dyn ? ru_[k].data() : nullptr, dyn ? rdyn_[k].data() : nullptr, rx_[k].data());
    } else {
      if (k < N_) {
        // The dynamic core keeps one expression per residual: one pass, products
        // accumulated in place by Eigen.
        if constexpr (kBlockedStage<NX, NU>) {
          ru_[k] = rv(qp, k);
          ru_[k].noalias() += mul(R(qp, k), u_[k]);
          gemvT<NX, NU, true>(isa_, St_[k].data(), x_[k].data(), ru_[k].data(), ru_[k].data());
          gemvT<NX, NU, true>(isa_, B(qp, k).data(), pi_[k].data(), ru_[k].data(), ru_[k].data());
        } else {
          ru_[k].noalias() =
              R(qp, k) * u_[k] + S(qp, k) * x_[k] + rv(qp, k) + B(qp, k).transpose() * pi_[k];
        }
        if constexpr (kBlockedStage<NX, NU>) {
          gemv<NX, NX, true>(isa_, A(qp, k).data(), x_[k].data(), bv(qp, k).data(),
                             rdyn_[k].data());
          rdyn_[k] -= x_[k + 1];
          gemv<NX, NU, true>(isa_, B(qp, k).data(), u_[k].data(), rdyn_[k].data(), rdyn_[k].data());
        } else {
          rdyn_[k].noalias() = A(qp, k) * x_[k] + B(qp, k) * u_[k] + bv(qp, k) - x_[k + 1];
        }
      }
      if (k > 0) {
        if constexpr (kBlockedStage<NX, NU>) {
          gemv<NX, NX, true>(isa_, Q(qp, k).data(), x_[k].data(), qv(qp, k).data(), rx_[k].data());
          rx_[k] -= pi_[k - 1];
        } else {
          rx_[k].noalias() = Q(qp, k) * x_[k] + qv(qp, k) - pi_[k - 1];
        }
        if (k < N_) {
          if constexpr (kBlockedStage<NX, NU>) {
            // Sᵀu and Aᵀπ down the columns of the copies load() keeps.
            gemv<NX, NU, true>(isa_, St_[k].data(), u_[k].data(), rx_[k].data(), rx_[k].data());
            gemv<NX, NX, true>(isa_, At_[k].data(), pi_[k].data(), rx_[k].data(), rx_[k].data());
          } else {
            rx_[k].noalias() += mul(S(qp, k).transpose(), u_[k]);
            rx_[k].noalias() += mul(A(qp, k).transpose(), pi_[k]);
          }
        }
      }
    }
  }
}

template <int NX, int NU>
void Core<NX, NU>::rowResiduals() {
  double stat = 0.0, eq = 0.0, ineq = 0.0, comp = 0.0, musum = 0.0;
  const double* SLUNG_RESTRICT ml = ml_.data();
  const double* SLUNG_RESTRICT mu = mu_.data();
  const double* SLUNG_RESTRICT lb = lb_.data();
  const double* SLUNG_RESTRICT ub = ub_.data();
  const double* SLUNG_RESTRICT laml = lam_l_.data();
  const double* SLUNG_RESTRICT lamu = lam_u_.data();
  const double* SLUNG_RESTRICT tl = t_l_.data();
  const double* SLUNG_RESTRICT tu = t_u_.data();
  const double* SLUNG_RESTRICT slp = s_l_.data();
  const double* SLUNG_RESTRICT sup = s_u_.data();
  const double* SLUNG_RESTRICT lamsl = lam_sl_.data();
  const double* SLUNG_RESTRICT lamsu = lam_su_.data();
  const double* SLUNG_RESTRICT Zl = Zl_.data();
  const double* SLUNG_RESTRICT Zu = Zu_.data();
  const double* SLUNG_RESTRICT zl = zl_.data();
  const double* SLUNG_RESTRICT zu = zu_.data();
  double* SLUNG_RESTRICT rpl = rpl_.data();
  double* SLUNG_RESTRICT rpu = rpu_.data();
  double* SLUNG_RESTRICT rsl = rsl_.data();
  double* SLUNG_RESTRICT rsu = rsu_.data();
  // The bound rows, flat over all stages: their multipliers out of the stationarity residuals
  // (each component's rows in the order of its stage's), the primal and slack residuals and
  // the complementarity.
  double* const* atv = at_v_.data();
  double* const* atr = at_r_.data();
  for (int i = 0; i < nhard_; ++i) {
    const double v = *atv[i];
    *atr[i] -= laml[i] - lamu[i];
    const double r1 = ml[i] > 0 ? v - lb[i] - tl[i] : 0.0;
    const double r2 = mu[i] > 0 ? ub[i] - v - tu[i] : 0.0;
    rpl[i] = r1;
    rpu[i] = r2;
    ineq = std::max({ineq, std::abs(r1), std::abs(r2)});
    const double cl = laml[i] * tl[i], cu = lamu[i] * tu[i];
    comp = std::max({comp, cl, cu});
    musum += cl + cu;
  }
  for (int si = 0; si < nsoft_; ++si) {
    const int i = nhard_ + si;
    const double v = *atv[i];
    *atr[i] -= laml[i] - lamu[i];
    const double sl = slp[si], su = sup[si];
    const double r1 = ml[i] > 0 ? v + sl - lb[i] - tl[i] : 0.0;
    const double r2 = mu[i] > 0 ? ub[i] - v + su - tu[i] : 0.0;
    rpl[i] = r1;
    rpu[i] = r2;
    ineq = std::max({ineq, std::abs(r1), std::abs(r2)});
    const double cl = laml[i] * tl[i], cu = lamu[i] * tu[i];
    comp = std::max({comp, cl, cu});
    musum += cl + cu;
    const double g1 = Zl[si] * sl + zl[si] - laml[i] - lamsl[si];
    const double g2 = Zu[si] * su + zu[si] - lamu[i] - lamsu[si];
    rsl[si] = g1;
    rsu[si] = g2;
    stat = std::max({stat, std::abs(g1), std::abs(g2)});
    const double c1 = lamsl[si] * sl, c2 = lamsu[si] * su;
    comp = std::max({comp, c1, c2});
    musum += c1 + c2;
  }
  for (int k = 0; k <= N_; ++k) {
    if (k < N_) {
      eq = std::max(eq, rdyn_[k].cwiseAbs().maxCoeff());
      stat = std::max(stat, ru_[k].cwiseAbs().maxCoeff());
    }
    if (k > 0) stat = std::max(stat, rx_[k].cwiseAbs().maxCoeff());
  }
  res_stat_ = stat;
  res_eq_ = eq;
  res_ineq_ = ineq;
  res_comp_ = comp;
  mu_avg_ = npairs_ > 0 ? musum / npairs_ : 0.0;
}

template <int NX, int NU>
bool Core<NX, NU>::infeasibilityCertificate(const OcpQp& qp) {
  // Farkas: the hard rows C y ≥ d and the dynamics E y = e have no solution iff some lam ≥ 0,
  // pi give Cᵀlam = Eᵀpi (dual residual without the cost) and dᵀlam − eᵀpi > 0. When the
  // iterates diverge, (lam, pi) / ‖(lam, pi)‖ tends to such a certificate.
  double scale = 0.0;
  for (int i = 0; i < nrows_; ++i) scale = std::max({scale, lam_l_[i], lam_u_[i]});
  for (int k = 0; k < N_; ++k) scale = std::max(scale, pi_[k].cwiseAbs().maxCoeff());
  if (!(scale > 1e6)) return false;
  double res = 0.0, val = 0.0;
  for (int k = 0; k <= N_; ++k) {
    // Reuse w_/rb_ as scratch: they are rebuilt by every step().
    if (k < N_) {
      rb_.noalias() = B(qp, k).transpose() * pi_[k];
      w_ = bv(qp, k);
      if (k == 0) w_.noalias() += A(qp, 0) * x0v(qp);
      val += pi_[k].dot(w_);
    }
    if (k > 0) {
      w_ = -pi_[k - 1];
      if (k < N_) w_.noalias() += A(qp, k).transpose() * pi_[k];
    }
    forStageRows(k, [&](int i) {
      const double net = lam_l_[i] - lam_u_[i];
      (is_u_[i] ? rb_[comp_[i]] : w_[comp_[i]]) -= net;
      if (ml_[i] > 0) val += lam_l_[i] * lb_[i];
      if (mu_[i] > 0) val -= lam_u_[i] * ub_[i];
      if (sidx_[i] >= 0) res = std::max({res, lam_l_[i], lam_u_[i]});  // soft rows cannot certify
    });
    if (k < N_) res = std::max(res, rb_.cwiseAbs().maxCoeff());
    if (k > 0) res = std::max(res, w_.cwiseAbs().maxCoeff());
  }
  return val > 1e-6 * scale && res < 1e-6 * scale;
}

// ---- output ---------------------------------------------------------------------------------

template <int NX, int NU>
double Core<NX, NU>::objectiveValue(const OcpQp& qp) const {
  double f = full_ ? qp.constant : 0.0;  // a slice's objective is a part of the sum
  if constexpr (kBlockedStage<NX, NU>) {
    // Q·x and S·x on the blocked kernels (Eigen would take its general matrix-vector product).
    VX Qx;
    VU Sx;
    for (int k = 0; k <= N_; ++k) {
      gemv<NX, NX, false>(isa_, Q(qp, k).data(), x_[k].data(), nullptr, Qx.data());
      f += 0.5 * x_[k].dot(Qx) + qv(qp, k).dot(x_[k]);
      if (k < N_) {
        gemvT<NX, NU, false>(isa_, St_[k].data(), x_[k].data(), nullptr, Sx.data());
        f += 0.5 * u_[k].dot(R(qp, k) * u_[k]) + u_[k].dot(Sx) + rv(qp, k).dot(u_[k]);
      }
    }
  }
  for (int k = 0; k <= N_ && !kBlockedStage<NX, NU>; ++k) {
    f += 0.5 * x_[k].dot(Q(qp, k) * x_[k]) + qv(qp, k).dot(x_[k]);
    if (k < N_)
      f += 0.5 * u_[k].dot(R(qp, k) * u_[k]) + u_[k].dot(S(qp, k) * x_[k]) + rv(qp, k).dot(u_[k]);
  }
  for (int i = 0; i < nsoft_; ++i)
    f += 0.5 * Zl_[i] * s_l_[i] * s_l_[i] + zl_[i] * s_l_[i] + 0.5 * Zu_[i] * s_u_[i] * s_u_[i] +
         zu_[i] * s_u_[i];
  return f;
}

#define SLUNG_INSTANTIATE(NX, NU)                                              \
  template void Core<NX, NU>::residuals(const OcpQp&);                         \
  template void Core<NX, NU>::rowResiduals();                                  \
  template bool Core<NX, NU>::infeasibilityCertificate(const OcpQp&);          \
  template double Core<NX, NU>::objectiveValue(const OcpQp&) const;
SLUNG_QP_CORE_SIZES(SLUNG_INSTANTIATE)
#undef SLUNG_INSTANTIATE

}  // namespace slung::qp::detail
