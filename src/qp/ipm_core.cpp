// Interior-point iteration of OcpQpSolver (see ipm_core.hpp for the notation).
#include "ipm_core.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

namespace slung::qp::detail {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

template <class V>
void sizeAll(std::vector<V>& v, std::size_t n, Eigen::Index rows) {
  v.resize(n);
  for (auto& e : v) e = V::Zero(rows);
}

template <class M>
void sizeAll(std::vector<M>& v, std::size_t n, Eigen::Index rows, Eigen::Index cols) {
  v.resize(n);
  for (auto& e : v) e = M::Zero(rows, cols);
}

// Largest α ∈ (0, amax] with v + α·dv ≥ 0 on the first n elements (∞ when no component decreases).
// v + amax·dv < 0 (dv < 0) is the test, so only a component that tightens the bound divides.
double boundaryStep(const Eigen::VectorXd& v, const Eigen::VectorXd& dv, int n, double amax) {
  for (int i = 0; i < n; ++i)
    if (dv[i] < 0.0 && v[i] + amax * dv[i] < 0.0) amax = -v[i] / dv[i];
  return amax;
}

// Small dense Cholesky and triangular solves, written out: nu is 1..3 here, where Eigen's LLT
// and triangular views go through its general blocked kernels (they dominated the 5×1 chains).
// n is the runtime size; for fixed-size types the compile-time size is used instead.
// The factor keeps 1/L(i,i) on its diagonal: the solves multiply instead of dividing (the
// division latency sat on the backward recursion's critical path).
template <class M>
bool cholesky(const M& A, M& L, int n) {  // A = L Lᵀ, L lower; false unless A ≻ 0
  constexpr int kN = M::RowsAtCompileTime;
  if constexpr (kN != Eigen::Dynamic) n = kN;
  for (int j = 0; j < n; ++j) {
    double d = A(j, j);
    for (int p = 0; p < j; ++p) d -= L(j, p) * L(j, p);
    if (!(d > 0.0)) return false;  // also NaN
    const double inv = 1.0 / std::sqrt(d);
    L(j, j) = inv;
    for (int i = j + 1; i < n; ++i) {
      double v = A(i, j);
      for (int p = 0; p < j; ++p) v -= L(i, p) * L(j, p);
      L(i, j) = v * inv;
    }
  }
  return true;
}

template <class M, class X>
void lowerSolve(const M& L, X& x, int n) {  // x ← L⁻¹x (x: n×m)
  constexpr int kN = M::RowsAtCompileTime;
  if constexpr (kN != Eigen::Dynamic) n = kN;
  for (Eigen::Index c = 0; c < x.cols(); ++c)
    for (int i = 0; i < n; ++i) {
      double v = x(i, c);
      for (int p = 0; p < i; ++p) v -= L(i, p) * x(p, c);
      x(i, c) = v * L(i, i);
    }
}

template <class M, class X>
void upperSolve(const M& L, X& x, int n) {  // x ← L⁻ᵀx (x: n×m)
  constexpr int kN = M::RowsAtCompileTime;
  if constexpr (kN != Eigen::Dynamic) n = kN;
  for (Eigen::Index c = 0; c < x.cols(); ++c)
    for (int i = n - 1; i >= 0; --i) {
      double v = x(i, c);
      for (int p = i + 1; p < n; ++p) v -= L(p, i) * x(p, c);
      x(i, c) = v * L(i, i);
    }
}

}  // namespace

bool dataSized(const OcpQpDims& d, const OcpQp& qp) {
  const auto& q = qp.dims;
  if (q.N != d.N || q.nx != d.nx || q.nu != d.nu || q.nbu != d.nbu || q.nbx != d.nbx ||
      q.nsu != d.nsu || q.nsx != d.nsx || qp.stage.size() != static_cast<std::size_t>(d.N + 1) ||
      qp.x0.size() != d.nx)
    return false;
  for (int k = 0; k <= d.N; ++k) {
    const auto& s = qp.stage[k];
    const int nu = d.nuAt(k);
    const int nxn = k < d.N ? d.nx : 0;
    if (s.A.rows() != nxn || s.A.cols() != (nxn ? d.nx : 0) || s.B.rows() != nxn ||
        s.B.cols() != (nxn ? nu : 0) || s.b.size() != nxn || s.Q.rows() != d.nx ||
        s.Q.cols() != d.nx || s.S.rows() != nu || s.S.cols() != d.nx || s.R.rows() != nu ||
        s.R.cols() != nu || s.q.size() != d.nx || s.r.size() != nu)
      return false;
    auto hard = [](const HardBox& h, int n) {
      return h.idx.size() == n && h.lower.size() == n && h.upper.size() == n;
    };
    auto soft = [&](const SoftBox& h, int n) {
      return h.idx.size() == n && h.lower.size() == n && h.upper.size() == n &&
             h.Zl.size() == n && h.Zu.size() == n && h.zl.size() == n && h.zu.size() == n;
    };
    if (!hard(s.bu, d.nbu[k]) || !hard(s.bx, d.nbx[k]) || !soft(s.su, d.nsu[k]) ||
        !soft(s.sx, d.nsx[k]))
      return false;
  }
  return true;
}

