// Without bounds the OCP-QP is an LQ problem: the solver must equal the condensed closed form of
// thesis 4.4.4 (u = −H⁻¹F x0) and the finite-horizon LQR Riccati feedback, and report K0.
#include "dense_reference.hpp"
#include "random_problem.hpp"
#include "slung/qp/ocp_qp_solver.hpp"

#include <Eigen/Cholesky>
#include <gtest/gtest.h>

namespace slung::qp {
namespace {

using test::condensedUnconstrainedInputs;

// Textbook finite-horizon LQR (no S, q, r, b): P_N = Q_N, K_k = (R + BᵀPB)⁻¹BᵀPA.
Eigen::MatrixXd lqrFirstGain(const OcpQp& qp) {
  Eigen::MatrixXd P = qp.stage[qp.dims.N].Q;
  Eigen::MatrixXd K;
  for (int k = qp.dims.N - 1; k >= 0; --k) {
    const auto& s = qp.stage[k];
    K = (s.R + s.B.transpose() * P * s.B).ldlt().solve(s.B.transpose() * P * s.A);
    P = s.Q + s.A.transpose() * P * (s.A - s.B * K);
    P = 0.5 * (P + P.transpose()).eval();
  }
  return K;
}

TEST(Unconstrained, EqualsCondensedClosedForm) {
  const OcpQp qp = test::randomProblem(15, 6, 2, test::Bounds::None, 7);
  OcpQpSolver solver(qp.dims);
  OcpQpSolution sol(qp.dims);
  ASSERT_EQ(solver.solve(qp, sol).status, SolveStatus::Solved);
  const Eigen::VectorXd U = condensedUnconstrainedInputs(qp);
  for (int k = 0; k < qp.dims.N; ++k)
    EXPECT_LT((sol.u[k] - U.segment(k * 2, 2)).lpNorm<Eigen::Infinity>(), 1e-7) << k;
}

TEST(Unconstrained, EqualsLqrStateFeedback) {
  // Pure regulation problem: u_0 = −K_LQR x0 and the solver's K0 = −K_LQR.
  OcpQp qp = test::randomProblem(30, 5, 2, test::Bounds::None, 11);
  for (int k = 0; k <= qp.dims.N; ++k) {
    auto& s = qp.stage[k];
    s.q.setZero();
    s.r.setZero();
    s.S.setZero();
    s.b.setZero();
    if (k > 0 && k < qp.dims.N) {  // time-invariant
      s.A = qp.stage[0].A;
      s.B = qp.stage[0].B;
      s.Q = qp.stage[0].Q;
      s.R = qp.stage[0].R;
    }
  }
  const Eigen::MatrixXd K = lqrFirstGain(qp);
  OcpQpSolver solver(qp.dims);
  OcpQpSolution sol(qp.dims);
  ASSERT_EQ(solver.solve(qp, sol).status, SolveStatus::Solved);
  EXPECT_LT((sol.u[0] + K * qp.x0).lpNorm<Eigen::Infinity>(), 1e-7);
  EXPECT_LT((sol.K0 + K).lpNorm<Eigen::Infinity>(), 1e-7);
  // The condensed closed form gives the same first input.
  const Eigen::VectorXd U = condensedUnconstrainedInputs(qp);
  EXPECT_LT((U.head(2) + K * qp.x0).lpNorm<Eigen::Infinity>(), 1e-7);
}

}  // namespace
}  // namespace slung::qp
