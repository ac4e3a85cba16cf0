// Initial points of the IPM: cold (inputs inside their boxes, states by a rollout, slacks and
// multipliers at the barrier mu0) and warm (the previous solution, pushed off the boundary).
#include "ipm_core.hpp"

#include <algorithm>

namespace slung::qp::detail {

template <int NX, int NU>
void Core<NX, NU>::initCold(const OcpQp& qp, const OcpQpSettings& set) {
  // Inputs at 0 moved inside their hard boxes, states by a rollout of the dynamics (so the
  // equality residual starts at 0), slacks t ≥ thr and lam = mu0 / t (HPIPM-like).
  for (int k = 0; k < N_; ++k) u_[k].setZero();
  for (int k = 0; k < N_; ++k) {
    for (int i = off_[k]; i < off_[k + 1]; ++i) {  // the hard rows
      if (!is_u_[i]) continue;
      double& v = u_[k][comp_[i]];
      if (ml_[i] > 0 && mu_[i] > 0) {
        if (!(v > lb_[i] && v < ub_[i])) v = 0.5 * (lb_[i] + ub_[i]);
      } else if (ml_[i] > 0 && !(v > lb_[i])) {
        v = lb_[i] + 1.0;
      } else if (mu_[i] > 0 && !(v < ub_[i])) {
        v = ub_[i] - 1.0;
      }
    }
  }
  x_[0] = x0v(qp);
  for (int k = 0; k < N_; ++k)
    x_[k + 1].noalias() = A(qp, k) * x_[k] + B(qp, k) * u_[k] + bv(qp, k);
  for (int k = 0; k < N_; ++k) pi_[k].setZero();
  const double thr = 1.0;
  for (int k = 0; k <= N_; ++k) {
    forStageRows(k, [&](int i) {
      const double v = is_u_[i] ? u_[k][comp_[i]] : x_[k][comp_[i]];
      const int si = sidx_[i];
      double sl = 0.0, su = 0.0;
      if (si >= 0) {
        sl = s_l_[si] = thr;
        su = s_u_[si] = thr;
        lam_sl_[si] = set.mu0 / thr;
        lam_su_[si] = set.mu0 / thr;
      }
      t_l_[i] = ml_[i] > 0 ? std::max(v + sl - lb_[i], thr) : 1.0;
      t_u_[i] = mu_[i] > 0 ? std::max(ub_[i] + su - v, thr) : 1.0;
      lam_l_[i] = ml_[i] * set.mu0 / t_l_[i];
      lam_u_[i] = mu_[i] * set.mu0 / t_u_[i];
    });
  }
}

template <int NX, int NU>
void Core<NX, NU>::initWarm(const OcpQp& qp, const OcpQpSolution& sol, const OcpQpSettings& set) {
  x_[0] = x0v(qp);
  for (int k = 1; k <= N_; ++k)
    for (int i = 0; i < nx_; ++i) x_[k][i] = sol.x[k][xs_[i]];
  for (int k = 0; k < N_; ++k) {
    for (int i = 0; i < nu_; ++i) u_[k][i] = sol.u[k][us_[i]];
    for (int i = 0; i < nx_; ++i) pi_[k][i] = sol.pi[k][xs_[i]];
  }
  // Every slack and multiplier at least m (a converged point has t or lam ≈ 0 on each row; the
  // IPM needs them inside). Both of each pair, not only the smaller one: a t left near 0 on a
  // row that must leave its bound would block the step.
  const double m = set.warm_start_min;
  for (int k = 0; k <= N_; ++k) {
    forStageRows(k, [&](int i) {
      const int j = src_[i];
      t_l_[i] = ml_[i] > 0 ? std::max(sol.t_lb[k][j], m) : 1.0;
      t_u_[i] = mu_[i] > 0 ? std::max(sol.t_ub[k][j], m) : 1.0;
      lam_l_[i] = ml_[i] * std::max(sol.lam_lb[k][j], m);
      lam_u_[i] = mu_[i] * std::max(sol.lam_ub[k][j], m);
    });
    for (int i = soff_[k]; i < soff_[k + 1]; ++i) {
      const int j = ssrc_[i];
      s_l_[i] = std::max(sol.sl[k][j], m);
      s_u_[i] = std::max(sol.su[k][j], m);
      lam_sl_[i] = std::max(sol.lam_ls[k][j], m);
      lam_su_[i] = std::max(sol.lam_us[k][j], m);
    }
  }
  // A warm start must not bring NaN in: fall back to a cold start if the point is not finite.
  const Eigen::Index nr = nrows_, ns = nsoft_;
  bool finite = lam_l_.head(nr).allFinite() && lam_u_.head(nr).allFinite() &&
                t_l_.head(nr).allFinite() && t_u_.head(nr).allFinite() &&
                s_l_.head(ns).allFinite() && s_u_.head(ns).allFinite() &&
                lam_sl_.head(ns).allFinite() && lam_su_.head(ns).allFinite();
  for (int k = 0; k <= N_ && finite; ++k) finite = x_[k].allFinite();
  for (int k = 0; k < N_ && finite; ++k) finite = u_[k].allFinite() && pi_[k].allFinite();
  if (!finite) initCold(qp, set);
}

#define SLUNG_INSTANTIATE(NX, NU)                                           \
  template void Core<NX, NU>::initCold(const OcpQp&, const OcpQpSettings&); \
  template void Core<NX, NU>::initWarm(const OcpQp&, const OcpQpSolution&, const OcpQpSettings&);
SLUNG_QP_CORE_SIZES(SLUNG_INSTANTIATE)
#undef SLUNG_INSTANTIATE

}  // namespace slung::qp::detail