bool solutionSized(const OcpQpDims& d, const OcpQpSolution& sol) {
  const auto n1 = static_cast<std::size_t>(d.N + 1), n = static_cast<std::size_t>(d.N);
  bool sized = sol.x.size() == n1 && sol.u.size() == n && sol.pi.size() == n &&
               sol.K0.rows() == d.nu && sol.K0.cols() == d.nx && sol.lam_lb.size() == n1 &&
               sol.lam_ub.size() == n1 && sol.t_lb.size() == n1 && sol.t_ub.size() == n1 &&
               sol.sl.size() == n1 && sol.su.size() == n1 && sol.lam_ls.size() == n1 &&
               sol.lam_us.size() == n1 && sol.t_ls.size() == n1 && sol.t_us.size() == n1;
  for (int k = 0; sized && k <= d.N; ++k) {
    const int nb = d.nbAt(k), ns = d.nsAt(k);
    sized = sol.x[k].size() == d.nx &&
            (k == d.N || (sol.u[k].size() == d.nu && sol.pi[k].size() == d.nx)) &&
            sol.lam_lb[k].size() == nb && sol.lam_ub[k].size() == nb && sol.t_lb[k].size() == nb &&
            sol.t_ub[k].size() == nb && sol.sl[k].size() == ns && sol.su[k].size() == ns &&
            sol.lam_ls[k].size() == ns && sol.lam_us[k].size() == ns &&
            sol.t_ls[k].size() == ns && sol.t_us[k].size() == ns;
  }
  return sized;
}

template <int NX, int NU>
Core<NX, NU>::Core(const OcpQpDims& dims, std::vector<int> xs, std::vector<int> us)
    : dims_(dims),
      N_(dims.N),
      nx_(xs.empty() ? dims.nx : static_cast<int>(xs.size())),
      nu_(us.empty() ? dims.nu : static_cast<int>(us.size())),
      full_(xs.empty() && us.empty()),
      xs_(std::move(xs)),
      us_(std::move(us)) {
  const auto n1 = static_cast<std::size_t>(N_ + 1);
  const auto n = static_cast<std::size_t>(N_);
  if (full_) {
    for (int i = 0; i < nx_; ++i) xs_.push_back(i);
    for (int i = 0; i < nu_; ++i) us_.push_back(i);
  }
  xloc_.assign(static_cast<std::size_t>(dims.nx), -1);
  uloc_.assign(static_cast<std::size_t>(dims.nu), -1);
  for (int i = 0; i < nx_; ++i) xloc_[xs_[i]] = i;
  for (int i = 0; i < nu_; ++i) uloc_[us_[i]] = i;
  if (!full_) {
    const auto sx = static_cast<std::size_t>(nx_), su = static_cast<std::size_t>(nu_);
    gA_.assign(n * sx * sx, 0.0);
    gB_.assign(n * sx * su, 0.0);
    gQ_.assign(n1 * sx * sx, 0.0);
    gS_.assign(n * su * sx, 0.0);
    gR_.assign(n * su * su, 0.0);
    gb_.assign(n * sx, 0.0);
    gq_.assign(n1 * sx, 0.0);
    gr_.assign(n * su, 0.0);
    gx0_.assign(sx, 0.0);
  }
  int cap = 0, scap = 0;
  for (int k = 0; k <= N_; ++k) {
    cap += dims.nbAt(k);
    scap += dims.nsAt(k);
  }
  off_.assign(n1 + 1, 0);
  soff_.assign(n1 + 1, 0);
  const auto nr = static_cast<std::size_t>(cap), ns = static_cast<std::size_t>(scap);
  comp_.assign(nr, 0);
  is_u_.assign(nr, 0);
  sidx_.assign(nr, -1);
  src_.assign(nr, 0);
  ssrc_.assign(ns, 0);
  lb_.assign(nr, -kInf);
  ub_.assign(nr, kInf);
  ml_.assign(nr, 0.0);
  mu_.assign(nr, 0.0);
  Zl_.assign(ns, 0.0);
  Zu_.assign(ns, 0.0);
  zl_.assign(ns, 0.0);
  zu_.assign(ns, 0.0);

  sizeAll(x_, n1, nx_);
  sizeAll(pi_, n, nx_);
  sizeAll(u_, n, nu_);
  for (auto* v : {&lam_l_, &lam_u_, &t_l_, &t_u_, &rpl_, &rpu_, &rcl_, &rcu_, &Wl_, &Wu_, &itl_, &itu_, &hrow_,
                  &grow_, &dlam_l_, &dlam_u_, &dt_l_, &dt_u_})
    *v = Eigen::VectorXd::Zero(cap);
  for (auto* v : {&s_l_, &s_u_, &lam_sl_, &lam_su_, &rsl_, &rsu_, &rcsl_, &rcsu_, &cl_, &cu_, &isl_, &isu_, &icl_, &icu_,
                  &gsl_, &gsu_, &ds_l_, &ds_u_, &dlam_sl_, &dlam_su_})
    *v = Eigen::VectorXd::Zero(scap);
  sizeAll(rx_, n1, nx_);
  sizeAll(rdyn_, n, nx_);
  sizeAll(ru_, n, nu_);
  sizeAll(dQ_, n1, nx_);
  sizeAll(gx_, n1, nx_);
  sizeAll(p_, n1, nx_);
  sizeAll(dR_, n, nu_);
  sizeAll(gu_, n, nu_);
  sizeAll(kff_, n, nu_);
  sizeAll(P_, n1, nx_, nx_);
  sizeAll(K_, n, nu_, nx_);
  sizeAll(Acl_, n, nx_, nx_);
  sizeAll(L_, n, nu_, nu_);
  PA_ = MXX::Zero(nx_, nx_);
  PB_ = MXU::Zero(nx_, nu_);
  Rb_ = MUU::Zero(nu_, nu_);
  Sb_ = MUX::Zero(nu_, nx_);
  w_ = VX::Zero(nx_);
  rb_ = VU::Zero(nu_);
  sizeAll(dx_, n1, nx_);
  sizeAll(dpi_, n, nx_);
  sizeAll(du_, n, nu_);
}

