// Dense reference solver (see dense_reference.hpp): full KKT matrix, plain path following.
#include "dense_reference.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace slung::qp::test {

namespace {

// One inequality row a·y ≥ d over the stacked variable y, with its origin (for the output).
struct Row {
  std::vector<std::pair<int, double>> a;
  double d = 0.0;
  int stage = 0, j = 0;  // stage and row index within the stage's bound rows / soft rows
  enum Kind { lower, upper, slack_l, slack_u } kind = lower;
};

struct Layout {
  int N, nx, nu, ns;
  std::vector<int> soff;  // soft offset per stage
  int u(int k) const { return k * nu; }
  int x(int k) const { return N * nu + (k - 1) * nx; }  // k ≥ 1
  int sl(int i) const { return N * (nu + nx) + i; }
  int su(int i) const { return N * (nu + nx) + ns + i; }
  int n() const { return N * (nu + nx) + 2 * ns; }
};

// The QP in the stacked variable y: min ½ yᵀHy + gᵀy + c0 s.t. E y = e, G y ≥ h.
struct DenseQp {
  Layout L;
  Eigen::MatrixXd H, E, G;
  Eigen::VectorXd g, e, h;
  double c0 = 0.0;
  std::vector<Row> rows;  // the rows of G, h with their origin
};

// A primal-dual point of DenseQp.
struct DensePoint {
  Eigen::VectorXd y, pi, t, lam;
};

Layout layoutOf(const OcpQpDims& d) {
  Layout L{d.N, d.nx, d.nu, 0, {}};
  L.soff.assign(static_cast<std::size_t>(d.N + 2), 0);
  for (int k = 0; k <= d.N; ++k) L.soff[k + 1] = L.soff[k] + d.nsAt(k);
  L.ns = L.soff[d.N + 1];
  return L;
}

// Cost ½ yᵀHy + gᵀy + c0 (the x_0 terms become linear and constant).
void addCost(const OcpQp& qp, DenseQp& P) {
  const auto& d = qp.dims;
  const Layout& L = P.L;
  P.c0 = qp.constant;
  for (int k = 0; k <= d.N; ++k) {
    const auto& s = qp.stage[k];
    if (k == 0) {
      P.c0 += 0.5 * qp.x0.dot(s.Q * qp.x0) + s.q.dot(qp.x0);
      P.H.block(L.u(0), L.u(0), d.nu, d.nu) += s.R;
      P.g.segment(L.u(0), d.nu) += s.r + s.S * qp.x0;
    } else {
      P.H.block(L.x(k), L.x(k), d.nx, d.nx) += s.Q;
      P.g.segment(L.x(k), d.nx) += s.q;
      if (k < d.N) {
        P.H.block(L.u(k), L.u(k), d.nu, d.nu) += s.R;
        P.H.block(L.u(k), L.x(k), d.nu, d.nx) += s.S;
        P.H.block(L.x(k), L.u(k), d.nx, d.nu) += s.S.transpose();
        P.g.segment(L.u(k), d.nu) += s.r;
      }
    }
  }
}

// Dynamics E y = e:  A x_k + B u_k − x_{k+1} = −b_k (x_0 moved to the right-hand side).
void addDynamics(const OcpQp& qp, DenseQp& P) {
  const auto& d = qp.dims;
  const Layout& L = P.L;
  for (int k = 0; k < d.N; ++k) {
    const auto& s = qp.stage[k];
    const int r = k * d.nx;
    P.E.block(r, L.u(k), d.nx, d.nu) = s.B;
    P.E.block(r, L.x(k + 1), d.nx, d.nx) = -Eigen::MatrixXd::Identity(d.nx, d.nx);
    P.e.segment(r, d.nx) = -s.b;
    if (k == 0) P.e.segment(r, d.nx) -= s.A * qp.x0;
    else P.E.block(r, L.x(k), d.nx, d.nx) = s.A;
  }
}

// Inequality rows G y ≥ h: each finite bound, and s ≥ 0 for each soft slack (whose cost goes
// into H, g).
void addBoundRows(const OcpQp& qp, DenseQp& P) {
  const auto& d = qp.dims;
  const Layout& L = P.L;
  auto& rows = P.rows;
  for (int k = 0; k <= d.N; ++k) {
    const auto& s = qp.stage[k];
    const int nbu = d.nbu[k], nbx = d.nbx[k], nsu = d.nsu[k];
    for (int j = 0; j < d.nbAt(k); ++j) {
      int var;
      double lo, up;
      int si = -1;
      if (j < nbu) { var = L.u(k) + s.bu.idx[j]; lo = s.bu.lower[j]; up = s.bu.upper[j]; }
      else if (j < nbu + nbx) { var = L.x(k) + s.bx.idx[j - nbu]; lo = s.bx.lower[j - nbu]; up = s.bx.upper[j - nbu]; }
      else {
        const int js = j - nbu - nbx;
        si = L.soff[k] + js;
        const SoftBox& sb = js < nsu ? s.su : s.sx;
        const int jj = js < nsu ? js : js - nsu;
        var = (js < nsu ? L.u(k) : L.x(k)) + sb.idx[jj];
        lo = sb.lower[jj];
        up = sb.upper[jj];
        P.H(L.sl(si), L.sl(si)) += sb.Zl[jj];
        P.H(L.su(si), L.su(si)) += sb.Zu[jj];
        P.g[L.sl(si)] += sb.zl[jj];
        P.g[L.su(si)] += sb.zu[jj];
        rows.push_back({{{L.sl(si), 1.0}}, 0.0, k, js, Row::slack_l});
        rows.push_back({{{L.su(si), 1.0}}, 0.0, k, js, Row::slack_u});
      }
      if (std::isfinite(lo)) {
        Row r{{{var, 1.0}}, lo, k, j, Row::lower};
        if (si >= 0) r.a.push_back({L.sl(si), 1.0});
        rows.push_back(r);
      }
      if (std::isfinite(up)) {
        Row r{{{var, -1.0}}, -up, k, j, Row::upper};
        if (si >= 0) r.a.push_back({L.su(si), 1.0});
        rows.push_back(r);
      }
    }
  }
  const int p = static_cast<int>(rows.size());
  P.G = Eigen::MatrixXd::Zero(p, L.n());
  P.h.resize(p);
  for (int i = 0; i < p; ++i) {
    for (const auto& [v, a] : rows[i].a) P.G(i, v) += a;
    P.h[i] = rows[i].d;
  }
}

DenseQp denseProblem(const OcpQp& qp) {
  DenseQp P;
  P.L = layoutOf(qp.dims);
  const int n = P.L.n(), m = qp.dims.N * qp.dims.nx;
  P.H = Eigen::MatrixXd::Zero(n, n);
  P.g = Eigen::VectorXd::Zero(n);
  P.E = Eigen::MatrixXd::Zero(m, n);
  P.e = Eigen::VectorXd::Zero(m);
  addCost(qp, P);
  addDynamics(qp, P);
  addBoundRows(qp, P);
  return P;
}

// Path following: Newton on the perturbed KKT conditions, σ = 0.1, fraction to boundary 0.99.
DenseReferenceResult pathFollowing(const DenseQp& P, double tol, int max_iterations,
                                   DensePoint& z) {
  const Eigen::MatrixXd &H = P.H, &E = P.E, &G = P.G;
  const Eigen::VectorXd &g = P.g, &e = P.e, &h = P.h;
  const int n = P.L.n(), m = static_cast<int>(E.rows()), p = static_cast<int>(G.rows());
  Eigen::VectorXd &y = z.y, &pi = z.pi, &t = z.t, &lam = z.lam;
  y = Eigen::VectorXd::Zero(n);
  pi = Eigen::VectorXd::Zero(m);
  t = (G * y - h).cwiseMax(1.0);
  lam = Eigen::VectorXd::Ones(p);
  DenseReferenceResult res;
  Eigen::MatrixXd K(n + m, n + m);
  Eigen::VectorXd rhs(n + m);
  for (int it = 0; it < max_iterations; ++it) {
    const Eigen::VectorXd rd = H * y + g + E.transpose() * pi - G.transpose() * lam;
    const Eigen::VectorXd re = E * y - e;
    const Eigen::VectorXd rp = G * y - h - t;
    const double mu = p > 0 ? lam.dot(t) / p : 0.0;
    const double err = std::max({rd.lpNorm<Eigen::Infinity>(), re.lpNorm<Eigen::Infinity>(),
                                 p > 0 ? rp.lpNorm<Eigen::Infinity>() : 0.0});
    const double comp = p > 0 ? lam.cwiseProduct(t).maxCoeff() : 0.0;
    res.iterations = it;
    // Residuals to tol; complementarity much further, so that weakly active (degenerate) rows,
    // whose error scales like sqrt(lam·t), are resolved well below the tests' 1e-6.
    if (err <= tol && comp <= 1e-4 * tol) {
      res.converged = true;
      break;
    }
    const Eigen::VectorXd rc = lam.cwiseProduct(t).array() - 0.1 * mu;
    const Eigen::VectorXd W = lam.cwiseQuotient(t);
    K.setZero();
    K.topLeftCorner(n, n) = H + G.transpose() * W.asDiagonal() * G;
    K.topRightCorner(n, m) = E.transpose();
    K.bottomLeftCorner(m, n) = E;
    rhs << -(rd + G.transpose() * (rc + lam.cwiseProduct(rp)).cwiseQuotient(t)), -re;
    const Eigen::VectorXd dz = K.partialPivLu().solve(rhs);
    const Eigen::VectorXd dy = dz.head(n), dpi = dz.tail(m);
    const Eigen::VectorXd dt = G * dy + rp;
    const Eigen::VectorXd dlam = -(rc + lam.cwiseProduct(dt)).cwiseQuotient(t);
    double a = 1.0;
    for (int i = 0; i < p; ++i) {
      if (dt[i] < 0) a = std::min(a, -0.99 * t[i] / dt[i]);
      if (dlam[i] < 0) a = std::min(a, -0.99 * lam[i] / dlam[i]);
    }
    y += a * dy;
    pi += a * dpi;
    t += a * dt;
    lam += a * dlam;
  }
  res.objective = 0.5 * y.dot(H * y) + g.dot(y) + P.c0;
  return res;
}

// The stacked point back into the OCP-QP's solution.
void writeSolution(const OcpQp& qp, const DenseQp& P, const DensePoint& z, OcpQpSolution& sol) {
  const auto& d = qp.dims;
  const Layout& L = P.L;
  sol = OcpQpSolution(d);
  sol.x[0] = qp.x0;
  for (int k = 0; k < d.N; ++k) {
    sol.u[k] = z.y.segment(L.u(k), d.nu);
    sol.x[k + 1] = z.y.segment(L.x(k + 1), d.nx);
    sol.pi[k] = z.pi.segment(k * d.nx, d.nx);
  }
  for (int k = 0; k <= d.N; ++k) {
    for (int j = 0; j < d.nsAt(k); ++j) {
      sol.sl[k][j] = z.y[L.sl(L.soff[k] + j)];
      sol.su[k][j] = z.y[L.su(L.soff[k] + j)];
    }
    sol.t_lb[k].setConstant(std::numeric_limits<double>::infinity());
    sol.t_ub[k].setConstant(std::numeric_limits<double>::infinity());
  }
  for (std::size_t i = 0; i < P.rows.size(); ++i) {
    const Row& r = P.rows[i];
    const double lam = z.lam[static_cast<Eigen::Index>(i)], t = z.t[static_cast<Eigen::Index>(i)];
    switch (r.kind) {
      case Row::lower: sol.lam_lb[r.stage][r.j] = lam; sol.t_lb[r.stage][r.j] = t; break;
      case Row::upper: sol.lam_ub[r.stage][r.j] = lam; sol.t_ub[r.stage][r.j] = t; break;
      case Row::slack_l: sol.lam_ls[r.stage][r.j] = lam; sol.t_ls[r.stage][r.j] = t; break;
      case Row::slack_u: sol.lam_us[r.stage][r.j] = lam; sol.t_us[r.stage][r.j] = t; break;
    }
  }
}

}  // namespace

