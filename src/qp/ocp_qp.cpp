// OCP-QP dimensions, data, solution: construction, shifting, objective, KKT residuals.
#include "slung/qp/ocp_qp.hpp"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <tuple>
#include <utility>

namespace slung::qp {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

void sizeHard(HardBox& b, int n) {
  b.idx = Eigen::VectorXi::LinSpaced(n, 0, n - 1);
  b.lower = Eigen::VectorXd::Constant(n, -kInf);
  b.upper = Eigen::VectorXd::Constant(n, kInf);
}

void sizeSoft(SoftBox& b, int n) {
  b.idx = Eigen::VectorXi::LinSpaced(n, 0, n - 1);
  b.lower = Eigen::VectorXd::Constant(n, -kInf);
  b.upper = Eigen::VectorXd::Constant(n, kInf);
  b.Zl = b.Zu = b.zl = b.zu = Eigen::VectorXd::Zero(n);
}

}  // namespace

OcpQpDims OcpQpDims::uniform(int N, int nx, int nu, int nbu, int nbx, int nsu, int nsx) {
  OcpQpDims d;
  d.N = N;
  d.nx = nx;
  d.nu = nu;
  const auto n = static_cast<std::size_t>(std::max(N + 1, 0));
  d.nbu.assign(n, nbu);
  d.nsu.assign(n, nsu);
  d.nbx.assign(n, nbx);
  d.nsx.assign(n, nsx);
  if (n > 0) {
    d.nbu.back() = 0;
    d.nsu.back() = 0;
    d.nbx.front() = 0;
    d.nsx.front() = 0;
  }
  return d;
}

OcpQp::OcpQp(const OcpQpDims& d) : dims(d), x0(Eigen::VectorXd::Zero(d.nx)) {
  stage.resize(static_cast<std::size_t>(d.N + 1));
  for (int k = 0; k <= d.N; ++k) {
    auto& s = stage[static_cast<std::size_t>(k)];
    const int nu = d.nuAt(k);
    const int nxn = k < d.N ? d.nx : 0;  // dynamics only up to N-1
    s.A = Eigen::MatrixXd::Zero(nxn, nxn == 0 ? 0 : d.nx);
    s.B = Eigen::MatrixXd::Zero(nxn, nxn == 0 ? 0 : nu);
    s.b = Eigen::VectorXd::Zero(nxn);
    s.Q = Eigen::MatrixXd::Zero(d.nx, d.nx);
    s.S = Eigen::MatrixXd::Zero(nu, d.nx);
    s.R = Eigen::MatrixXd::Zero(nu, nu);
    s.q = Eigen::VectorXd::Zero(d.nx);
    s.r = Eigen::VectorXd::Zero(nu);
    sizeHard(s.bu, d.nbu[static_cast<std::size_t>(k)]);
    sizeHard(s.bx, d.nbx[static_cast<std::size_t>(k)]);
    sizeSoft(s.su, d.nsu[static_cast<std::size_t>(k)]);
    sizeSoft(s.sx, d.nsx[static_cast<std::size_t>(k)]);
  }
}

void OcpQp::setTimeInvariant(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                             const Eigen::VectorXd& b, const Eigen::MatrixXd& Q,
                             const Eigen::MatrixXd& R, const Eigen::MatrixXd& QN) {
  for (int k = 0; k < dims.N; ++k) {
    auto& s = stage[static_cast<std::size_t>(k)];
    s.A = A;
    s.B = B;
    s.b = b;
    s.Q = Q;
    s.R = R;
  }
  stage[static_cast<std::size_t>(dims.N)].Q = QN;
}