// ---- data -----------------------------------------------------------------------------------

template <int NX, int NU>
Load Core<NX, NU>::load(const OcpQp& qp) {
  const auto& d = qp.dims;
  if (std::isnan(qp.constant)) return Load::Nan;
  if (!full_) {
    // Gather the slice (column-major blocks, as the user's MatrixXd storage).
    auto gather = [](const Eigen::MatrixXd& M, const std::vector<int>& rows,
                     const std::vector<int>& cols, double* out) {
      for (std::size_t c = 0; c < cols.size(); ++c)
        for (std::size_t r = 0; r < rows.size(); ++r) *out++ = M(rows[r], cols[c]);
    };
    auto gatherV = [](const Eigen::VectorXd& v, const std::vector<int>& idx, double* out) {
      for (std::size_t i = 0; i < idx.size(); ++i) out[i] = v[idx[i]];
    };
    gatherV(qp.x0, xs_, gx0_.data());
    for (int k = 0; k <= N_; ++k) {
      const auto& s = qp.stage[k];
      gather(s.Q, xs_, xs_, &gQ_[k * nx_ * nx_]);
      gatherV(s.q, xs_, &gq_[k * nx_]);
      if (k == N_) break;
      gather(s.A, xs_, xs_, &gA_[k * nx_ * nx_]);
      gather(s.B, xs_, us_, &gB_[k * nx_ * nu_]);
      gather(s.S, us_, xs_, &gS_[k * nu_ * nx_]);
      gather(s.R, us_, us_, &gR_[k * nu_ * nu_]);
      gatherV(s.b, xs_, &gb_[k * nx_]);
      gatherV(s.r, us_, &gr_[k * nu_]);
    }
  }
  if (x0v(qp).hasNaN()) return Load::Nan;
  npairs_ = 0;
  bool infeasible = false;
  int row = 0, srow = 0;
  for (int k = 0; k <= N_; ++k) {
    const auto& s = qp.stage[k];
    const int nu = d.nuAt(k);
    if (k < N_ && (A(qp, k).hasNaN() || B(qp, k).hasNaN() || bv(qp, k).hasNaN() ||
                   S(qp, k).hasNaN() || R(qp, k).hasNaN() || rv(qp, k).hasNaN()))
      return Load::Nan;
    if (Q(qp, k).hasNaN() || qv(qp, k).hasNaN()) return Load::Nan;
    off_[k] = row;
    soff_[k] = srow;
    int pos = 0, spos = 0;  // position among the full problem's rows / soft rows of stage k
    auto addRows = [&](const Eigen::VectorXi& idx, const Eigen::VectorXd& lo,
                       const Eigen::VectorXd& up, int count, bool isU, const SoftBox* soft) {
      const int n = isU ? nu : dims_.nx;
      const std::vector<int>& loc = isU ? uloc_ : xloc_;
      for (int j = 0; j < count; ++j, ++pos) {
        if (idx[j] < 0 || idx[j] >= n) return false;
        const int c = loc[idx[j]];
        if (c < 0) {  // another slice's row
          if (soft) ++spos;
          continue;
        }
        comp_[row] = c;
        is_u_[row] = isU ? 1 : 0;
        src_[row] = pos;
        lb_[row] = lo[j];
        ub_[row] = up[j];
        ml_[row] = std::isfinite(lo[j]) ? 1.0 : 0.0;
        mu_[row] = std::isfinite(up[j]) ? 1.0 : 0.0;
        npairs_ += static_cast<int>(ml_[row] + mu_[row]);
        if (soft) {
          sidx_[row] = srow;
          ssrc_[srow] = spos++;
          Zl_[srow] = soft->Zl[j];
          Zu_[srow] = soft->Zu[j];
          zl_[srow] = soft->zl[j];
          zu_[srow] = soft->zu[j];
          if (!std::isfinite(Zl_[srow] + Zu_[srow] + zl_[srow] + zu_[srow])) return false;
          npairs_ += 2;
          ++srow;
        } else {
          sidx_[row] = -1;
          if (lo[j] > up[j]) infeasible = true;  // an empty box: no point can satisfy it
        }
        if (std::isnan(lo[j]) || std::isnan(up[j])) return false;
        ++row;
      }
      return true;
    };
    // A false return is a bad index (invalid) or NaN; tell them apart below.
    const bool ok = addRows(s.bu.idx, s.bu.lower, s.bu.upper, d.nbu[k], true, nullptr) &&
                    addRows(s.bx.idx, s.bx.lower, s.bx.upper, d.nbx[k], false, nullptr) &&
                    addRows(s.su.idx, s.su.lower, s.su.upper, d.nsu[k], true, &s.su) &&
                    addRows(s.sx.idx, s.sx.lower, s.sx.upper, d.nsx[k], false, &s.sx);
    if (!ok) {
      auto badIdx = [](const Eigen::VectorXi& idx, int n) {
        return idx.size() > 0 && (idx.minCoeff() < 0 || idx.maxCoeff() >= n);
      };
      if (badIdx(s.bu.idx, nu) || badIdx(s.su.idx, nu) || badIdx(s.bx.idx, dims_.nx) ||
          badIdx(s.sx.idx, dims_.nx))
        return Load::Invalid;
      return Load::Nan;
    }
  }
  off_[N_ + 1] = row;
  soff_[N_ + 1] = srow;
  nrows_ = row;
  nsoft_ = srow;
  return infeasible ? Load::Infeasible : Load::Ok;
}

