// DataChange::VectorsOnly: a solve told that only the vectors and bounds changed gives exactly the
// answer of a solve that reads everything, on the split and the coupled path; where the solver
// has no loaded matrices to rely on (first solve, after prepare(), after bad data) it reads them.
#include "alloc_counter.hpp"
#include "random_problem.hpp"
#include "slung/io/qp_problem_json.hpp"
#include "slung/qp/ocp_qp_solver.hpp"

#include <gtest/gtest.h>

#include <limits>
#include <string>
#include <vector>

namespace slung::qp {
namespace {

const std::string kProblem = std::string(SLUNG_SOURCE_DIR) + "/data/qp/uav_payload_N100.json";

/// The shipped reference problem (3 independent chains) and a coupled random one.
std::vector<OcpQp> problems() {
  return {io::loadQpProblem(kProblem), test::randomProblem(12, 5, 2, test::Bounds::Mixed, 4)};
}

/// qp with every vector and bound moved (what a receding-horizon tick changes), matrices kept.
OcpQp movedVectors(OcpQp qp, double by) {
  qp.x0 *= 1.0 + by;
  for (int k = 0; k <= qp.dims.N; ++k) {
    OcpQpStage& s = qp.stage[k];
    s.q.array() += by;
    if (k < qp.dims.N) {
      s.r.array() -= by;
      s.b.array() += 0.1 * by;
    }
    for (SoftBox* b : {&s.su, &s.sx}) {
      b->lower.array() -= by;
      b->zl.array() += by;
    }
    s.bu.upper.array() += by;
  }
  return qp;
}

void expectIdentical(const OcpQpSolution& a, const OcpQpSolution& b, int N) {
  for (int k = 0; k < N; ++k) {
    EXPECT_EQ(a.u[k], b.u[k]) << "u_" << k;
    EXPECT_EQ(a.pi[k], b.pi[k]) << "pi_" << k;
  }
  for (int k = 0; k <= N; ++k) EXPECT_EQ(a.x[k], b.x[k]) << "x_" << k;
  EXPECT_EQ(a.K0, b.K0);
}

/// The solve told (a, sol) gave exactly the fresh solver's answer (b, ref).
void expectSameSolve(const SolveInfo& a, const SolveInfo& b, const OcpQpSolution& sol,
                     const OcpQpSolution& ref, int N) {
  EXPECT_EQ(a.components, b.components);
  EXPECT_EQ(a.iterations, b.iterations);
  EXPECT_EQ(a.objective, b.objective);
  expectIdentical(sol, ref, N);
}

TEST(DataChange, VectorsOnlyGivesExactlyTheAnswerOfReadingEverything) {
  for (const bool decompose : {true, false}) {
    for (const OcpQp& qp : problems()) {
      OcpQpSettings set;
      set.decompose = decompose;
      OcpQpSolver told(qp.dims, set), fresh(qp.dims, set);
      OcpQpSolution sol(qp.dims), ref(qp.dims);
      told.prepare(qp);
      fresh.prepare(qp);
      ASSERT_EQ(told.solve(qp, sol).status, SolveStatus::Solved);
      ASSERT_EQ(fresh.solve(qp, ref).status, SolveStatus::Solved);
      // Three receding ticks: warm from the last point, only vectors and bounds changed.
      for (int tick = 1; tick <= 3; ++tick) {
        const OcpQp next = movedVectors(qp, 0.05 * tick);
        shiftSolution(sol);
        shiftSolution(ref);
        SolveInfo a;
        {
          slung::test::AllocationScope scope;
          a = told.solveWarm(next, sol, DataChange::VectorsOnly);
          EXPECT_EQ(scope.count(), 0u);
        }
        const SolveInfo b = fresh.solveWarm(next, ref, DataChange::Any);
        ASSERT_EQ(a.status, SolveStatus::Solved) << toString(a.status);
        expectSameSolve(a, b, sol, ref, qp.dims.N);
      }
    }
  }
}

TEST(DataChange, VectorsOnlyWithoutALoadedProblemReadsEverything) {
  for (const OcpQp& qp : problems()) {
    // The first solve, and the first after prepare(): nothing loaded to rely on.
    OcpQpSolver solver(qp.dims), fresh(qp.dims);
    OcpQpSolution sol(qp.dims), ref(qp.dims);
    ASSERT_EQ(fresh.solve(qp, ref).status, SolveStatus::Solved);
    ASSERT_EQ(solver.solve(qp, sol, DataChange::VectorsOnly).status, SolveStatus::Solved);
    expectIdentical(sol, ref, qp.dims.N);
    solver.prepare(qp);
    ASSERT_EQ(solver.solve(qp, sol, DataChange::VectorsOnly).status, SolveStatus::Solved);
    expectIdentical(sol, ref, qp.dims.N);
  }
}

TEST(DataChange, BadMatricesAreReadAgainByTheNextSolve) {
  for (const OcpQp& qp : problems()) {
    OcpQpSolver solver(qp.dims), fresh(qp.dims);
    OcpQpSolution sol(qp.dims), ref(qp.dims);
    solver.prepare(qp);
    OcpQp bad = qp;
    bad.stage[3].R(0, 0) = std::numeric_limits<double>::quiet_NaN();
    EXPECT_EQ(solver.solve(bad, sol).status, SolveStatus::NanInData);
    // Told only the vectors changed, the solver still reads the mended matrices: the NaN it
    // loaded last time is not what it solves with.
    const SolveInfo info = solver.solve(qp, sol, DataChange::VectorsOnly);
    ASSERT_EQ(info.status, SolveStatus::Solved) << toString(info.status);
    ASSERT_EQ(fresh.solve(qp, ref).status, SolveStatus::Solved);
    expectIdentical(sol, ref, qp.dims.N);
    // NaN in a vector is still found when the matrices are vouched for.
    bad = qp;
    bad.stage[5].q[1] = std::numeric_limits<double>::quiet_NaN();
    EXPECT_EQ(solver.solve(bad, sol, DataChange::VectorsOnly).status, SolveStatus::NanInData);
  }
}

TEST(DataChange, NewMatricesAreReadWhenNotVouchedFor) {
  // A solve with DataChange::Any after a change of A, B and S solves the new problem, not the
  // one loaded before (the coupled 12×3 core keeps copies of Aᵀ and Sᵀ from its last load). On
  // the split path the change keeps every entry within its chain (an entry linking two chains
  // sends a solve of a prepared solver to the coupled path, where a fresh one would split anew).
  const OcpQp qp = io::loadQpProblem(kProblem);
  for (const bool decompose : {true, false}) {
    SCOPED_TRACE(decompose ? "split" : "coupled");
    OcpQp changed = qp;
    for (int k = 0; k < qp.dims.N; ++k) {
      OcpQpStage& s = changed.stage[k];
      s.A.diagonal() *= 1.0 + 1e-3 * (k % 7);
      s.B *= 0.9;
      if (!decompose) s.S(2, 8) += 0.01;
    }
    OcpQpSettings set;
    set.decompose = decompose;
    OcpQpSolver solver(qp.dims, set), fresh(qp.dims, set);
    OcpQpSolution sol(qp.dims), ref(qp.dims);
    ASSERT_EQ(solver.solve(qp, sol).status, SolveStatus::Solved);
    const SolveInfo a = solver.solve(changed, sol, DataChange::Any);
    const SolveInfo b = fresh.solve(changed, ref);
    ASSERT_EQ(a.status, SolveStatus::Solved) << toString(a.status);
    expectSameSolve(a, b, sol, ref, qp.dims.N);
  }
}

TEST(DataChange, BoxesWhoseIndicesOrValuesChangeAreReadAgain) {
  // A load after a good one keeps the bound rows' layout where every box holds the indices it
  // held then and reads only the values: a change of index must lay the rows out again, and
  // bounds opened or closed, an empty box, NaN in a bound or a soft weight must each be what a
  // fresh solver finds, on the split and the coupled path, told Any or VectorsOnly.
  const OcpQp base = io::loadQpProblem(kProblem);
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<OcpQp> seq;
  seq.push_back(base);
  {
    OcpQp q = base;  // the inputs' box in another order, the soft speed rows on other states
    for (int k = 0; k < q.dims.N; k += 3) {
      HardBox& b = q.stage[k].bu;
      b.idx.reverseInPlace();
      b.lower.reverseInPlace();
      b.upper.reverseInPlace();
    }
    for (int k = 1; k <= q.dims.N; k += 4) {
      q.stage[k].sx.idx << 8, 2;  // dphi_l (y-chain), z (z-chain)
      q.stage[k].sx.lower.setConstant(-2.0);
      q.stage[k].sx.upper.setConstant(2.0);
    }
    seq.push_back(q);
  }
  {
    OcpQp q = base;  // sides opened and closed
    for (int k = 0; k < q.dims.N; k += 2) q.stage[k].bu.upper[0] = inf;
    for (int k = 1; k < q.dims.N; k += 5) q.stage[k].bu.lower[1] = -inf;
    for (int k = 2; k <= q.dims.N; k += 3) q.stage[k].sx.lower[1] = -inf;
    seq.push_back(q);
  }
  seq.push_back(base);
  {
    OcpQp q = base;  // an empty box
    q.stage[40].bu.lower[1] = q.stage[40].bu.upper[1] + 1.0;
    seq.push_back(q);
  }
  seq.push_back(base);
  {
    OcpQp q = base;  // NaN in a bound
    q.stage[60].bu.upper[2] = std::numeric_limits<double>::quiet_NaN();
    seq.push_back(q);
  }
  seq.push_back(base);
  {
    OcpQp q = base;  // NaN in a soft weight
    q.stage[70].sx.Zu[0] = std::numeric_limits<double>::quiet_NaN();
    seq.push_back(q);
  }
  seq.push_back(movedVectors(base, 0.01));
  for (const bool decompose : {true, false}) {
    for (const DataChange change : {DataChange::Any, DataChange::VectorsOnly}) {
      SCOPED_TRACE(std::string(decompose ? "split" : "coupled") +
                   (change == DataChange::Any ? ", any" : ", vectors only"));
      OcpQpSettings set;
      set.decompose = decompose;
      OcpQpSolver told(base.dims, set);
      OcpQpSolution sol(base.dims);
      for (std::size_t i = 0; i < seq.size(); ++i) {
        SCOPED_TRACE("problem " + std::to_string(i));
        OcpQpSolver fresh(base.dims, set);
        OcpQpSolution ref(base.dims);
        const SolveInfo a = told.solve(seq[i], sol, change);
        const SolveInfo b = fresh.solve(seq[i], ref);
        const SolveStatus expected = i == 4   ? SolveStatus::Infeasible
                                     : i == 6 || i == 8 ? SolveStatus::NanInData
                                                        : SolveStatus::Solved;
        EXPECT_EQ(a.status, expected) << toString(a.status);
        EXPECT_EQ(b.status, expected) << toString(b.status);
        if (b.status != SolveStatus::Solved) continue;
        expectSameSolve(a, b, sol, ref, base.dims.N);
      }
    }
  }
  // The problems differ: the layouts and values above are not all the same one.
  OcpQpSolver s1(base.dims), s2(base.dims);
  OcpQpSolution a(base.dims), b(base.dims);
  EXPECT_NE(s1.solve(seq[1], a).objective, s2.solve(seq[2], b).objective);
}

TEST(DataChange, TheSplitIsKeptOnlyWhereItWasFound) {
  const OcpQp qp = io::loadQpProblem(kProblem);
  OcpQpSettings set;
  set.decompose = false;
  OcpQpSolver solver(qp.dims, set);
  OcpQpSolution sol(qp.dims);
  EXPECT_EQ(solver.solve(qp, sol).components, 1);
  // Split allowed: the first such solve looks for it, so it reads everything.
  set.decompose = true;
  ASSERT_TRUE(solver.setSettings(set).empty());
  EXPECT_EQ(solver.solve(qp, sol, DataChange::VectorsOnly).components, 3);
  // Split turned off: the parts' matrices are not used.
  set.decompose = false;
  ASSERT_TRUE(solver.setSettings(set).empty());
  EXPECT_EQ(solver.solve(qp, sol, DataChange::VectorsOnly).components, 1);
  // On again: the matrices were last loaded on the coupled path, so a vouched-for solve stays
  // there (correct either way); reading everything finds the split again.
  set.decompose = true;
  ASSERT_TRUE(solver.setSettings(set).empty());
  EXPECT_EQ(solver.solve(qp, sol, DataChange::VectorsOnly).components, 1);
  EXPECT_EQ(solver.solve(qp, sol, DataChange::Any).components, 3);
  EXPECT_EQ(solver.solve(qp, sol, DataChange::VectorsOnly).components, 3);
}

}  // namespace
}  // namespace slung::qp
