// Warm start / receding horizon, and solve() allocating nothing (counting allocator).
#include "alloc_counter.hpp"
#include "random_problem.hpp"
#include "slung/io/qp_problem_json.hpp"
#include "slung/qp/ocp_qp_solver.hpp"

#include <gtest/gtest.h>

namespace slung::qp {
namespace {

const std::string kProblem = std::string(SLUNG_SOURCE_DIR) + "/data/qp/uav_payload_N100.json";

TEST(Allocation, SolveAndWarmSolveAllocateNothing) {
  // The reference problem splits into 3 independent chains, the random one is coupled. After
  // prepare() (decomposed) or with decompose = false, no solve allocates — the first included.
  for (const bool decompose : {true, false}) {
    for (const OcpQp& qp : {io::loadQpProblem(kProblem),
                            test::randomProblem(10, 5, 2, test::Bounds::Mixed, 1)}) {
      OcpQpSettings set;
      set.decompose = decompose;
      OcpQpSolver solver(qp.dims, set);
      OcpQpSolution sol(qp.dims);
      if (decompose) solver.prepare(qp);
      SolveInfo cold, warm;
      {
        slung::test::AllocationScope scope;
        cold = solver.solve(qp, sol);
        shiftSolution(sol);
        warm = solver.solveWarm(qp, sol);
        EXPECT_EQ(scope.count(), 0u) << decompose;
      }
      EXPECT_EQ(cold.status, SolveStatus::Solved);
      EXPECT_EQ(warm.status, SolveStatus::Solved);
      EXPECT_EQ(cold.components, decompose && qp.dims.nx == 12 ? 3 : 1);
    }
  }
}

TEST(WarmStart, ShiftSolutionMovesEachStageOneForwardWithoutAllocating) {
  // Stage k takes stage k+1's values, the last keeps its own; a bound-row vector only where
  // stage k+1 has as many rows (here the counts change at stages 3 and 5), without allocating.
  OcpQpDims d = OcpQpDims::uniform(7, 3, 2, /*nbu*/ 1, /*nbx*/ 0, /*nsu*/ 0, /*nsx*/ 2);
  d.nbx[3] = 2;
  d.nbu[5] = 2;
  OcpQpSolution s(d);
  const auto fill = [](std::vector<Eigen::VectorXd>& v, double tag) {
    for (std::size_t k = 0; k < v.size(); ++k)
      for (Eigen::Index i = 0; i < v[k].size(); ++i)
        v[k][i] = tag + 10.0 * static_cast<double>(k) + static_cast<double>(i);
  };
  std::vector<std::vector<Eigen::VectorXd>*> all = {&s.x, &s.u, &s.pi, &s.sl, &s.su, &s.lam_lb,
                                                    &s.lam_ub, &s.lam_ls, &s.lam_us, &s.t_lb,
                                                    &s.t_ub, &s.t_ls, &s.t_us};
  for (std::size_t f = 0; f < all.size(); ++f) fill(*all[f], 1000.0 * static_cast<double>(f));
  const OcpQpSolution before = s;
  {
    slung::test::AllocationScope scope;
    shiftSolution(s);
    EXPECT_EQ(scope.count(), 0u);
  }
  const std::vector<const std::vector<Eigen::VectorXd>*> old = {
      &before.x,      &before.u,      &before.pi,     &before.sl,   &before.su,
      &before.lam_lb, &before.lam_ub, &before.lam_ls, &before.lam_us, &before.t_lb,
      &before.t_ub,   &before.t_ls,   &before.t_us};
  for (std::size_t f = 0; f < all.size(); ++f) {
    const auto& now = *all[f];
    const auto& was = *old[f];
    const std::size_t last = now.size() - 1;
    for (std::size_t k = 0; k <= last; ++k) {
      const bool moves = k < last && was[k + 1].size() == was[k].size();
      EXPECT_EQ(now[k], moves ? was[k + 1] : was[k]) << "field " << f << ", stage " << k;
    }
  }
  // Rows per stage 1, 3, 3, 5, 3, 4, 3, 2: only stage 1 takes its successor's; the soft rows
  // (0, then 2 per stage) move from stage 1 on.
  EXPECT_EQ(s.lam_lb[1], before.lam_lb[2]);
  for (int k : {0, 2, 3, 4, 5, 6, 7}) EXPECT_EQ(s.lam_lb[k], before.lam_lb[k]) << k;
  EXPECT_EQ(s.sl[0].size(), 0);
  for (int k = 1; k < 7; ++k) EXPECT_EQ(s.sl[k], before.sl[k + 1]) << k;
  EXPECT_EQ(s.x[6], before.x[7]);
  EXPECT_EQ(s.x[7], before.x[7]);
  EXPECT_EQ(s.u[5], before.u[6]);
  EXPECT_EQ(s.u[6], before.u[6]);
}

TEST(WarmStart, RecedingHorizonConvergesInFewIterations) {
  // Closed loop on the nominal model: apply u_0, shift, warm start. The warm solves must reach
  // the same optimum as cold solves, in fewer iterations.
  OcpQp qp = io::loadQpProblem(kProblem);
  OcpQpSolver solver(qp.dims);
  OcpQpSolution warm(qp.dims), cold(qp.dims);
  ASSERT_EQ(solver.solve(qp, warm).status, SolveStatus::Solved);
  int warmIters = 0, coldIters = 0;
  for (int step = 0; step < 10; ++step) {
    qp.x0 = qp.stage[0].A * qp.x0 + qp.stage[0].B * warm.u[0];
    shiftSolution(warm);
    const SolveInfo w = solver.solveWarm(qp, warm);
    const SolveInfo c = solver.solve(qp, cold);
    ASSERT_EQ(w.status, SolveStatus::Solved) << step;
    ASSERT_EQ(c.status, SolveStatus::Solved) << step;
    EXPECT_NEAR(w.objective, c.objective, 1e-7 * std::abs(c.objective)) << step;
    EXPECT_LT((warm.u[0] - cold.u[0]).lpNorm<Eigen::Infinity>(), 1e-6) << step;
    warmIters += w.iterations;
    coldIters += c.iterations;
  }
  EXPECT_LT(warmIters, coldIters);
}

TEST(WarmStart, FromTheSolutionItselfConvergesAtOnce) {
  const OcpQp qp = test::randomProblem(12, 5, 2, test::Bounds::Mixed, 2);
  OcpQpSolver solver(qp.dims);
  OcpQpSolution sol(qp.dims);
  ASSERT_EQ(solver.solve(qp, sol).status, SolveStatus::Solved);
  const SolveInfo w = solver.solveWarm(qp, sol);
  EXPECT_EQ(w.status, SolveStatus::Solved);
  EXPECT_LE(w.iterations, 3);
}

// A primal-dual point far from the reference problem's optimum: the states mirrored and
// stretched, the multipliers scaled, every slack and multiplier set to (lam, t).
void spoil(OcpQpSolution& sol, double lam, double t) {
  for (std::size_t k = 0; k < sol.x.size(); ++k) {
    sol.x[k] *= -3.0;
    if (k < sol.u.size()) {
      sol.u[k] *= -1.0;
      sol.pi[k] *= 100.0;
    }
    for (auto* v : {&sol.lam_lb[k], &sol.lam_ub[k], &sol.lam_ls[k], &sol.lam_us[k]})
      v->setConstant(lam);
    for (auto* v : {&sol.t_lb[k], &sol.t_ub[k], &sol.sl[k], &sol.su[k]}) v->setConstant(t);
  }
}

TEST(WarmStart, FailedWarmStartRestartsColdWithoutAllocating) {
  // Two bad warm starts: tiny slacks and multipliers (the step collapses at once) and huge
  // multipliers on tiny slacks (not converged within 20 iterations, where cold needs 11-12).
  // Without the restart solveWarm reports the failure; with it (the default) the solve is
  // repeated cold and reaches the cold optimum, allocating nothing.
  const OcpQp qp = io::loadQpProblem(kProblem);
  struct Bad {
    double lam, t;
    SolveStatus warm_status;
  };
  for (const bool decompose : {true, false}) {
    for (const Bad& bad : {Bad{1e-9, 1e-9, SolveStatus::StepFailure},
                           Bad{1e8, 1e8, SolveStatus::MaxIterations}}) {
      OcpQpSettings set;
      set.decompose = decompose;
      set.max_iterations = 20;
      OcpQpSolver solver(qp.dims, set);
      if (decompose) solver.prepare(qp);
      OcpQpSolution cold(qp.dims), sol(qp.dims);
      const SolveInfo c = solver.solve(qp, cold);
      ASSERT_EQ(c.status, SolveStatus::Solved);
      EXPECT_FALSE(c.cold_restart);

      set.cold_restart = false;
      ASSERT_TRUE(solver.setSettings(set).empty());
      sol = cold;
      spoil(sol, bad.lam, bad.t);
      const SolveInfo failed = solver.solveWarm(qp, sol);
      EXPECT_EQ(failed.status, bad.warm_status) << decompose << " " << bad.lam;
      EXPECT_FALSE(failed.cold_restart);

      set.cold_restart = true;
      ASSERT_TRUE(solver.setSettings(set).empty());
      sol = cold;
      spoil(sol, bad.lam, bad.t);
      SolveInfo w;
      {
        slung::test::AllocationScope scope;
        w = solver.solveWarm(qp, sol);
        EXPECT_EQ(scope.count(), 0u) << decompose;
      }
      EXPECT_EQ(w.status, SolveStatus::Solved) << decompose << " " << bad.lam;
      EXPECT_TRUE(w.cold_restart);
      EXPECT_EQ(w.iterations, failed.iterations + c.iterations) << decompose << " " << bad.lam;
      EXPECT_NEAR(w.objective, c.objective, 1e-9 * std::abs(c.objective));
      EXPECT_LT((sol.u[0] - cold.u[0]).lpNorm<Eigen::Infinity>(), 1e-9);
    }
  }
}

}  // namespace
}  // namespace slung::qp