OcpQpSolution::OcpQpSolution(const OcpQpDims& d) {
  const auto n1 = static_cast<std::size_t>(d.N + 1);
  x.assign(n1, Eigen::VectorXd::Zero(d.nx));
  u.assign(static_cast<std::size_t>(d.N), Eigen::VectorXd::Zero(d.nu));
  pi.assign(static_cast<std::size_t>(d.N), Eigen::VectorXd::Zero(d.nx));
  for (auto* v : {&sl, &su, &lam_lb, &lam_ub, &lam_ls, &lam_us, &t_lb, &t_ub, &t_ls, &t_us})
    v->resize(n1);
  for (int k = 0; k <= d.N; ++k) {
    const auto i = static_cast<std::size_t>(k);
    const int nb = d.nbAt(k), ns = d.nsAt(k);
    sl[i] = su[i] = lam_ls[i] = lam_us[i] = t_ls[i] = t_us[i] = Eigen::VectorXd::Zero(ns);
    lam_lb[i] = lam_ub[i] = t_lb[i] = t_ub[i] = Eigen::VectorXd::Zero(nb);
  }
  K0 = Eigen::MatrixXd::Zero(d.nu, d.nx);
}

namespace {

/// v[k] takes v[k + 1]'s values for k = 0 … last − 1 wherever the two have the same size, v[last]
/// keeps its own. Along each run of equal sizes the vectors' storage is rotated by swaps (no
/// copy, no allocation) and the run's last element copied once.
void shiftStages(std::vector<Eigen::VectorXd>& v, std::size_t last) {
  std::size_t a = 0;
  while (a < last) {
    std::size_t b = a;
    while (b < last && v[b + 1].size() == v[a].size()) ++b;
    if (b > a) {
      for (std::size_t k = a; k < b; ++k) v[k].swap(v[k + 1]);
      v[b] = v[b - 1];
    }
    a = b + 1;
  }
}

}  // namespace

void shiftSolution(OcpQpSolution& s) {
  const std::size_t N = s.u.size();
  if (N == 0) return;
  // x[0] is overwritten by the next x0 anyway; shift everything else one stage forward. Bound
  // rows of stage k+1 move to stage k only where the layouts agree (same counts).
  shiftStages(s.u, N - 1);
  shiftStages(s.pi, N - 1);
  shiftStages(s.x, N);
  for (auto* v : {&s.sl, &s.su, &s.lam_lb, &s.lam_ub, &s.lam_ls, &s.lam_us, &s.t_lb, &s.t_ub,
                  &s.t_ls, &s.t_us})
    shiftStages(*v, N);
}

// ---- input checks ---------------------------------------------------------------------------

const char* toString(InputError e) {
  switch (e) {
    case InputError::None: return "none";
    case InputError::InvalidDims: return "invalid_dims";
    case InputError::SizeMismatch: return "size_mismatch";
    case InputError::IndexOutOfRange: return "index_out_of_range";
    case InputError::NotFinite: return "not_finite";
    case InputError::NotSymmetric: return "not_symmetric";
    case InputError::QNotPsd: return "q_not_psd";
    case InputError::RNotPd: return "r_not_pd";
    case InputError::NegativeWeight: return "negative_weight";
  }
  return "unknown";
}

InputCheck checkDims(const OcpQpDims& d) {
  auto fail = [](const std::string& m) { return InputCheck{InputError::InvalidDims, m}; };
  if (d.N < 1) return fail("dims.N = " + std::to_string(d.N) + ", needs >= 1");
  if (d.nx < 1) return fail("dims.nx = " + std::to_string(d.nx) + ", needs >= 1");
  if (d.nu < 1) return fail("dims.nu = " + std::to_string(d.nu) + ", needs >= 1");
  const auto n1 = static_cast<std::size_t>(d.N + 1);
  const std::pair<const char*, const std::vector<int>*> counts[] = {
      {"nbu", &d.nbu}, {"nbx", &d.nbx}, {"nsu", &d.nsu}, {"nsx", &d.nsx}};
  for (const auto& [name, v] : counts) {
    if (v->size() != n1)
      return fail(std::string("dims.") + name + " has " + std::to_string(v->size()) +
                  " entries, needs N+1 = " + std::to_string(n1));
  }
  for (int k = 0; k <= d.N; ++k) {
    const auto i = static_cast<std::size_t>(k);
    const int nu = d.nuAt(k);
    const int limit[] = {nu, d.nx, nu, d.nx};
    int j = 0;
    for (const auto& [name, v] : counts) {
      const int c = (*v)[i];
      const int maxc = (k == 0 && (j == 1 || j == 3)) ? 0 : limit[j];
      if (c < 0 || c > maxc)
        return fail(std::string("dims.") + name + "[" + std::to_string(k) + "] = " +
                    std::to_string(c) + ", allowed 0.." + std::to_string(maxc) +
                    (maxc == 0 && k == 0 ? " (x_0 is fixed)" : maxc == 0 ? " (no input at stage N)" : ""));
      ++j;
    }
  }
  return {};
}

