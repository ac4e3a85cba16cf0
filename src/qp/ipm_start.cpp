// Initial points of the IPM: cold (inputs inside their boxes, states by a rollout, slacks and
// multipliers at the barrier mu0) and warm (the previous solution, pushed off the boundary).
#include "ipm_core.hpp"
#include "ipm_kernels.hpp"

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
  // Compile-time sizes where the core has them (the copies unroll); each stage's vectors of
  // sol read through one pointer.
  const int nx = NX != Eigen::Dynamic ? NX : nx_, nu = NU != Eigen::Dynamic ? NU : nu_;
  const int* SLUNG_RESTRICT xs = xs_.data();
  const int* SLUNG_RESTRICT us = us_.data();
  x_[0] = x0v(qp);
  for (int k = 1; k <= N_; ++k) {
    const double* SLUNG_RESTRICT from = sol.x[k].data();
    double* SLUNG_RESTRICT to = x_[k].data();
    for (int i = 0; i < nx; ++i) to[i] = from[xs[i]];
  }
  for (int k = 0; k < N_; ++k) {
    const double* SLUNG_RESTRICT fu = sol.u[k].data();
    const double* SLUNG_RESTRICT fp = sol.pi[k].data();
    double* SLUNG_RESTRICT tu = u_[k].data();
    double* SLUNG_RESTRICT tp = pi_[k].data();
    for (int i = 0; i < nu; ++i) tu[i] = fu[us[i]];
    for (int i = 0; i < nx; ++i) tp[i] = fp[xs[i]];
  }
  // Every slack and multiplier at least m (a converged point has t or lam ≈ 0 on each row; the
  // IPM needs them inside). Both of each pair, not only the smaller one: a t left near 0 on a
  // row that must leave its bound would block the step.
  const double m = set.warm_start_min;
  const double* SLUNG_RESTRICT ml = ml_.data();
  const double* SLUNG_RESTRICT mu = mu_.data();
  const int* SLUNG_RESTRICT src = src_.data();
  const int* SLUNG_RESTRICT ssrc = ssrc_.data();
  double* SLUNG_RESTRICT tl = t_l_.data();
  double* SLUNG_RESTRICT tu = t_u_.data();
  double* SLUNG_RESTRICT laml = lam_l_.data();
  double* SLUNG_RESTRICT lamu = lam_u_.data();
  double* SLUNG_RESTRICT sl = s_l_.data();
  double* SLUNG_RESTRICT su = s_u_.data();
  double* SLUNG_RESTRICT lamsl = lam_sl_.data();
  double* SLUNG_RESTRICT lamsu = lam_su_.data();
  for (int k = 0; k <= N_; ++k) {
    const double* SLUNG_RESTRICT ftl = sol.t_lb[k].data();
    const double* SLUNG_RESTRICT ftu = sol.t_ub[k].data();
    const double* SLUNG_RESTRICT fll = sol.lam_lb[k].data();
    const double* SLUNG_RESTRICT flu = sol.lam_ub[k].data();
    forStageRows(k, [&](int i) {
      const int j = src[i];
      tl[i] = ml[i] > 0 ? std::max(ftl[j], m) : 1.0;
      tu[i] = mu[i] > 0 ? std::max(ftu[j], m) : 1.0;
      laml[i] = ml[i] * std::max(fll[j], m);
      lamu[i] = mu[i] * std::max(flu[j], m);
    });
    const double* SLUNG_RESTRICT fsl = sol.sl[k].data();
    const double* SLUNG_RESTRICT fsu = sol.su[k].data();
    const double* SLUNG_RESTRICT fls = sol.lam_ls[k].data();
    const double* SLUNG_RESTRICT fus = sol.lam_us[k].data();
    for (int i = soff_[k]; i < soff_[k + 1]; ++i) {
      const int j = ssrc[i];
      sl[i] = std::max(fsl[j], m);
      su[i] = std::max(fsu[j], m);
      lamsl[i] = std::max(fls[j], m);
      lamsu[i] = std::max(fus[j], m);
    }
  }
  // A warm start must not bring NaN in: fall back to a cold start if the point is not finite.
  const int nr = nrows_, ns = nsoft_;
  bool finite = allFiniteFlat(laml, nr) && allFiniteFlat(lamu, nr) && allFiniteFlat(tl, nr) &&
                allFiniteFlat(tu, nr) && allFiniteFlat(sl, ns) && allFiniteFlat(su, ns) &&
                allFiniteFlat(lamsl, ns) && allFiniteFlat(lamsu, ns);
  if constexpr (NX != Eigen::Dynamic && NU != Eigen::Dynamic) {
    // Fixed-size stage vectors lie end to end in their std::vector.
    static_assert(sizeof(VX) == NX * sizeof(double) && sizeof(VU) == NU * sizeof(double));
    finite = finite && allFiniteFlat(x_[0].data(), (N_ + 1) * NX) &&
             allFiniteFlat(u_[0].data(), N_ * NU) && allFiniteFlat(pi_[0].data(), N_ * NX);
  } else {
    for (int k = 0; k <= N_ && finite; ++k) finite = x_[k].allFinite();
    for (int k = 0; k < N_ && finite; ++k) finite = u_[k].allFinite() && pi_[k].allFinite();
  }
  if (!finite) initCold(qp, set);
}

#define SLUNG_INSTANTIATE(NX, NU)                                           \
  template void Core<NX, NU>::initCold(const OcpQp&, const OcpQpSettings&); \
  template void Core<NX, NU>::initWarm(const OcpQp&, const OcpQpSolution&, const OcpQpSettings&);
SLUNG_QP_CORE_SIZES(SLUNG_INSTANTIATE)
#undef SLUNG_INSTANTIATE

}  // namespace slung::qp::detail
