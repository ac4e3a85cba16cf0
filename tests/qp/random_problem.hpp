#pragma once
// Random well-posed OCP-QPs for the solver tests (seeded, reproducible).
#include "slung/qp/ocp_qp.hpp"

#include <random>

namespace slung::qp::test {

enum class Bounds { None, Hard, Soft, Mixed };

/// A random problem: stable-ish dynamics, stage Hessians [Q Sᵀ; S R] ≻ 0 built as MᵀM + εI,
/// large linear terms that pull the optimum outside the boxes (so bounds are active), boxes
/// that contain the u = 0 rollout (so hard bounds are feasible).
inline OcpQp randomProblem(int N, int nx, int nu, Bounds bounds, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> n01(0.0, 1.0);
  auto randn = [&](int r, int c) {
    Eigen::MatrixXd m(r, c);
    for (int i = 0; i < r; ++i)
      for (int j = 0; j < c; ++j) m(i, j) = n01(rng);
    return m;
  };
  const bool hard = bounds == Bounds::Hard || bounds == Bounds::Mixed;
  const bool soft = bounds == Bounds::Soft || bounds == Bounds::Mixed;
  const int nbu = hard ? nu : 0, nbx = hard ? (nx + 1) / 2 : 0;
  const int nsx = soft ? nx / 2 : 0, nsu = (soft && nu > 1) ? 1 : 0;
  OcpQp qp(OcpQpDims::uniform(N, nx, nu, nbu, nbx, nsu, nsx));
  qp.x0 = randn(nx, 1);
  Eigen::VectorXd x = qp.x0;
  for (int k = 0; k <= N; ++k) {
    OcpQpStage& s = qp.stage[k];
    const int nuk = k < N ? nu : 0;
    const Eigen::MatrixXd M = randn(nx + nuk, nx + nuk);
    const Eigen::MatrixXd H = M.transpose() * M / (nx + nuk) +
                              0.1 * Eigen::MatrixXd::Identity(nx + nuk, nx + nuk);
    s.Q = H.topLeftCorner(nx, nx);
    s.q = 3.0 * randn(nx, 1);
    if (k < N) {
      s.R = H.bottomRightCorner(nu, nu);
      s.S = H.bottomLeftCorner(nu, nx);
      s.r = 3.0 * randn(nu, 1);
      s.A = Eigen::MatrixXd::Identity(nx, nx) + 0.2 * randn(nx, nx) / std::sqrt(nx);
      s.B = randn(nx, nu);
      s.b = 0.1 * randn(nx, 1);
    }
    for (int j = 0; j < nbu && k < N; ++j) {
      s.bu.idx[j] = j;
      s.bu.lower[j] = -0.3;
      s.bu.upper[j] = 0.3;
    }
    // State boxes around the u = 0 rollout (feasible), tight enough to be active.
    for (int j = 0; j < nbx && k > 0; ++j) {
      s.bx.idx[j] = 2 * j;
      s.bx.lower[j] = x[2 * j] - 0.5;
      s.bx.upper[j] = x[2 * j] + 0.5;
    }
    for (int j = 0; j < nsx && k > 0; ++j) {
      s.sx.idx[j] = 2 * j + 1;
      s.sx.lower[j] = x[2 * j + 1] - 0.2;
      s.sx.upper[j] = x[2 * j + 1] + 0.2;
      s.sx.Zl[j] = s.sx.Zu[j] = 2.0;
      s.sx.zl[j] = s.sx.zu[j] = 0.5;
    }
    for (int j = 0; j < nsu && k < N; ++j) {
      s.su.idx[j] = nu - 1;
      s.su.lower[j] = -0.1;
      s.su.upper[j] = 0.1;
      s.su.Zl[j] = s.su.Zu[j] = 1.0;
      s.su.zl[j] = s.su.zu[j] = 0.2;
      if (hard) {  // keep the hard box of the same component wider than the soft one
        s.bu.lower[nu - 1] = -1.0;
        s.bu.upper[nu - 1] = 1.0;
      }
    }
    if (k < N) x = s.A * x + s.b;
  }
  return qp;
}

}  // namespace slung::qp::test