namespace {

std::string at(int k, const char* field) { return "stage " + std::to_string(k) + ": " + field; }

bool hasNan(const Eigen::VectorXd& v) { return v.hasNaN(); }

InputCheck checkBox(int k, const char* name, const Eigen::VectorXi& idx, const Eigen::VectorXd& lo,
                    const Eigen::VectorXd& up, int count, int n) {
  if (idx.size() != count || lo.size() != count || up.size() != count)
    return {InputError::SizeMismatch,
            at(k, name) + " has idx/lower/upper of sizes " + std::to_string(idx.size()) + "/" +
                std::to_string(lo.size()) + "/" + std::to_string(up.size()) + ", needs " +
                std::to_string(count)};
  for (int j = 0; j < count; ++j) {
    if (idx[j] < 0 || idx[j] >= n)
      return {InputError::IndexOutOfRange, at(k, name) + ".idx[" + std::to_string(j) +
                                                   "] = " + std::to_string(idx[j]) +
                                                   ", allowed 0.." + std::to_string(n - 1)};
  }
  if (hasNan(lo) || hasNan(up))
    return {InputError::NotFinite, at(k, name) + " lower/upper contains NaN"};
  return {};
}

InputCheck checkMat(int k, const char* name, const Eigen::MatrixXd& m, Eigen::Index rows,
                    Eigen::Index cols) {
  if (m.rows() != rows || m.cols() != cols)
    return {InputError::SizeMismatch, at(k, name) + " is " + std::to_string(m.rows()) + "x" +
                                           std::to_string(m.cols()) + ", needs " +
                                           std::to_string(rows) + "x" + std::to_string(cols)};
  if (!m.allFinite()) return {InputError::NotFinite, at(k, name) + " contains NaN or inf"};
  return {};
}

}  // namespace

