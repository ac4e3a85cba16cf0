// Independent sub-problems: problems built from independent blocks (indices interleaved) are
// split into one IPM per block, and the merged answer equals the dense KKT reference and the
// coupled path; one coupling entry sends the solve to the coupled path, still correct.
#include "dense_reference.hpp"
#include "random_problem.hpp"
#include "separable_problem.hpp"
#include "slung/qp/ocp_qp_solver.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <limits>
#include <numeric>
#include <random>
#include <vector>

namespace slung::qp {
namespace {

using test::Block;
using test::Bounds;
using test::separableProblem;
using test::DenseReferenceResult;
using test::solveDenseReference;

void expectSameSolution(const OcpQp& qp, const OcpQpSolution& sol, const OcpQpSolution& ref,
                        double tol) {
  for (int k = 0; k < qp.dims.N; ++k) {
    EXPECT_LT((sol.u[k] - ref.u[k]).lpNorm<Eigen::Infinity>(), tol) << "u_" << k;
    EXPECT_LT((sol.pi[k] - ref.pi[k]).lpNorm<Eigen::Infinity>(), 10 * tol) << "pi_" << k;
  }
  for (int k = 0; k <= qp.dims.N; ++k) {
    EXPECT_LT((sol.x[k] - ref.x[k]).lpNorm<Eigen::Infinity>(), tol) << "x_" << k;
    if (sol.sl[k].size()) {
      EXPECT_LT((sol.sl[k] - ref.sl[k]).lpNorm<Eigen::Infinity>(), tol) << "sl_" << k;
      EXPECT_LT((sol.su[k] - ref.su[k]).lpNorm<Eigen::Infinity>(), tol) << "su_" << k;
    }
  }
}

struct Case {
  int N;
  std::vector<Block> blocks;
};
// Test names show the case, not its bytes (which include a pointer: they change every run).
void PrintTo(const Case& c, std::ostream* os) {
  *os << "N" << c.N;
  for (const Block& b : c.blocks) *os << "_" << b.nx << "x" << b.nu << "b" << static_cast<int>(b.bounds);
}

class Separable : public ::testing::TestWithParam<std::tuple<Case, unsigned>> {};

TEST_P(Separable, SplitSolveEqualsDenseKktAndCoupledPath) {
  const auto& [c, seed] = GetParam();
  const OcpQp qp = separableProblem(c.N, c.blocks, seed);
  ASSERT_TRUE(checkData(qp).ok()) << checkData(qp).message;
  OcpQpSolution ref;
  const DenseReferenceResult dr = solveDenseReference(qp, ref);
  ASSERT_TRUE(dr.converged);

  OcpQpSettings set;
  set.tol_comp = 1e-13;  // as in vs_dense_test.cpp: degenerate rows err like sqrt(lam·t)
  OcpQpSolver solver(qp.dims, set);
  OcpQpSolution sol(qp.dims);
  EXPECT_EQ(solver.prepare(qp), static_cast<int>(c.blocks.size()));
  const SolveInfo info = solver.solve(qp, sol);
  ASSERT_EQ(info.status, SolveStatus::Solved) << toString(info.status);
  EXPECT_EQ(info.components, static_cast<int>(c.blocks.size()));
  expectSameSolution(qp, sol, ref, 1e-6);
  EXPECT_NEAR(info.objective, dr.objective, 1e-6 * (1.0 + std::abs(dr.objective)));
  EXPECT_NEAR(objective(qp, sol), info.objective, 1e-9 * (1.0 + std::abs(dr.objective)));
  const KktResiduals r = kktResiduals(qp, sol);
  EXPECT_LT(r.stat, 10 * set.tol_stat);
  EXPECT_LT(r.eq, 10 * set.tol_eq);
  EXPECT_LT(r.ineq, 10 * set.tol_ineq);
  EXPECT_LT(r.comp, 1e-9);

  // The coupled path on the same data: same point, same block-diagonal K0.
  set.decompose = false;
  OcpQpSolver coupled(qp.dims, set);
  OcpQpSolution csol(qp.dims);
  const SolveInfo ci = coupled.solve(qp, csol);
  ASSERT_EQ(ci.status, SolveStatus::Solved);
  EXPECT_EQ(ci.components, 1);
  expectSameSolution(qp, sol, csol, 1e-6);
  // K0 is the gain of the last Newton step, so it depends on the final barrier weights of
  // active rows (which differ between the paths); without bounds it is the LQR gain of both.
  const bool unbounded = std::all_of(c.blocks.begin(), c.blocks.end(),
                                     [](const Block& b) { return b.bounds == Bounds::None; });
  if (unbounded) {
    EXPECT_LT((sol.K0 - csol.K0).lpNorm<Eigen::Infinity>(), 1e-6 * (1.0 + csol.K0.norm()));
  }
  // Block-diagonal in either case: zero wherever the coupled gain is zero (cross blocks).
  for (Eigen::Index i = 0; i < sol.K0.rows(); ++i)
    for (Eigen::Index j = 0; j < sol.K0.cols(); ++j)
      if (std::abs(csol.K0(i, j)) < 1e-12) {
        EXPECT_EQ(sol.K0(i, j), 0.0) << i << "," << j;
      }
  EXPECT_GT(sol.K0.cwiseAbs().maxCoeff(), 0.0);
}

INSTANTIATE_TEST_SUITE_P(
    Random, Separable,
    ::testing::Combine(
        ::testing::Values(
            // the slung chains (fixed-size kernels 5×1, 2×1)
            Case{10, {{5, 1, Bounds::Mixed}, {5, 1, Bounds::Hard}, {2, 1, Bounds::Soft}}},
            // dynamic-size blocks, no bounds / mixed
            Case{8, {{3, 2, Bounds::None}, {4, 1, Bounds::None}}},
            Case{12, {{3, 2, Bounds::Mixed}, {2, 1, Bounds::Hard}, {4, 2, Bounds::Soft}}}),
        ::testing::Values(1u, 2u)));

TEST(Separable, OneCouplingEntryTakesTheCoupledPath) {
  OcpQp qp = separableProblem(10, {{5, 1, Bounds::Mixed}, {2, 1, Bounds::Hard}}, 7);
  // Find two states of different blocks (the pair with A(i, j) = 0 and Q(i, j) = 0 everywhere).
  int i = -1, j = -1;
  for (int a = 0; a < qp.dims.nx && i < 0; ++a)
    for (int b = 0; b < qp.dims.nx && i < 0; ++b) {
      bool zero = true;
      for (int k = 0; k < qp.dims.N; ++k) zero = zero && qp.stage[k].A(a, b) == 0.0;
      if (zero) {
        i = a;
        j = b;
      }
    }
  ASSERT_GE(i, 0);
  OcpQpSolver solver(qp.dims);
  OcpQpSolution sol(qp.dims), ref;
  ASSERT_EQ(solver.prepare(qp), 2);
  ASSERT_EQ(solver.solve(qp, sol).components, 2);

  // A coupling entry appears after prepare(): this solve runs coupled (and still allocates
  // nothing), and its answer is the dense reference's.
  qp.stage[4].A(i, j) = 0.05;
  ASSERT_TRUE(checkData(qp).ok());
  ASSERT_TRUE(solveDenseReference(qp, ref).converged);
  OcpQpSettings set;
  set.tol_comp = 1e-13;
  ASSERT_TRUE(solver.setSettings(set).empty());
  const SolveInfo info = solver.solve(qp, sol);
  ASSERT_EQ(info.status, SolveStatus::Solved);
  EXPECT_EQ(info.components, 1);
  expectSameSolution(qp, sol, ref, 1e-6);

  // A fresh solver sees the coupling at once.
  OcpQpSolver fresh(qp.dims, set);
  EXPECT_EQ(fresh.prepare(qp), 1);
  OcpQpSolution fsol(qp.dims);
  EXPECT_EQ(fresh.solve(qp, fsol).components, 1);
  expectSameSolution(qp, fsol, ref, 1e-6);
}

TEST(Separable, BadDataInOneBlockLeavesTheSolutionUntouched) {
  OcpQp qp = separableProblem(6, {{3, 1, Bounds::Hard}, {2, 1, Bounds::Hard}}, 3);
  OcpQpSolver solver(qp.dims);
  OcpQpSolution sol(qp.dims);
  ASSERT_EQ(solver.solve(qp, sol).status, SolveStatus::Solved);
  const OcpQpSolution before = sol;
  // NaN in an entry inside a block (not a coupling position): the split solve reports it.
  int i = qp.stage[2].bu.idx[0];
  OcpQp bad = qp;
  bad.stage[2].R(i, i) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(solver.solve(bad, sol).status, SolveStatus::NanInData);
  // An empty box in the second block: infeasible, found before any block iterates.
  bad = qp;
  i = static_cast<int>(bad.stage[3].bu.idx.size()) - 1;
  bad.stage[3].bu.lower[i] = 1.0;
  bad.stage[3].bu.upper[i] = 0.5;
  const SolveInfo inf = solver.solve(bad, sol);
  EXPECT_EQ(inf.status, SolveStatus::Infeasible);
  EXPECT_EQ(inf.components, 2);
  for (int k = 0; k < qp.dims.N; ++k) EXPECT_EQ(sol.u[k], before.u[k]) << k;
  for (int k = 0; k <= qp.dims.N; ++k) EXPECT_EQ(sol.x[k], before.x[k]) << k;
}

TEST(Separable, TimeLimitAndIterationLimitAreReportedMerged) {
  const OcpQp qp = separableProblem(20, {{5, 1, Bounds::Mixed}, {2, 1, Bounds::Mixed}}, 5);
  OcpQpSettings set;
  set.max_iterations = 2;
  OcpQpSolver solver(qp.dims, set);
  OcpQpSolution sol(qp.dims);
  SolveInfo info = solver.solve(qp, sol);
  EXPECT_EQ(info.status, SolveStatus::MaxIterations);
  EXPECT_EQ(info.iterations, 2);
  EXPECT_EQ(info.components, 2);
  set.max_iterations = 50;
  set.time_limit = 0.5;
  set.clock = [] () noexcept { static double now = 0.0; return now += 1.0; };  // 1 s per reading
  ASSERT_TRUE(solver.setSettings(set).empty());
  info = solver.solve(qp, sol);
  EXPECT_EQ(info.status, SolveStatus::TimeLimit);
  EXPECT_EQ(info.components, 2);
  EXPECT_TRUE(sol.u[0].allFinite());
}

}  // namespace
}  // namespace slung::qp