DenseReferenceResult solveDenseReference(const OcpQp& qp, OcpQpSolution& sol, double tol,
                                         int max_iterations) {
  const DenseQp P = denseProblem(qp);
  DensePoint z;
  const DenseReferenceResult res = pathFollowing(P, tol, max_iterations, z);
  writeSolution(qp, P, z, sol);
  sol.objective = res.objective;
  return res;
}

Eigen::VectorXd condensedUnconstrainedInputs(const OcpQp& qp) {
  const auto& d = qp.dims;
  const int nU = d.N * d.nu, nX = d.N * d.nx;
  // X = [x_1..x_N] = Γ U + φ  (4.12, with the affine terms b_k).
  Eigen::MatrixXd Gam = Eigen::MatrixXd::Zero(nX, nU);
  Eigen::VectorXd phi(nX);
  Eigen::VectorXd xk = qp.x0;
  for (int k = 0; k < d.N; ++k) {
    const auto& s = qp.stage[k];
    if (k > 0) Gam.block(k * d.nx, 0, d.nx, nU) = s.A * Gam.block((k - 1) * d.nx, 0, d.nx, nU);
    Gam.block(k * d.nx, k * d.nu, d.nx, d.nu) = s.B;
    xk = s.A * xk + s.b;
    phi.segment(k * d.nx, d.nx) = xk;
  }
  // Cost in w = [U; X]: ½ wᵀ M w + mᵀ w (stage-0 cross term S_0 x0 is linear in u_0).
  Eigen::MatrixXd M = Eigen::MatrixXd::Zero(nU + nX, nU + nX);
  Eigen::VectorXd mv = Eigen::VectorXd::Zero(nU + nX);
  for (int k = 0; k <= d.N; ++k) {
    const auto& s = qp.stage[k];
    if (k < d.N) {
      M.block(k * d.nu, k * d.nu, d.nu, d.nu) = s.R;
      mv.segment(k * d.nu, d.nu) = s.r;
    }
    if (k == 0) {
      mv.segment(0, d.nu) += s.S * qp.x0;
      continue;
    }
    const int xi = nU + (k - 1) * d.nx;
    M.block(xi, xi, d.nx, d.nx) = s.Q;
    mv.segment(xi, d.nx) = s.q;
    if (k < d.N) {
      M.block(k * d.nu, xi, d.nu, d.nx) = s.S;
      M.block(xi, k * d.nu, d.nx, d.nu) = s.S.transpose();
    }
  }
  Eigen::MatrixXd T(nU + nX, nU);
  T << Eigen::MatrixXd::Identity(nU, nU), Gam;
  Eigen::VectorXd tphi(nU + nX);
  tphi << Eigen::VectorXd::Zero(nU), phi;
  const Eigen::MatrixXd Hc = T.transpose() * M * T;                // H of (4.13)
  const Eigen::VectorXd hc = T.transpose() * (M * tphi + mv);      // F x[t] (+ affine terms)
  return -Hc.ldlt().solve(hc);                                     // ū = −H⁻¹ F x[t]
}

}  // namespace slung::qp::test
