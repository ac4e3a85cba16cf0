// Warm start / receding horizon, and solve() allocating nothing (counting allocator).
#include "alloc_counter.hpp"
#include "qp_problem_json.hpp"
#include "random_problem.hpp"
#include "slung/qp/ocp_qp_solver.hpp"

#include <gtest/gtest.h>

namespace slung::qp {
namespace {

const std::string kProblem = std::string(SLUNG_SOURCE_DIR) + "/tests/qp/data/uav_payload_N100.json";

TEST(Allocation, SolveAndWarmSolveAllocateNothing) {
  // The reference problem splits into 3 independent chains, the random one is coupled. After
  // prepare() (decomposed) or with decompose = false, no solve allocates — the first included.
  for (const bool decompose : {true, false}) {
    for (const OcpQp& qp : {json::loadProblem(kProblem),
                            test::randomProblem(10, 5, 2, test::Bounds::mixed, 1)}) {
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
      EXPECT_EQ(cold.status, SolveStatus::solved);
      EXPECT_EQ(warm.status, SolveStatus::solved);
      EXPECT_EQ(cold.components, decompose && qp.dims.nx == 12 ? 3 : 1);
    }
  }
}

TEST(WarmStart, RecedingHorizonConvergesInFewIterations) {
  // Closed loop on the nominal model: apply u_0, shift, warm start. The warm solves must reach
  // the same optimum as cold solves, in fewer iterations.
  OcpQp qp = json::loadProblem(kProblem);
  OcpQpSolver solver(qp.dims);
  OcpQpSolution warm(qp.dims), cold(qp.dims);
  ASSERT_EQ(solver.solve(qp, warm).status, SolveStatus::solved);
  int warmIters = 0, coldIters = 0;
  for (int step = 0; step < 10; ++step) {
    qp.x0 = qp.stage[0].A * qp.x0 + qp.stage[0].B * warm.u[0];
    shiftSolution(warm);
    const SolveInfo w = solver.solveWarm(qp, warm);
    const SolveInfo c = solver.solve(qp, cold);
    ASSERT_EQ(w.status, SolveStatus::solved) << step;
    ASSERT_EQ(c.status, SolveStatus::solved) << step;
    EXPECT_NEAR(w.objective, c.objective, 1e-7 * std::abs(c.objective)) << step;
    EXPECT_LT((warm.u[0] - cold.u[0]).lpNorm<Eigen::Infinity>(), 1e-6) << step;
    warmIters += w.iterations;
    coldIters += c.iterations;
  }
  EXPECT_LT(warmIters, coldIters);
}

TEST(WarmStart, FromTheSolutionItselfConvergesAtOnce) {
  const OcpQp qp = test::randomProblem(12, 5, 2, test::Bounds::mixed, 2);
  OcpQpSolver solver(qp.dims);
  OcpQpSolution sol(qp.dims);
  ASSERT_EQ(solver.solve(qp, sol).status, SolveStatus::solved);
  const SolveInfo w = solver.solveWarm(qp, sol);
  EXPECT_EQ(w.status, SolveStatus::solved);
  EXPECT_LE(w.iterations, 3);
}

}  // namespace
}  // namespace slung::qp
