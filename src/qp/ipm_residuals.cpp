// KKT residuals of the current iterate, the Farkas certificate of infeasible hard bounds and
// the objective.
#include "ipm_core.hpp"
#include "ipm_kernels.hpp"

#include <algorithm>
#include <cmath>

namespace slung::qp::detail {

template <int NX, int NU>
void Core<NX, NU>::residuals(const OcpQp& qp) {
  double stat = 0.0, eq = 0.0, ineq = 0.0, comp = 0.0, musum = 0.0;
  for (int k = 0; k <= N_; ++k) {
    if (k < N_) {
      // The small and dynamic cores keep one expression per residual: one pass, products
      // accumulated in place by Eigen.
      if constexpr (kBlockedStage<NX, NU>) {
        ru_[k] = rv(qp, k);
        ru_[k].noalias() += mul(R(qp, k), u_[k]);
        ru_[k].noalias() += mul(S(qp, k), x_[k]);
        gemvT<NX, NU, true>(B(qp, k).data(), pi_[k].data(), ru_[k].data(), ru_[k].data());
      } else {
        ru_[k].noalias() =
            R(qp, k) * u_[k] + S(qp, k) * x_[k] + rv(qp, k) + B(qp, k).transpose() * pi_[k];
      }
      if constexpr (kBlockedStage<NX, NU>) {
        gemv<NX, NX, true>(A(qp, k).data(), x_[k].data(), bv(qp, k).data(), rdyn_[k].data());
        rdyn_[k] -= x_[k + 1];
        gemv<NX, NU, true>(B(qp, k).data(), u_[k].data(), rdyn_[k].data(), rdyn_[k].data());
      } else {
        rdyn_[k].noalias() = A(qp, k) * x_[k] + B(qp, k) * u_[k] + bv(qp, k) - x_[k + 1];
      }
      eq = std::max(eq, rdyn_[k].cwiseAbs().maxCoeff());
    }
    if (k > 0) {
      if constexpr (kBlockedStage<NX, NU>) {
        gemv<NX, NX, true>(Q(qp, k).data(), x_[k].data(), qv(qp, k).data(), rx_[k].data());
        rx_[k] -= pi_[k - 1];
      } else {
        rx_[k].noalias() = Q(qp, k) * x_[k] + qv(qp, k) - pi_[k - 1];
      }
      if (k < N_) {
        rx_[k].noalias() += mul(S(qp, k).transpose(), u_[k]);
        if constexpr (kBlockedStage<NX, NU>)
          gemvT<NX, NX, true>(A(qp, k).data(), pi_[k].data(), rx_[k].data(), rx_[k].data());
        else
          rx_[k].noalias() += mul(A(qp, k).transpose(), pi_[k]);
      }
    }
    for (int i = off_[k]; i < off_[k + 1]; ++i) {
      const int c = comp_[i];
      double& g = is_u_[i] ? ru_[k][c] : rx_[k][c];
      const double v = is_u_[i] ? u_[k][c] : x_[k][c];
      g -= lam_l_[i] - lam_u_[i];
      const int si = sidx_[i];
      const double sl = si >= 0 ? s_l_[si] : 0.0, su = si >= 0 ? s_u_[si] : 0.0;
      rpl_[i] = ml_[i] > 0 ? v + sl - lb_[i] - t_l_[i] : 0.0;
      rpu_[i] = mu_[i] > 0 ? ub_[i] - v + su - t_u_[i] : 0.0;
      ineq = std::max({ineq, std::abs(rpl_[i]), std::abs(rpu_[i])});
      const double cl = lam_l_[i] * t_l_[i], cu = lam_u_[i] * t_u_[i];
      comp = std::max({comp, cl, cu});
      musum += cl + cu;
      if (si >= 0) {
        rsl_[si] = Zl_[si] * sl + zl_[si] - lam_l_[i] - lam_sl_[si];
        rsu_[si] = Zu_[si] * su + zu_[si] - lam_u_[i] - lam_su_[si];
        stat = std::max({stat, std::abs(rsl_[si]), std::abs(rsu_[si])});
        const double c1 = lam_sl_[si] * sl, c2 = lam_su_[si] * su;
        comp = std::max({comp, c1, c2});
        musum += c1 + c2;
      }
    }
    if (k < N_) stat = std::max(stat, ru_[k].cwiseAbs().maxCoeff());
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
    for (int i = off_[k]; i < off_[k + 1]; ++i) {
      const double net = lam_l_[i] - lam_u_[i];
      (is_u_[i] ? rb_[comp_[i]] : w_[comp_[i]]) -= net;
      if (ml_[i] > 0) val += lam_l_[i] * lb_[i];
      if (mu_[i] > 0) val -= lam_u_[i] * ub_[i];
      if (sidx_[i] >= 0) res = std::max({res, lam_l_[i], lam_u_[i]});  // soft rows cannot certify
    }
    if (k < N_) res = std::max(res, rb_.cwiseAbs().maxCoeff());
    if (k > 0) res = std::max(res, w_.cwiseAbs().maxCoeff());
  }
  return val > 1e-6 * scale && res < 1e-6 * scale;
}

// ---- output ---------------------------------------------------------------------------------

template <int NX, int NU>
double Core<NX, NU>::objectiveValue(const OcpQp& qp) const {
  double f = full_ ? qp.constant : 0.0;  // a slice's objective is a part of the sum
  for (int k = 0; k <= N_; ++k) {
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
  template bool Core<NX, NU>::infeasibilityCertificate(const OcpQp&);          \
  template double Core<NX, NU>::objectiveValue(const OcpQp&) const;
SLUNG_QP_CORE_SIZES(SLUNG_INSTANTIATE)
#undef SLUNG_INSTANTIATE

}  // namespace slung::qp::detail
