// Dense reference solver (see dense_reference.hpp): full KKT matrix, plain path following.
#include "slung/qp/dense_reference.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <vector>

namespace slung::qp {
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

}  // namespace

DenseReferenceResult solveDenseReference(const OcpQp& qp, OcpQpSolution& sol, double tol,
                                         int max_iterations) {
  const auto& d = qp.dims;
  Layout L{d.N, d.nx, d.nu, 0, {}};
  L.soff.assign(static_cast<std::size_t>(d.N + 2), 0);
  for (int k = 0; k <= d.N; ++k) L.soff[k + 1] = L.soff[k] + d.nsAt(k);
  L.ns = L.soff[d.N + 1];
  const int n = L.n(), m = d.N * d.nx;

  // Cost ½ yᵀHy + gᵀy (x_0 terms become linear/constant).
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(n, n);
  Eigen::VectorXd g = Eigen::VectorXd::Zero(n);
  double c0 = qp.constant;
  for (int k = 0; k <= d.N; ++k) {
    const auto& s = qp.stage[k];
    if (k == 0) {
      c0 += 0.5 * qp.x0.dot(s.Q * qp.x0) + s.q.dot(qp.x0);
      H.block(L.u(0), L.u(0), d.nu, d.nu) += s.R;
      g.segment(L.u(0), d.nu) += s.r + s.S * qp.x0;
    } else {
      H.block(L.x(k), L.x(k), d.nx, d.nx) += s.Q;
      g.segment(L.x(k), d.nx) += s.q;
      if (k < d.N) {
        H.block(L.u(k), L.u(k), d.nu, d.nu) += s.R;
        H.block(L.u(k), L.x(k), d.nu, d.nx) += s.S;
        H.block(L.x(k), L.u(k), d.nx, d.nu) += s.S.transpose();
        g.segment(L.u(k), d.nu) += s.r;
      }
    }
  }
  // Dynamics E y = e:  A x_k + B u_k − x_{k+1} = −b_k (x_0 moved to the right-hand side).
  Eigen::MatrixXd E = Eigen::MatrixXd::Zero(m, n);
  Eigen::VectorXd e = Eigen::VectorXd::Zero(m);
  for (int k = 0; k < d.N; ++k) {
    const auto& s = qp.stage[k];
    const int r = k * d.nx;
    E.block(r, L.u(k), d.nx, d.nu) = s.B;
    E.block(r, L.x(k + 1), d.nx, d.nx) = -Eigen::MatrixXd::Identity(d.nx, d.nx);
    e.segment(r, d.nx) = -s.b;
    if (k == 0) e.segment(r, d.nx) -= s.A * qp.x0;
    else E.block(r, L.x(k), d.nx, d.nx) = s.A;
  }
  // Inequality rows.
  std::vector<Row> rows;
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
        H(L.sl(si), L.sl(si)) += sb.Zl[jj];
        H(L.su(si), L.su(si)) += sb.Zu[jj];
        g[L.sl(si)] += sb.zl[jj];
        g[L.su(si)] += sb.zu[jj];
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
  Eigen::MatrixXd G = Eigen::MatrixXd::Zero(p, n);
  Eigen::VectorXd h(p);
  for (int i = 0; i < p; ++i) {
    for (const auto& [v, a] : rows[i].a) G(i, v) += a;
    h[i] = rows[i].d;
  }

  // Path following: Newton on the perturbed KKT conditions, σ = 0.1, fraction to boundary 0.99.
  Eigen::VectorXd y = Eigen::VectorXd::Zero(n), pi = Eigen::VectorXd::Zero(m);
  Eigen::VectorXd t = (G * y - h).cwiseMax(1.0), lam = Eigen::VectorXd::Ones(p);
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
    const Eigen::VectorXd z = K.partialPivLu().solve(rhs);
    const Eigen::VectorXd dy = z.head(n), dpi = z.tail(m);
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

  sol = OcpQpSolution(d);
  sol.x[0] = qp.x0;
  for (int k = 0; k < d.N; ++k) {
    sol.u[k] = y.segment(L.u(k), d.nu);
    sol.x[k + 1] = y.segment(L.x(k + 1), d.nx);
    sol.pi[k] = pi.segment(k * d.nx, d.nx);
  }
  for (int k = 0; k <= d.N; ++k) {
    for (int j = 0; j < d.nsAt(k); ++j) {
      sol.sl[k][j] = y[L.sl(L.soff[k] + j)];
      sol.su[k][j] = y[L.su(L.soff[k] + j)];
    }
    sol.t_lb[k].setConstant(std::numeric_limits<double>::infinity());
    sol.t_ub[k].setConstant(std::numeric_limits<double>::infinity());
  }
  for (int i = 0; i < p; ++i) {
    const Row& r = rows[i];
    switch (r.kind) {
      case Row::lower: sol.lam_lb[r.stage][r.j] = lam[i]; sol.t_lb[r.stage][r.j] = t[i]; break;
      case Row::upper: sol.lam_ub[r.stage][r.j] = lam[i]; sol.t_ub[r.stage][r.j] = t[i]; break;
      case Row::slack_l: sol.lam_ls[r.stage][r.j] = lam[i]; sol.t_ls[r.stage][r.j] = t[i]; break;
      case Row::slack_u: sol.lam_us[r.stage][r.j] = lam[i]; sol.t_us[r.stage][r.j] = t[i]; break;
    }
  }
  res.objective = 0.5 * y.dot(H * y) + g.dot(y) + c0;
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

}  // namespace slung::qp