// ---- initial points -------------------------------------------------------------------------

template <int NX, int NU>
void Core<NX, NU>::initCold(const OcpQp& qp, const OcpQpSettings& set) {
  // Inputs at 0 moved inside their hard boxes, states by a rollout of the dynamics (so the
  // equality residual starts at 0), slacks t ≥ thr and lam = mu0 / t (HPIPM-like).
  for (int k = 0; k < N_; ++k) u_[k].setZero();
  for (int k = 0; k < N_; ++k) {
    for (int i = off_[k]; i < off_[k + 1]; ++i) {
      if (!is_u_[i] || sidx_[i] >= 0) continue;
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
    for (int i = off_[k]; i < off_[k + 1]; ++i) {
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
    }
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
  // IPM needs them inside). Measured on the reference receding loop: m = 1e-5 takes 3.5
  // iterations per step, 1e-4 4.2; raising only the smaller of each pair to t·lam ≥ m (so mu
  // starts lower) took 3.1-3.2 but let 5-10 % of the steps end in step_failure (a t of 1e-10
  // on a row that must leave the bound blocks the step).
  const double m = set.warm_start_min;
  for (int k = 0; k <= N_; ++k) {
    for (int i = off_[k]; i < off_[k + 1]; ++i) {
      const int j = src_[i];
      t_l_[i] = ml_[i] > 0 ? std::max(sol.t_lb[k][j], m) : 1.0;
      t_u_[i] = mu_[i] > 0 ? std::max(sol.t_ub[k][j], m) : 1.0;
      lam_l_[i] = ml_[i] * std::max(sol.lam_lb[k][j], m);
      lam_u_[i] = mu_[i] * std::max(sol.lam_ub[k][j], m);
    }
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

// ---- residuals ------------------------------------------------------------------------------

template <int NX, int NU>
void Core<NX, NU>::residuals(const OcpQp& qp) {
  double stat = 0.0, eq = 0.0, ineq = 0.0, comp = 0.0, musum = 0.0;
  for (int k = 0; k <= N_; ++k) {
    if (k < N_) {
      ru_[k].noalias() = R(qp, k) * u_[k] + S(qp, k) * x_[k] + rv(qp, k) + B(qp, k).transpose() * pi_[k];
      rdyn_[k].noalias() = A(qp, k) * x_[k] + B(qp, k) * u_[k] + bv(qp, k) - x_[k + 1];
      eq = std::max(eq, rdyn_[k].cwiseAbs().maxCoeff());
    }
    if (k > 0) {
      rx_[k].noalias() = Q(qp, k) * x_[k] + qv(qp, k) - pi_[k - 1];
      if (k < N_) {
        rx_[k].noalias() += S(qp, k).transpose() * u_[k];
        rx_[k].noalias() += A(qp, k).transpose() * pi_[k];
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

// ---- Newton step ----------------------------------------------------------------------------

template <int NX, int NU>
bool Core<NX, NU>::factorize(const OcpQp& qp, double reg) {
  for (int k = 0; k <= N_; ++k) {
    dQ_[k].setZero();
    if (k < N_) dR_[k].setConstant(reg);
    for (int i = off_[k]; i < off_[k + 1]; ++i) {
      // Reciprocals once per factorisation: step() (twice per iteration) only multiplies.
      const double itl = ml_[i] / t_l_[i], itu = mu_[i] / t_u_[i];
      itl_[i] = itl;
      itu_[i] = itu;
      const double wl = lam_l_[i] * itl, wu = lam_u_[i] * itu;
      Wl_[i] = wl;
      Wu_[i] = wu;
      double h = wl + wu;
      const int si = sidx_[i];
      if (si >= 0) {
        // Eliminate the slacks: [W, ±W; ±W, Z + W + lam_s/s] → W − W²/c = W·(Z + lam_s/s)/c,
        // c = Z + W + lam_s/s; the product form avoids cancellation when W ≫ Z (active row).
        isl_[si] = 1.0 / s_l_[si];
        isu_[si] = 1.0 / s_u_[si];
        const double el = Zl_[si] + lam_sl_[si] * isl_[si], eu = Zu_[si] + lam_su_[si] * isu_[si];
        cl_[si] = el + wl;
        cu_[si] = eu + wu;
        icl_[si] = 1.0 / cl_[si];
        icu_[si] = 1.0 / cu_[si];
        h = wl * el * icl_[si] + wu * eu * icu_[si];
      }
      hrow_[i] = h;
      (is_u_[i] ? dR_[k][comp_[i]] : dQ_[k][comp_[i]]) += h;
    }
  }
  // Backward Riccati recursion on the reduced Hessians.
  P_[N_] = Q(qp, N_);
  P_[N_].diagonal() += dQ_[N_];
  for (int k = N_ - 1; k >= 0; --k) {
    const auto Ak = A(qp, k);
    const auto Bk = B(qp, k);
    PB_.noalias() = P_[k + 1] * Bk;
    Rb_ = R(qp, k);
    Rb_.diagonal() += dR_[k];
    Rb_.noalias() += Bk.transpose() * PB_;
    if (!cholesky(Rb_, L_[k], nu_)) return false;
    PA_.noalias() = P_[k + 1] * Ak;
    Sb_ = S(qp, k);
    Sb_.noalias() += PB_.transpose() * Ak;  // Bᵀ P A (P symmetric)
    // Square-root form: Ls = L⁻¹S̄, P = Q̄ − LsᵀLs (symmetric by construction), K = −L⁻ᵀLs.
    lowerSolve(L_[k], Sb_, nu_);
    K_[k] = -Sb_;
    upperSolve(L_[k], K_[k], nu_);
    // Closed-loop A + BK: step()'s recursions then carry one matrix-vector product per stage
    // on their critical path instead of two dependent ones.
    Acl_[k] = Ak;
    Acl_[k].noalias() += Bk * K_[k];
    if (k > 0) {
      // P = Q̄ + Aᵀ(PA) − LsᵀLs on the lower triangle, mirrored: P is symmetric, so the upper
      // half would repeat the same dot products.
      const auto Qk = Q(qp, k);
      const int n = nx_, m = nu_;
      for (int j = 0; j < n; ++j) {
        for (int i = j; i < n; ++i) {
          double v = Qk(i, j);
          for (int r = 0; r < n; ++r) v += Ak(r, i) * PA_(r, j);
          for (int r = 0; r < m; ++r) v -= Sb_(r, i) * Sb_(r, j);
          P_[k](i, j) = v;
          P_[k](j, i) = v;
        }
        P_[k](j, j) += dQ_[k][j];
      }
    }
  }
  return true;
}

template <int NX, int NU>
void Core<NX, NU>::step(const OcpQp& qp) {
  // Reduced gradients: g = r_d + Cᵀ T⁻¹(r_c + Λ r_p), with the slacks eliminated.
  for (int k = 0; k <= N_; ++k) {
    if (k < N_) gu_[k] = ru_[k];
    if (k > 0) gx_[k] = rx_[k];
    for (int i = off_[k]; i < off_[k + 1]; ++i) {
      const double rl = (rcl_[i] + lam_l_[i] * rpl_[i]) * itl_[i];
      const double rr = (rcu_[i] + lam_u_[i] * rpu_[i]) * itu_[i];
      double g = rl - rr;
      const int si = sidx_[i];
      if (si >= 0) {
        const double al = rsl_[si] + rcsl_[si] * isl_[si], au = rsu_[si] + rcsu_[si] * isu_[si];
        gsl_[si] = al + rl;
        gsu_[si] = au + rr;
        // rl − W·(al + rl)/c = (rl·(c − W) − W·al)/c, again without cancellation.
        g = ((cl_[si] - Wl_[i]) * rl - Wl_[i] * al) * icl_[si] -
            ((cu_[si] - Wu_[i]) * rr - Wu_[i] * au) * icu_[si];
      }
      grow_[i] = g;
      (is_u_[i] ? gu_[k][comp_[i]] : gx_[k][comp_[i]]) += g;
    }
  }
  // Backward pass for the linear terms.
  p_[N_] = gx_[N_];
  for (int k = N_ - 1; k >= 0; --k) {
    w_.noalias() = P_[k + 1] * rdyn_[k];
    w_ += p_[k + 1];
    rb_ = gu_[k];
    rb_.noalias() += B(qp, k).transpose() * w_;
    kff_[k] = -rb_;
    lowerSolve(L_[k], kff_[k], nu_);
    upperSolve(L_[k], kff_[k], nu_);
    if (k > 0) {
      // gx + Aᵀw + Kᵀ(gu + Bᵀw) = gx + Kᵀgu + (A + BK)ᵀw.
      p_[k] = gx_[k];
      p_[k].noalias() += K_[k].transpose() * gu_[k];
      p_[k].noalias() += Acl_[k].transpose() * w_;
    }
  }
  // Forward pass: dx' = rdyn + A dx + B(kff + K dx) = rdyn + B kff + (A + BK) dx.
  dx_[0].setZero();
  for (int k = 0; k < N_; ++k) {
    du_[k] = kff_[k];
    du_[k].noalias() += K_[k] * dx_[k];
    dx_[k + 1] = rdyn_[k];
    dx_[k + 1].noalias() += B(qp, k) * kff_[k];
    dx_[k + 1].noalias() += Acl_[k] * dx_[k];
    dpi_[k] = p_[k + 1];
    dpi_[k].noalias() += P_[k + 1] * dx_[k + 1];
  }
  // Bound rows.
  for (int k = 0; k <= N_; ++k) {
    for (int i = off_[k]; i < off_[k + 1]; ++i) {
      const double dv = is_u_[i] ? du_[k][comp_[i]] : dx_[k][comp_[i]];
      const int si = sidx_[i];
      double dsl = 0.0, dsu = 0.0;
      if (si >= 0) {
        dsl = ds_l_[si] = -(gsl_[si] + Wl_[i] * dv) * icl_[si];
        dsu = ds_u_[si] = -(gsu_[si] - Wu_[i] * dv) * icu_[si];
      }
      dt_l_[i] = ml_[i] * (dv + dsl + rpl_[i]);
      dt_u_[i] = mu_[i] * (-dv + dsu + rpu_[i]);
      // The multiplier of the tighter side (larger W = lam/t) from the reduced stationarity the
      // Riccati step satisfied, dlam_l − dlam_u = −(h·dv + g), the other from its complementarity
      // (the same step in exact arithmetic): dividing by a tiny t would amplify round-off into
      // the stationarity residual and stall the last iterations.
      const double net = -(hrow_[i] * dv + grow_[i]);
      if (Wu_[i] >= Wl_[i]) {
        dlam_l_[i] = -(rcl_[i] + lam_l_[i] * dt_l_[i]) * itl_[i];
        dlam_u_[i] = mu_[i] * (dlam_l_[i] - net);
      } else {
        dlam_u_[i] = -(rcu_[i] + lam_u_[i] * dt_u_[i]) * itu_[i];
        dlam_l_[i] = ml_[i] * (dlam_u_[i] + net);
      }
      if (si >= 0) {
        // The slack multipliers from the linearised slack stationarity Z·s + z − lam − lam_s
        // rather than from lam_s·s (same step in exact arithmetic): on a degenerate soft row
        // (t, s → 0 together) dividing by s amplifies round-off into that residual.
        dlam_sl_[si] = rsl_[si] + Zl_[si] * dsl - dlam_l_[i];
        dlam_su_[si] = rsu_[si] + Zu_[si] * dsu - dlam_u_[i];
      }
    }
  }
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

// ---- infeasibility --------------------------------------------------------------------------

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

template <int NX, int NU>
void Core<NX, NU>::writeSolution(OcpQpSolution& sol) const {
  for (int k = 0; k <= N_; ++k)
    for (int i = 0; i < nx_; ++i) sol.x[k][xs_[i]] = x_[k][i];
  for (int k = 0; k < N_; ++k) {
    for (int i = 0; i < nu_; ++i) sol.u[k][us_[i]] = u_[k][i];
    for (int i = 0; i < nx_; ++i) sol.pi[k][xs_[i]] = pi_[k][i];
  }
  for (int k = 0; k <= N_; ++k) {
    for (int i = off_[k]; i < off_[k + 1]; ++i) {
      const int j = src_[i];
      sol.lam_lb[k][j] = lam_l_[i];
      sol.lam_ub[k][j] = lam_u_[i];
      sol.t_lb[k][j] = ml_[i] > 0 ? t_l_[i] : kInf;
      sol.t_ub[k][j] = mu_[i] > 0 ? t_u_[i] : kInf;
    }
    for (int i = soff_[k]; i < soff_[k + 1]; ++i) {
      const int j = ssrc_[i];
      sol.sl[k][j] = s_l_[i];
      sol.su[k][j] = s_u_[i];
      sol.lam_ls[k][j] = lam_sl_[i];
      sol.lam_us[k][j] = lam_su_[i];
      sol.t_ls[k][j] = s_l_[i];
      sol.t_us[k][j] = s_u_[i];
    }
  }
  // This slice's block of K0 (the caller zeroes the coupling blocks of a decomposed problem).
  for (int j = 0; j < nx_; ++j)
    for (int i = 0; i < nu_; ++i) sol.K0(us_[i], xs_[j]) = K_[0](i, j);
}

// ---- the iteration --------------------------------------------------------------------------

template <int NX, int NU>
SolveInfo Core<NX, NU>::iterate(const OcpQp& qp, OcpQpSolution& sol, bool warm,
                                const OcpQpSettings& set) {
  using Clock = std::chrono::steady_clock;
  const auto start = Clock::now();
  SolveInfo info;
  auto elapsed = [&] { return std::chrono::duration<double>(Clock::now() - start).count(); };
  auto finish = [&](SolveStatus st) {
    info.status = st;
    info.solve_time = elapsed();
    return info;
  };

  if (warm) initWarm(qp, sol, set);
  else initCold(qp, set);

  SolveStatus status = SolveStatus::MaxIterations;
  bool factorized = false;
  bool adaptive_tau = true;
  double overshoot = 0.0;  // step length the last step took beyond τ_min's
  for (int it = 0;; ++it) {
    residuals(qp);
    // Complementarity is tested on its mean (the barrier parameter mu, as HPIPM's res_mu): one
    // slowly converging pair would otherwise drive mu, and the Newton system's conditioning,
    // decades further than the other residuals need.
    if (res_stat_ <= set.tol_stat && res_eq_ <= set.tol_eq && res_ineq_ <= set.tol_ineq &&
        mu_avg_ <= set.tol_comp) {
      status = SolveStatus::Solved;
      break;
    }
    if (it >= set.max_iterations) {
      status = infeasibilityCertificate(qp) ? SolveStatus::Infeasible : SolveStatus::MaxIterations;
      break;
    }
    if (it > 0 && elapsed() > set.time_limit) {
      status = SolveStatus::TimeLimit;
      break;
    }
    if (it > 0 && nrows_ > nsoft_ && infeasibilityCertificate(qp)) {
      status = SolveStatus::Infeasible;
      break;
    }
    // Near convergence W = lam/t spans many decades and round-off can make a reduced input
    // Hessian lose definiteness: retry once with a stronger regularisation before giving up.
    if (!factorize(qp, set.reg) && !factorize(qp, std::max(1e-8, 1e3 * set.reg))) {
      if (overshoot > 0.0) {
        // The last step went past the fixed fraction to the boundary (τ > τ_min): its W = lam/t
        // may be what broke the factorisation. Step back to τ_min along the same direction
        // (still in dx_, du_, ...) and keep τ_min from here on.
        move(-overshoot);
        overshoot = 0.0;
        adaptive_tau = false;
        continue;
      }
      status = SolveStatus::StepFailure;
      break;
    }
    factorized = true;
    // Predictor (affine scaling): r_c = lam∘t.
    const Eigen::Index nr = nrows_, ns = nsoft_;
    rcl_.head(nr) = lam_l_.head(nr).cwiseProduct(t_l_.head(nr));
    rcu_.head(nr) = lam_u_.head(nr).cwiseProduct(t_u_.head(nr));
    rcsl_.head(ns) = lam_sl_.head(ns).cwiseProduct(s_l_.head(ns));
    rcsu_.head(ns) = lam_su_.head(ns).cwiseProduct(s_u_.head(ns));
    step(qp);
    double alpha = std::min(1.0, maxStep());
    double alpha_min_tau = alpha;  // the step length τ_min would give
    if (npairs_ > 0) {
      // Mehrotra's centring σ = (mu_aff / mu)³ and second-order correction Δlam_aff∘Δt_aff.
      double muaff = 0.0;
      for (int i = 0; i < nrows_; ++i)
        muaff += (lam_l_[i] + alpha * dlam_l_[i]) * (t_l_[i] + alpha * dt_l_[i]) +
                 (lam_u_[i] + alpha * dlam_u_[i]) * (t_u_[i] + alpha * dt_u_[i]);
      for (int i = 0; i < nsoft_; ++i)
        muaff += (lam_sl_[i] + alpha * dlam_sl_[i]) * (s_l_[i] + alpha * ds_l_[i]) +
                 (lam_su_[i] + alpha * dlam_su_[i]) * (s_u_[i] + alpha * ds_u_[i]);
      muaff /= npairs_;
      const double ratio = mu_avg_ > 0 ? std::clamp(muaff / mu_avg_, 0.0, 1.0) : 0.0;
      // Centre no lower than tol_comp / 10: driving mu further buys nothing, and the W = lam/t
      // of 1e16 and more that it brings amplify round-off into the stationarity residual until
      // it stalls above tol_stat or the factorisation fails (at tol_comp = 1e-13, 6 of 300
      // random problems ended in step_failure without this floor, none with it).
      const double smu = std::max(ratio * ratio * ratio * mu_avg_, 0.1 * set.tol_comp);
      for (int i = 0; i < nrows_; ++i) {
        rcl_[i] = ml_[i] * (rcl_[i] + dlam_l_[i] * dt_l_[i] - smu);
        rcu_[i] = mu_[i] * (rcu_[i] + dlam_u_[i] * dt_u_[i] - smu);
      }
      for (int i = 0; i < nsoft_; ++i) {
        rcsl_[i] += dlam_sl_[i] * ds_l_[i] - smu;
        rcsu_[i] += dlam_su_[i] * ds_u_[i] - smu;
      }
      step(qp);
      // Fraction to the boundary τ = max(τ_min, 1 − mu), as IPOPT's (Wächter & Biegler 2006,
      // eq. 8): a fixed 0.995 caps every residual's reduction at 200× per iteration once the
      // full step reaches the boundary of the active rows (t → 0), which it does near the
      // optimum. Capped below 1 so the blocking slack stays positive.
      const double amax = maxStep();
      const double tau = adaptive_tau
                             ? std::clamp(1.0 - mu_avg_, set.fraction_to_boundary, 1.0 - 1e-10)
                             : set.fraction_to_boundary;
      alpha = std::min(1.0, tau * amax);
      alpha_min_tau = std::min(1.0, set.fraction_to_boundary * amax);
    }
    if (!(alpha >= set.min_step)) {
      status = SolveStatus::StepFailure;
      break;
    }
    // Never take a non-finite step (would put NaN in the output).
    bool finite = std::isfinite(dlam_l_.head(nr).sum() + dlam_u_.head(nr).sum() +
                                dt_l_.head(nr).sum() + dt_u_.head(nr).sum() +
                                ds_l_.head(ns).sum() + ds_u_.head(ns).sum() +
                                dlam_sl_.head(ns).sum() + dlam_su_.head(ns).sum());
    for (int k = 0; finite && k < N_; ++k)
      finite = std::isfinite(du_[k].sum() + dx_[k + 1].sum() + dpi_[k].sum());
    if (!finite) {
      status = SolveStatus::StepFailure;
      break;
    }
    move(alpha);
    overshoot = alpha - alpha_min_tau;
    ++info.iterations;
  }
  if (!factorized) {
    // Converged at the start point: factorise once so K0 belongs to this point.
    if (!factorize(qp, set.reg)) K_[0].setZero();
  }
  info.residuals = {res_stat_, res_eq_, res_ineq_, res_comp_};
  writeSolution(sol);
  info.objective = objectiveValue(qp);
  if (full_) sol.objective = info.objective;
  return finish(status);
}

template class Core<Eigen::Dynamic, Eigen::Dynamic>;
template class Core<12, 3>;
// The independent chains of the slung hover model in the heading frame (ocp_qp_solver.cpp).
template class Core<5, 1>;
template class Core<2, 1>;

}  // namespace slung::qp::detail
