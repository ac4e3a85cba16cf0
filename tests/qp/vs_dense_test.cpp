// The Riccati IPM against the dense KKT reference on random problems: same primal solution and
// objective to 1e-6, KKT residuals of the returned point below tolerance.
#include "dense_reference.hpp"
#include "random_problem.hpp"
#include "slung/qp/ocp_qp_solver.hpp"

#include <gtest/gtest.h>

#include <tuple>

namespace slung::qp {
namespace {

using test::Bounds;
using test::DenseReferenceResult;
using test::solveDenseReference;

struct Case {
  int N, nx, nu;
  Bounds bounds;
};
// Test names show the case, not its bytes.
void PrintTo(const Case& c, std::ostream* os) {
  *os << "N" << c.N << "_nx" << c.nx << "_nu" << c.nu << "_bounds" << static_cast<int>(c.bounds);
}

class VsDense : public ::testing::TestWithParam<std::tuple<Case, unsigned>> {};

TEST_P(VsDense, SameSolutionAsDenseKkt) {
  const auto [c, seed] = GetParam();
  const OcpQp qp = test::randomProblem(c.N, c.nx, c.nu, c.bounds, seed);
  ASSERT_TRUE(checkData(qp).ok()) << checkData(qp).message;

  OcpQpSolution ref;
  const DenseReferenceResult dr = solveDenseReference(qp, ref);
  ASSERT_TRUE(dr.converged);

  // Tight complementarity: in degenerate rows the solution error scales like sqrt(lam·t).
  OcpQpSettings set;
  set.tol_comp = 1e-13;  // mean lam·t
  OcpQpSolver solver(qp.dims, set);
  OcpQpSolution sol(qp.dims);
  const SolveInfo info = solver.solve(qp, sol);
  ASSERT_EQ(info.status, SolveStatus::Solved) << toString(info.status);

  for (int k = 0; k < c.N; ++k)
    EXPECT_LT((sol.u[k] - ref.u[k]).lpNorm<Eigen::Infinity>(), 1e-6) << "u_" << k;
  for (int k = 0; k <= c.N; ++k) {
    EXPECT_LT((sol.x[k] - ref.x[k]).lpNorm<Eigen::Infinity>(), 1e-6) << "x_" << k;
    if (sol.sl[k].size()) {
      EXPECT_LT((sol.sl[k] - ref.sl[k]).lpNorm<Eigen::Infinity>(), 1e-6) << "sl_" << k;
      EXPECT_LT((sol.su[k] - ref.su[k]).lpNorm<Eigen::Infinity>(), 1e-6) << "su_" << k;
    }
  }
  for (int k = 0; k < c.N; ++k)
    EXPECT_LT((sol.pi[k] - ref.pi[k]).lpNorm<Eigen::Infinity>(), 1e-5) << "pi_" << k;
  EXPECT_NEAR(info.objective, dr.objective, 1e-6 * (1.0 + std::abs(dr.objective)));
  EXPECT_NEAR(objective(qp, sol), info.objective, 1e-9 * (1.0 + std::abs(dr.objective)));

  // Independent residuals of the returned point (not the solver's own bookkeeping).
  const KktResiduals r = kktResiduals(qp, sol);
  const auto& s = solver.settings();
  EXPECT_LT(r.stat, 10 * s.tol_stat);
  EXPECT_LT(r.eq, 10 * s.tol_eq);
  EXPECT_LT(r.ineq, 10 * s.tol_ineq);
  EXPECT_LT(r.comp, 1e-9);  // max lam·t

  // The bounds are really active in the bounded cases (else the test proves little).
  if (c.bounds != Bounds::None) {
    int active = 0;
    for (int k = 0; k <= c.N; ++k)
      active += static_cast<int>((sol.lam_lb[k].array() > 1e-6).count() +
                                 (sol.lam_ub[k].array() > 1e-6).count());
    EXPECT_GT(active, 0);
  }
  if (c.bounds == Bounds::Soft || c.bounds == Bounds::Mixed) {
    double slack = 0.0;
    for (int k = 0; k <= c.N; ++k)
      if (sol.sl[k].size()) slack = std::max({slack, sol.sl[k].maxCoeff(), sol.su[k].maxCoeff()});
    EXPECT_GT(slack, 1e-3) << "no soft bound violated";
  }
}

INSTANTIATE_TEST_SUITE_P(
    Random, VsDense,
    ::testing::Combine(::testing::Values(Case{1, 2, 1, Bounds::None}, Case{5, 3, 2, Bounds::None},
                                         Case{8, 4, 2, Bounds::Hard}, Case{12, 5, 3, Bounds::Hard},
                                         Case{6, 4, 1, Bounds::Soft}, Case{10, 6, 3, Bounds::Soft},
                                         Case{10, 5, 2, Bounds::Mixed}, Case{8, 12, 3, Bounds::Mixed},
                                         Case{10, 12, 3, Bounds::Hard}),
                       ::testing::Values(1u, 2u, 3u)));

}  // namespace
}  // namespace slung::qp