InputCheck checkData(const OcpQp& qp) {
  const auto& d = qp.dims;
  if (auto c = checkDims(d); !c.ok()) return c;
  if (qp.stage.size() != static_cast<std::size_t>(d.N + 1))
    return {InputError::SizeMismatch, "qp.stage has " + std::to_string(qp.stage.size()) +
                                           " entries, needs N+1 = " + std::to_string(d.N + 1)};
  if (auto c = checkMat(0, "x0", qp.x0, d.nx, 1); !c.ok()) {
    c.message = "x0" + c.message.substr(c.message.find(':') + 5);
    return c;
  }
  if (!std::isfinite(qp.constant)) return {InputError::NotFinite, "qp.constant is not finite"};
  for (int k = 0; k <= d.N; ++k) {
    const auto& s = qp.stage[static_cast<std::size_t>(k)];
    const auto i = static_cast<std::size_t>(k);
    const int nu = d.nuAt(k);
    const int nxn = k < d.N ? d.nx : 0;
    const std::tuple<const char*, const Eigen::MatrixXd*, Eigen::Index, Eigen::Index> mats[] = {
        {"A", &s.A, nxn, nxn ? d.nx : 0}, {"B", &s.B, nxn, nxn ? nu : 0},
        {"Q", &s.Q, d.nx, d.nx},          {"S", &s.S, nu, d.nx},
        {"R", &s.R, nu, nu}};
    for (const auto& [name, m, r, c] : mats)
      if (auto e = checkMat(k, name, *m, r, c); !e.ok()) return e;
    if (auto e = checkMat(k, "b", s.b, nxn, 1); !e.ok()) return e;
    if (auto e = checkMat(k, "q", s.q, d.nx, 1); !e.ok()) return e;
    if (auto e = checkMat(k, "r", s.r, nu, 1); !e.ok()) return e;
    if (auto e = checkBox(k, "bu", s.bu.idx, s.bu.lower, s.bu.upper, d.nbu[i], nu); !e.ok())
      return e;
    if (auto e = checkBox(k, "bx", s.bx.idx, s.bx.lower, s.bx.upper, d.nbx[i], d.nx); !e.ok())
      return e;
    const std::tuple<const char*, const SoftBox*, int, int> softs[] = {
        {"su", &s.su, d.nsu[i], nu}, {"sx", &s.sx, d.nsx[i], d.nx}};
    for (const auto& [name, sb, count, n] : softs) {
      if (auto e = checkBox(k, name, sb->idx, sb->lower, sb->upper, count, n); !e.ok()) return e;
      const std::pair<const char*, const Eigen::VectorXd*> w[] = {
          {"Zl", &sb->Zl}, {"Zu", &sb->Zu}, {"zl", &sb->zl}, {"zu", &sb->zu}};
      for (const auto& [wn, wv] : w) {
        const std::string field = std::string(name) + "." + wn;
        if (wv->size() != count)
          return {InputError::SizeMismatch, at(k, field.c_str()) + " has size " +
                                                 std::to_string(wv->size()) + ", needs " +
                                                 std::to_string(count)};
        if (!wv->allFinite())
          return {InputError::NotFinite, at(k, field.c_str()) + " contains NaN or inf"};
        for (int j = 0; j < count; ++j)
          if ((*wv)[j] < 0.0)
            return {InputError::NegativeWeight, at(k, field.c_str()) + "[" + std::to_string(j) +
                                                     "] = " + std::to_string((*wv)[j]) +
                                                     ", needs >= 0"};
      }
    }
    // Convexity: symmetric Q, R; R ≻ 0; the stage Hessian [Q Sᵀ; S R] ⪰ 0.
    const double symTol = 1e-9;
    const double scaleQ = std::max(1.0, s.Q.cwiseAbs().maxCoeff());
    if ((s.Q - s.Q.transpose()).cwiseAbs().maxCoeff() > symTol * scaleQ)
      return {InputError::NotSymmetric, at(k, "Q") + " is not symmetric"};
    if (nu > 0) {
      const double scaleR = std::max(1.0, s.R.cwiseAbs().maxCoeff());
      if ((s.R - s.R.transpose()).cwiseAbs().maxCoeff() > symTol * scaleR)
        return {InputError::NotSymmetric, at(k, "R") + " is not symmetric"};
      Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> er(s.R, Eigen::EigenvaluesOnly);
      if (er.eigenvalues().minCoeff() <= 0.0)
        return {InputError::RNotPd, at(k, "R") + " not positive definite (smallest eigenvalue " +
                                          std::to_string(er.eigenvalues().minCoeff()) +
                                          ", needs > 0)"};
    }
    Eigen::MatrixXd H(d.nx + nu, d.nx + nu);
    H << s.Q, s.S.transpose(), s.S, s.R;
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eh(H, Eigen::EigenvaluesOnly);
    const double emin = eh.eigenvalues().minCoeff();
    if (emin < -1e-9 * std::max(1.0, eh.eigenvalues().cwiseAbs().maxCoeff()))
      return {InputError::QNotPsd,
              at(k, "[Q S'; S R]") + " not positive semidefinite (smallest eigenvalue " +
                  std::to_string(emin) + ", needs >= 0)"};
  }
  return {};
}

// ---- objective and residuals ----------------------------------------------------------------

double objective(const OcpQp& qp, const OcpQpSolution& sol) {
  const auto& d = qp.dims;
  double f = qp.constant;
  for (int k = 0; k <= d.N; ++k) {
    const auto i = static_cast<std::size_t>(k);
    const auto& s = qp.stage[i];
    const Eigen::VectorXd& x = sol.x[i];
    f += 0.5 * x.dot(s.Q * x) + s.q.dot(x);
    if (k < d.N) {
      const Eigen::VectorXd& u = sol.u[i];
      f += 0.5 * u.dot(s.R * u) + u.dot(s.S * x) + s.r.dot(u);
    }
    const int nsu = d.nsu[i];
    for (int j = 0; j < d.nsAt(k); ++j) {
      const SoftBox& sb = j < nsu ? s.su : s.sx;
      const int jj = j < nsu ? j : j - nsu;
      const double a = sol.sl[i][j], b = sol.su[i][j];
      f += 0.5 * sb.Zl[jj] * a * a + sb.zl[jj] * a + 0.5 * sb.Zu[jj] * b * b + sb.zu[jj] * b;
    }
  }
  return f;
}

