// The predictor-corrector iteration of the IPM core, its step length, and the output.
#include "ipm_core.hpp"
#include "ipm_kernels.hpp"

#include <algorithm>
#include <cmath>

namespace slung::qp::detail {

template <int NX, int NU>
SolveInfo Core<NX, NU>::iterate(const OcpQp& qp, OcpQpSolution& sol, bool warm,
                                const OcpQpSettings& set) {
  Run run;
  begin(qp, sol, warm, set, run);
  iterateFrom(qp, set, run, false);
  return finish(qp, sol, set, run);
}

template <int NX, int NU>
void Core<NX, NU>::begin(const OcpQp& qp, const OcpQpSolution& sol, bool warm,
                         const OcpQpSettings& set, Run& run) {
  run = Run{};
  run.start = now(set);
  if (warm) initWarm(qp, sol, set);
  else initCold(qp, set);
}

template <int NX, int NU>
void Core<NX, NU>::iterateFrom(const OcpQp& qp, const OcpQpSettings& set, Run& run,
                               bool tested) {
  for (;; tested = false) {
    if (!tested && stopped(qp, set, run)) return;
    const AfterFactor a = afterFactor(factorizeRegularised(qp, set), run);
    if (a == AfterFactor::Retry) continue;
    if (a == AfterFactor::Stop) return;
    if (!endIteration(set, predictorCorrector(qp, set, run.adaptive_tau), run)) return;
  }
}

template <int NX, int NU>
bool Core<NX, NU>::stopped(const OcpQp& qp, const OcpQpSettings& set, Run& run, bool staged) {
  if (staged) rowResiduals();
  else residuals(qp);
  if (const auto stop = stopStatus(qp, set, run.it, run.start)) {
    run.status = *stop;
    return true;
  }
  return false;
}

template <int NX, int NU>
typename Core<NX, NU>::AfterFactor Core<NX, NU>::afterFactor(bool ok, Run& run) {
  if (ok) {
    run.factorized = true;
    return AfterFactor::Step;
  }
  if (run.overshoot > 0.0) {
    // The last step went past the fixed fraction to the boundary (τ > τ_min): its W = lam/t
    // may be what broke the factorisation. Step back to τ_min along the same direction (still
    // in dx_, du_, ...) and keep τ_min from here on.
    move(-run.overshoot);
    run.overshoot = 0.0;
    run.adaptive_tau = false;
    ++run.it;
    return AfterFactor::Retry;
  }
  run.status = SolveStatus::StepFailure;
  return AfterFactor::Stop;
}

template <int NX, int NU>
bool Core<NX, NU>::endIteration(const OcpQpSettings& set, const StepLength& s, Run& run) {
  // A collapsed step, or a non-finite one (it would put NaN in the output), ends the solve.
  if (!(s.alpha >= set.min_step) || !stepFinite()) {
    run.status = SolveStatus::StepFailure;
    return false;
  }
  move(s.alpha);
  run.overshoot = s.alpha - s.alpha_min_tau;
  ++run.info.iterations;
  ++run.it;
  return true;
}

template <int NX, int NU>
SolveInfo Core<NX, NU>::finish(const OcpQp& qp, OcpQpSolution& sol, const OcpQpSettings& set,
                               Run& run) {
  if (!run.factorized) {
    // Converged at the start point: factorise once so K0 belongs to this point.
    if (!factorize(qp, set.reg)) K_[0].setZero();
  }
  SolveInfo info = run.info;
  info.residuals = {res_stat_, res_eq_, res_ineq_, res_comp_};
  writeSolution(sol);
  info.objective = objectiveValue(qp);
  if (full_) sol.objective = info.objective;
  info.status = run.status;
  info.solve_time = now(set) - run.start;
  return info;
}

template <int NX, int NU>
std::optional<SolveStatus> Core<NX, NU>::stopStatus(const OcpQp& qp, const OcpQpSettings& set,
                                                    int it, double start) {
  // Complementarity is tested on its mean (the barrier parameter mu, as HPIPM's res_mu): one
  // slowly converging pair would otherwise drive mu, and the Newton system's conditioning,
  // decades further than the other residuals need.
  if (res_stat_ <= set.tol_stat && res_eq_ <= set.tol_eq && res_ineq_ <= set.tol_ineq &&
      mu_avg_ <= set.tol_comp)
    return SolveStatus::Solved;
  if (it >= set.max_iterations)
    return infeasibilityCertificate(qp) ? SolveStatus::Infeasible : SolveStatus::MaxIterations;
  if (it > 0 && now(set) - start > set.time_limit)
    return SolveStatus::TimeLimit;
  if (it > 0 && nhard_ > 0 && infeasibilityCertificate(qp)) return SolveStatus::Infeasible;
  return std::nullopt;
}

template <int NX, int NU>
bool Core<NX, NU>::factorizeRegularised(const OcpQp& qp, const OcpQpSettings& set) {
  // Near convergence W = lam/t spans many decades and round-off can make a reduced input
  // Hessian lose definiteness: retry once with a stronger regularisation before giving up.
  return factorize(qp, set.reg) || factorize(qp, std::max(1e-8, 1e3 * set.reg));
}

template <int NX, int NU>
typename Core<NX, NU>::StepLength Core<NX, NU>::predictorCorrector(const OcpQp& qp,
                                                                   const OcpQpSettings& set,
                                                                   bool adaptive_tau) {
  predictorRhs();
  step(qp);
  const StepLength len = affineLength();
  if (npairs_ == 0) return len;
  correctorRhs(len.alpha, set);
  step(qp);
  return correctedLength(set, adaptive_tau);
}

template <int NX, int NU>
void Core<NX, NU>::predictorRhs() {
  // Predictor (affine scaling): r_c = lam∘t.
  const Eigen::Index nr = nrows_, ns = nsoft_;
  rcl_.head(nr) = lam_l_.head(nr).cwiseProduct(t_l_.head(nr));
  rcu_.head(nr) = lam_u_.head(nr).cwiseProduct(t_u_.head(nr));
  rcsl_.head(ns) = lam_sl_.head(ns).cwiseProduct(s_l_.head(ns));
  rcsu_.head(ns) = lam_su_.head(ns).cwiseProduct(s_u_.head(ns));
}

template <int NX, int NU>
typename Core<NX, NU>::StepLength Core<NX, NU>::affineLength() {
  StepLength len;
  len.alpha = std::min(1.0, maxStep());
  len.alpha_min_tau = len.alpha;
  return len;
}

template <int NX, int NU>
void Core<NX, NU>::correctorRhs(double alpha, const OcpQpSettings& set) {
  // Corrector: centring target and the second-order correction Δlam_aff∘Δt_aff.
  const double smu = centringTarget(alpha, set);
  for (int i = 0; i < nrows_; ++i) {
    rcl_[i] = ml_[i] * (rcl_[i] + dlam_l_[i] * dt_l_[i] - smu);
    rcu_[i] = mu_[i] * (rcu_[i] + dlam_u_[i] * dt_u_[i] - smu);
  }
  for (int i = 0; i < nsoft_; ++i) {
    rcsl_[i] += dlam_sl_[i] * ds_l_[i] - smu;
    rcsu_[i] += dlam_su_[i] * ds_u_[i] - smu;
  }
}

template <int NX, int NU>
typename Core<NX, NU>::StepLength Core<NX, NU>::correctedLength(const OcpQpSettings& set,
                                                                bool adaptive_tau) {
  // Fraction to the boundary τ = max(τ_min, 1 − mu), as IPOPT's (Wächter & Biegler 2006,
  // eq. 8): a fixed 0.995 caps every residual's reduction at 200× per iteration once the
  // full step reaches the boundary of the active rows (t → 0), which it does near the
  // optimum. Capped below 1 so the blocking slack stays positive.
  const double amax = maxStep();
  const double tau = adaptive_tau
                         ? std::clamp(1.0 - mu_avg_, set.fraction_to_boundary, 1.0 - 1e-10)
                         : set.fraction_to_boundary;
  StepLength len;
  len.alpha = std::min(1.0, tau * amax);
  len.alpha_min_tau = std::min(1.0, set.fraction_to_boundary * amax);
  return len;
}

template <int NX, int NU>
double Core<NX, NU>::centringTarget(double alpha, const OcpQpSettings& set) const {
  // Mehrotra's σ = (mu_aff / mu)³, mu_aff the mean complementarity after the affine step.
  double muaff = 0.0;
  for (int i = 0; i < nrows_; ++i)
    muaff += (lam_l_[i] + alpha * dlam_l_[i]) * (t_l_[i] + alpha * dt_l_[i]) +
             (lam_u_[i] + alpha * dlam_u_[i]) * (t_u_[i] + alpha * dt_u_[i]);
  for (int i = 0; i < nsoft_; ++i)
    muaff += (lam_sl_[i] + alpha * dlam_sl_[i]) * (s_l_[i] + alpha * ds_l_[i]) +
             (lam_su_[i] + alpha * dlam_su_[i]) * (s_u_[i] + alpha * ds_u_[i]);
  muaff /= npairs_;
  const double ratio = mu_avg_ > 0 ? std::clamp(muaff / mu_avg_, 0.0, 1.0) : 0.0;
  // No lower than tol_comp / 10: driving mu further buys nothing, and the W = lam/t of 1e16
  // and more that it brings amplify round-off into the stationarity residual until it stalls
  // above tol_stat or the factorisation fails.
  return std::max(ratio * ratio * ratio * mu_avg_, 0.1 * set.tol_comp);
}

template <int NX, int NU>
bool Core<NX, NU>::stepFinite() const {
  const Eigen::Index nr = nrows_, ns = nsoft_;
  bool finite = std::isfinite(dlam_l_.head(nr).sum() + dlam_u_.head(nr).sum() +
                              dt_l_.head(nr).sum() + dt_u_.head(nr).sum() +
                              ds_l_.head(ns).sum() + ds_u_.head(ns).sum() +
                              dlam_sl_.head(ns).sum() + dlam_su_.head(ns).sum());
  for (int k = 0; finite && k < N_; ++k)
    finite = std::isfinite(du_[k].sum() + dx_[k + 1].sum() + dpi_[k].sum());
  return finite;
}

template <int NX, int NU>
double Core<NX, NU>::maxStep() const {
  double a = kInf;
  a = boundaryStep(t_l_, dt_l_, nrows_, a);
  a = boundaryStep(t_u_, dt_u_, nrows_, a);
  a = boundaryStep(lam_l_, dlam_l_, nrows_, a);
  a = boundaryStep(lam_u_, dlam_u_, nrows_, a);
  a = boundaryStep(s_l_, ds_l_, nsoft_, a);
  a = boundaryStep(s_u_, ds_u_, nsoft_, a);
  a = boundaryStep(lam_sl_, dlam_sl_, nsoft_, a);
  a = boundaryStep(lam_su_, dlam_su_, nsoft_, a);
  return a;
}

template <int NX, int NU>
void Core<NX, NU>::move(double a) {
  for (int k = 0; k < N_; ++k) {
    u_[k] += a * du_[k];
    x_[k + 1] += a * dx_[k + 1];
    pi_[k] += a * dpi_[k];
  }
  const Eigen::Index nr = nrows_, ns = nsoft_;
  lam_l_.head(nr) += a * dlam_l_.head(nr);
  lam_u_.head(nr) += a * dlam_u_.head(nr);
  t_l_.head(nr) += a * dt_l_.head(nr);
  t_u_.head(nr) += a * dt_u_.head(nr);
  s_l_.head(ns) += a * ds_l_.head(ns);
  s_u_.head(ns) += a * ds_u_.head(ns);
  lam_sl_.head(ns) += a * dlam_sl_.head(ns);
  lam_su_.head(ns) += a * dlam_su_.head(ns);
}

template <int NX, int NU>
void Core<NX, NU>::writeSolution(OcpQpSolution& sol) const {
  // As initWarm reads it: compile-time sizes where the core has them, one pointer per vector of
  // a stage.
  const int nx = NX != Eigen::Dynamic ? NX : nx_, nu = NU != Eigen::Dynamic ? NU : nu_;
  const int* SLUNG_RESTRICT xs = xs_.data();
  const int* SLUNG_RESTRICT us = us_.data();
  for (int k = 0; k <= N_; ++k) {
    const double* SLUNG_RESTRICT from = x_[k].data();
    double* SLUNG_RESTRICT to = sol.x[k].data();
    for (int i = 0; i < nx; ++i) to[xs[i]] = from[i];
  }
  for (int k = 0; k < N_; ++k) {
    const double* SLUNG_RESTRICT fu = u_[k].data();
    const double* SLUNG_RESTRICT fp = pi_[k].data();
    double* SLUNG_RESTRICT tu = sol.u[k].data();
    double* SLUNG_RESTRICT tp = sol.pi[k].data();
    for (int i = 0; i < nu; ++i) tu[us[i]] = fu[i];
    for (int i = 0; i < nx; ++i) tp[xs[i]] = fp[i];
  }
  const double* SLUNG_RESTRICT ml = ml_.data();
  const double* SLUNG_RESTRICT mu = mu_.data();
  const int* SLUNG_RESTRICT src = src_.data();
  const int* SLUNG_RESTRICT ssrc = ssrc_.data();
  const double* SLUNG_RESTRICT tl = t_l_.data();
  const double* SLUNG_RESTRICT tu = t_u_.data();
  const double* SLUNG_RESTRICT laml = lam_l_.data();
  const double* SLUNG_RESTRICT lamu = lam_u_.data();
  const double* SLUNG_RESTRICT sl = s_l_.data();
  const double* SLUNG_RESTRICT su = s_u_.data();
  const double* SLUNG_RESTRICT lamsl = lam_sl_.data();
  const double* SLUNG_RESTRICT lamsu = lam_su_.data();
  for (int k = 0; k <= N_; ++k) {
    double* SLUNG_RESTRICT fll = sol.lam_lb[k].data();
    double* SLUNG_RESTRICT flu = sol.lam_ub[k].data();
    double* SLUNG_RESTRICT ftl = sol.t_lb[k].data();
    double* SLUNG_RESTRICT ftu = sol.t_ub[k].data();
    forStageRows(k, [&](int i) {
      const int j = src[i];
      fll[j] = laml[i];
      flu[j] = lamu[i];
      ftl[j] = ml[i] > 0 ? tl[i] : kInf;
      ftu[j] = mu[i] > 0 ? tu[i] : kInf;
    });
    double* SLUNG_RESTRICT fsl = sol.sl[k].data();
    double* SLUNG_RESTRICT fsu = sol.su[k].data();
    double* SLUNG_RESTRICT fls = sol.lam_ls[k].data();
    double* SLUNG_RESTRICT fus = sol.lam_us[k].data();
    double* SLUNG_RESTRICT fts = sol.t_ls[k].data();
    double* SLUNG_RESTRICT ftus = sol.t_us[k].data();
    for (int i = soff_[k]; i < soff_[k + 1]; ++i) {
      const int j = ssrc[i];
      fsl[j] = sl[i];
      fsu[j] = su[i];
      fls[j] = lamsl[i];
      fus[j] = lamsu[i];
      fts[j] = sl[i];
      ftus[j] = su[i];
    }
  }
  // This slice's block of K0 (the caller zeroes the coupling blocks of a decomposed problem).
  for (int j = 0; j < nx; ++j)
    for (int i = 0; i < nu; ++i) sol.K0(us[i], xs[j]) = K_[0](i, j);
}


#define SLUNG_INSTANTIATE(NX, NU)                                                          \
  template SolveInfo Core<NX, NU>::iterate(const OcpQp&, OcpQpSolution&, bool,             \
                                           const OcpQpSettings&);
SLUNG_QP_CORE_SIZES(SLUNG_INSTANTIATE)
#undef SLUNG_INSTANTIATE
// The phases CorePair (ipm_pair.cpp) interleaves.
#define SLUNG_INSTANTIATE(NX, NU)                                                            \
  template void Core<NX, NU>::begin(const OcpQp&, const OcpQpSolution&, bool,               \
                                    const OcpQpSettings&, Run&);                             \
  template bool Core<NX, NU>::stopped(const OcpQp&, const OcpQpSettings&, Run&, bool);      \
  template Core<NX, NU>::AfterFactor Core<NX, NU>::afterFactor(bool, Run&);                 \
  template bool Core<NX, NU>::endIteration(const OcpQpSettings&, const StepLength&, Run&);  \
  template void Core<NX, NU>::iterateFrom(const OcpQp&, const OcpQpSettings&, Run&, bool);  \
  template SolveInfo Core<NX, NU>::finish(const OcpQp&, OcpQpSolution&, const OcpQpSettings&, \
                                          Run&);                                             \
  template void Core<NX, NU>::predictorRhs();                                                \
  template Core<NX, NU>::StepLength Core<NX, NU>::affineLength();                            \
  template void Core<NX, NU>::correctorRhs(double, const OcpQpSettings&);                    \
  template Core<NX, NU>::StepLength Core<NX, NU>::correctedLength(const OcpQpSettings&, bool);
SLUNG_QP_PAIR_SIZES(SLUNG_INSTANTIATE)
#undef SLUNG_INSTANTIATE

}  // namespace slung::qp::detail