KktResiduals kktResiduals(const OcpQp& qp, const OcpQpSolution& sol) {
  const auto& d = qp.dims;
  KktResiduals res;
  auto upd = [](double& m, double v) { m = std::max(m, std::abs(v)); };
  for (int k = 0; k <= d.N; ++k) {
    const auto i = static_cast<std::size_t>(k);
    const auto& s = qp.stage[i];
    const int nu = d.nuAt(k);
    Eigen::VectorXd gx = s.Q * sol.x[i] + s.q;
    Eigen::VectorXd gu = Eigen::VectorXd::Zero(nu);
    if (k < d.N) {
      gx += s.S.transpose() * sol.u[i] + s.A.transpose() * sol.pi[i];
      gu = s.R * sol.u[i] + s.S * sol.x[i] + s.r + s.B.transpose() * sol.pi[i];
      const Eigen::VectorXd dyn = s.A * sol.x[i] + s.B * sol.u[i] + s.b - sol.x[i + 1];
      for (Eigen::Index j = 0; j < dyn.size(); ++j) upd(res.eq, dyn[j]);
    }
    if (k > 0) gx -= sol.pi[i - 1];
    // Rows: [hard u, hard x, soft u, soft x].
    const int nbu = d.nbu[i], nbx = d.nbx[i], nsu = d.nsu[i];
    for (int j = 0; j < d.nbAt(k); ++j) {
      const bool isU = j < nbu || (j >= nbu + nbx && j < nbu + nbx + nsu);
      const bool soft = j >= nbu + nbx;
      const int js = j - nbu - nbx;  // soft index
      int comp;
      double lo, up;
      if (j < nbu) { comp = s.bu.idx[j]; lo = s.bu.lower[j]; up = s.bu.upper[j]; }
      else if (j < nbu + nbx) { comp = s.bx.idx[j - nbu]; lo = s.bx.lower[j - nbu]; up = s.bx.upper[j - nbu]; }
      else if (js < nsu) { comp = s.su.idx[js]; lo = s.su.lower[js]; up = s.su.upper[js]; }
      else { comp = s.sx.idx[js - nsu]; lo = s.sx.lower[js - nsu]; up = s.sx.upper[js - nsu]; }
      const double ll = sol.lam_lb[i][j], lu = sol.lam_ub[i][j];
      const double v = isU ? sol.u[i][comp] : sol.x[i][comp];
      (isU ? gu[comp] : gx[comp]) -= ll - lu;
      const double sL = soft ? sol.sl[i][js] : 0.0, sU = soft ? sol.su[i][js] : 0.0;
      if (std::isfinite(lo)) {
        upd(res.ineq, std::max(0.0, lo - v - sL));
        upd(res.comp, ll * (v + sL - lo));
      }
      if (std::isfinite(up)) {
        upd(res.ineq, std::max(0.0, v - up - sU));
        upd(res.comp, lu * (up + sU - v));
      }
      if (soft) {
        const SoftBox& sb = js < nsu ? s.su : s.sx;
        const int jj = js < nsu ? js : js - nsu;
        upd(res.stat, sb.Zl[jj] * sL + sb.zl[jj] - ll - sol.lam_ls[i][js]);
        upd(res.stat, sb.Zu[jj] * sU + sb.zu[jj] - lu - sol.lam_us[i][js]);
        upd(res.ineq, std::max(0.0, -sL));
        upd(res.ineq, std::max(0.0, -sU));
        upd(res.comp, sL * sol.lam_ls[i][js]);
        upd(res.comp, sU * sol.lam_us[i][js]);
      }
      upd(res.ineq, std::max(0.0, -ll));
      upd(res.ineq, std::max(0.0, -lu));
    }
    if (k > 0)
      for (Eigen::Index j = 0; j < gx.size(); ++j) upd(res.stat, gx[j]);
    for (Eigen::Index j = 0; j < gu.size(); ++j) upd(res.stat, gu[j]);
  }
  return res;
}

}  // namespace slung::qp
