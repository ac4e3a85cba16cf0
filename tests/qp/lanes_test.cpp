// Two equal-size sub-problems solved side by side in SIMD lanes (OcpQpSettings::simd_pairs)
// against the same solver solving them one after the other: the same point, status and
// iterations, also where the two lanes need different iteration counts or end differently
// (one infeasible, one at the iteration limit, one restarting cold while the other solves).
#include "alloc_counter.hpp"
#include "random_problem.hpp"
#include "separable_problem.hpp"
#include "slung/io/qp_problem_json.hpp"
#include "slung/qp/ocp_qp_solver.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

namespace slung::qp {
namespace {

using test::Block;
using test::Bounds;

const std::string kProblem = std::string(SLUNG_SOURCE_DIR) + "/data/qp/uav_payload_N100.json";

// A lane runs the one-sub-problem recursions' operations in the same order, so the two agree bit
// for bit where neither or both are contracted into fused multiply-adds: always in the
// portable build (SSE2 has none). With FMA (-DSLUNG_NATIVE=ON) the compiler may contract the
// scalar and the packet code differently, hence a relative 1e-12 there.
#ifdef __FMA__
constexpr double kAgree = 1e-12;
#else
constexpr double kAgree = 0.0;
#endif

/// Largest |a − b| / max(1, |b|) over a vector pair (∞ where they differ in size or finiteness).
double relDiff(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  if (a.size() != b.size()) return INFINITY;
  double d = 0.0;
  for (Eigen::Index i = 0; i < a.size(); ++i) {
    if (a[i] == b[i]) continue;  // also equal infinities (open sides)
    d = std::max(d, std::abs(a[i] - b[i]) / std::max(1.0, std::abs(b[i])));
    if (std::isnan(a[i]) || std::isnan(b[i])) d = INFINITY;
  }
  return d;
}

void expectAgree(const OcpQpSolution& a, const OcpQpSolution& b, const std::string& what) {
  double d = 0.0;
  using Field = std::vector<Eigen::VectorXd> OcpQpSolution::*;
  for (const Field f : {&OcpQpSolution::x, &OcpQpSolution::u, &OcpQpSolution::pi,
                        &OcpQpSolution::lam_lb, &OcpQpSolution::lam_ub, &OcpQpSolution::t_lb,
                        &OcpQpSolution::t_ub, &OcpQpSolution::sl, &OcpQpSolution::su,
                        &OcpQpSolution::lam_ls, &OcpQpSolution::lam_us, &OcpQpSolution::t_ls,
                        &OcpQpSolution::t_us}) {
    ASSERT_EQ((a.*f).size(), (b.*f).size()) << what;
    for (std::size_t k = 0; k < (a.*f).size(); ++k) d = std::max(d, relDiff((a.*f)[k], (b.*f)[k]));
  }
  const Eigen::Map<const Eigen::VectorXd> ka(a.K0.data(), a.K0.size()), kb(b.K0.data(), b.K0.size());
  d = std::max(d, relDiff(ka, kb));
  EXPECT_LE(d, kAgree) << what;
  EXPECT_LE(std::abs(a.objective - b.objective), kAgree * std::max(1.0, std::abs(b.objective)))
      << what;
}

void expectSameInfo(const SolveInfo& a, const SolveInfo& b, const std::string& what) {
  EXPECT_EQ(a.status, b.status) << what << ": " << toString(a.status) << " vs " << toString(b.status);
  EXPECT_EQ(a.iterations, b.iterations) << what;
  EXPECT_EQ(a.components, b.components) << what;
  EXPECT_EQ(a.cold_restart, b.cold_restart) << what;
  const double s = std::max(1.0, std::abs(b.objective));
  EXPECT_LE(std::abs(a.objective - b.objective), kAgree * s) << what;
  for (const auto f : {&KktResiduals::stat, &KktResiduals::eq, &KktResiduals::ineq,
                       &KktResiduals::comp})
    EXPECT_LE(std::abs(a.residuals.*f - b.residuals.*f),
              kAgree * std::max(1.0, std::abs(b.residuals.*f)))
        << what;
}

/// One solver with lanes, one without, fed the same solves.
struct Twin {
  OcpQpSolver lanes, serial;
  OcpQpSolution lsol, ssol;
  Twin(const OcpQp& qp, OcpQpSettings set)
      : lanes(qp.dims, set), serial(qp.dims, (set.simd_pairs = false, set)),
        lsol(qp.dims), ssol(qp.dims) {
    lanes.prepare(qp);
    serial.prepare(qp);
  }
  /// Solves on both (warm: from each one's own last solution), checks they agree, returns the
  /// lanes' info.
  SolveInfo solve(const OcpQp& qp, bool warm, const std::string& what,
                  DataChange change = DataChange::Any) {
    const SolveInfo a = warm ? lanes.solveWarm(qp, lsol, change) : lanes.solve(qp, lsol, change);
    const SolveInfo b = warm ? serial.solveWarm(qp, ssol, change) : serial.solve(qp, ssol, change);
    expectSameInfo(a, b, what);
    expectAgree(lsol, ssol, what);
    EXPECT_EQ(b.simd_pairs, 0) << what;
    return a;
  }
};

/// The iterations and status of block b of separableProblem(N, blocks, seed) solved as a
/// problem of its own (the same random problem the helper embeds).
SolveInfo alone(int N, const std::vector<Block>& blocks, unsigned seed, std::size_t b,
                const OcpQpSettings& set, void (*edit)(OcpQp&) = nullptr) {
  OcpQp qp = test::randomProblem(N, blocks[b].nx, blocks[b].nu, blocks[b].bounds,
                                 seed * 31u + static_cast<unsigned>(b));
  if (edit) edit(qp);
  OcpQpSolver solver(qp.dims, set);
  OcpQpSolution sol(qp.dims);
  return solver.solve(qp, sol);
}

TEST(Lanes, ReferenceProblemColdAndRecedingAgreeWithOneChainAtATime) {
  OcpQp qp = io::loadQpProblem(kProblem);
  Twin t(qp, {});
  const SolveInfo cold = t.solve(qp, false, "cold");
  ASSERT_EQ(cold.status, SolveStatus::Solved);
  EXPECT_EQ(cold.components, 3);
  EXPECT_EQ(cold.simd_pairs, 1);  // the x- and y-chains; the z-chain alone
  EXPECT_EQ(cold.iterations, 11);
  // HPIPM's objective (reference_problem_test.cpp) to 1e-9 relative.
  EXPECT_NEAR(cold.objective, 171825.15252504576, 1e-9 * 171825.15252504576);
  for (int step = 0; step < 30; ++step) {
    qp.x0 = qp.stage[0].A * qp.x0 + qp.stage[0].B * t.lsol.u[0];
    shiftSolution(t.lsol);
    shiftSolution(t.ssol);
    const SolveInfo w = t.solve(qp, true, "receding step " + std::to_string(step),
                                DataChange::VectorsOnly);
    EXPECT_EQ(w.status, SolveStatus::Solved) << step;
    EXPECT_EQ(w.simd_pairs, 1);
  }
}

TEST(Lanes, RandomChainsAgreeWhereTheLanesNeedDifferentIterationCounts) {
  // Two 5×1 chains with different bounds (hence different iteration counts) and a 2×1 one.
  const std::vector<Block> blocks = {{5, 1, Bounds::Mixed}, {5, 1, Bounds::Hard}, {2, 1, Bounds::Soft}};
  int differing = 0;
  for (unsigned seed = 1; seed <= 8; ++seed) {
    const int N = 6 + 3 * static_cast<int>(seed);
    const OcpQp qp = test::separableProblem(N, blocks, seed);
    OcpQpSettings set;
    Twin t(qp, set);
    const SolveInfo info = t.solve(qp, false, "seed " + std::to_string(seed));
    EXPECT_EQ(info.status, SolveStatus::Solved) << seed;
    EXPECT_EQ(info.simd_pairs, 1) << seed;
    const int i0 = alone(N, blocks, seed, 0, set).iterations, i1 = alone(N, blocks, seed, 1, set).iterations;
    EXPECT_EQ(info.iterations, std::max({i0, i1, alone(N, blocks, seed, 2, set).iterations})) << seed;
    differing += i0 != i1;
  }
  EXPECT_GE(differing, 3);  // the cases do exercise one lane going on alone
}

TEST(Lanes, OneLaneAtTheIterationLimitWhileTheOtherSolves) {
  const std::vector<Block> blocks = {{5, 1, Bounds::Mixed}, {5, 1, Bounds::Hard}};
  int cases = 0;
  for (unsigned seed = 1; seed <= 8; ++seed) {
    const int N = 10 + static_cast<int>(seed);
    OcpQpSettings set;
    const int i0 = alone(N, blocks, seed, 0, set).iterations, i1 = alone(N, blocks, seed, 1, set).iterations;
    if (i0 == i1) continue;
    set.max_iterations = std::min(i0, i1);  // one lane solves in time, the other does not
    const SolveInfo a0 = alone(N, blocks, seed, 0, set), a1 = alone(N, blocks, seed, 1, set);
    ASSERT_NE(a0.status, a1.status) << seed;
    const OcpQp qp = test::separableProblem(N, blocks, seed);
    Twin t(qp, set);
    const SolveInfo info = t.solve(qp, false, "seed " + std::to_string(seed));
    EXPECT_EQ(info.status, SolveStatus::MaxIterations) << seed;
    EXPECT_EQ(info.iterations, set.max_iterations) << seed;
    EXPECT_EQ(info.simd_pairs, 1);
    ++cases;
  }
  EXPECT_GE(cases, 3);
}

TEST(Lanes, OneLaneInfeasibleWhileTheOtherSolves) {
  // Block 0 (hard bounds) cannot reach a state box far away at stage 1 (a Farkas certificate,
  // found during the iteration); block 1 solves. Block 0's hard state rows come first.
  const std::vector<Block> blocks = {{5, 1, Bounds::Hard}, {5, 1, Bounds::Mixed}};
  auto far = [](OcpQp& q) {
    q.stage[1].bx.lower[0] = 100.0;
    q.stage[1].bx.upper[0] = 101.0;
  };
  for (unsigned seed = 1; seed <= 4; ++seed) {
    const int N = 12;
    ASSERT_EQ(alone(N, blocks, seed, 0, {}, far).status, SolveStatus::Infeasible) << seed;
    ASSERT_EQ(alone(N, blocks, seed, 1, {}).status, SolveStatus::Solved) << seed;
    OcpQp qp = test::separableProblem(N, blocks, seed);
    far(qp);
    Twin t(qp, {});
    const SolveInfo info = t.solve(qp, false, "seed " + std::to_string(seed));
    EXPECT_EQ(info.status, SolveStatus::Infeasible) << seed;
    EXPECT_EQ(info.simd_pairs, 1);
    EXPECT_TRUE(t.lsol.u[0].allFinite());
  }
}

TEST(Lanes, OneLaneRestartsColdWhileTheOtherSolvesWarm) {
  // A warm start whose multipliers are ruined in one chain only: with max_iterations small
  // that chain fails warm and restarts cold alone, the other solves from its warm start.
  const std::vector<Block> blocks = {{5, 1, Bounds::Mixed}, {5, 1, Bounds::Mixed}};
  const OcpQp qp = test::separableProblem(15, blocks, 3);
  OcpQpSettings set;
  Twin t(qp, set);
  ASSERT_EQ(t.solve(qp, false, "cold").status, SolveStatus::Solved);
  // The first lane's bound rows come first in every stage: blow up their multipliers.
  for (OcpQpSolution* s : {&t.lsol, &t.ssol})
    for (int k = 1; k <= qp.dims.N; ++k) {
      s->lam_lb[k][0] = 1e8;
      s->t_lb[k][0] = 1e8;
    }
  set.max_iterations = 4;
  ASSERT_TRUE(t.lanes.setSettings(set).empty());
  set.simd_pairs = false;
  ASSERT_TRUE(t.serial.setSettings(set).empty());
  const SolveInfo w = t.solve(qp, true, "warm");
  EXPECT_TRUE(w.cold_restart);
  EXPECT_EQ(w.simd_pairs, 1);
}

TEST(Lanes, PairedSolveAllocatesNothing) {
  for (bool pairs : {true, false}) {
    OcpQp qp = io::loadQpProblem(kProblem);
    OcpQpSettings set;
    set.simd_pairs = pairs;
    OcpQpSolver solver(qp.dims, set);
    OcpQpSolution sol(qp.dims);
    solver.prepare(qp);
    slung::test::AllocationScope scope;
    const SolveInfo cold = solver.solve(qp, sol);
    shiftSolution(sol);
    const SolveInfo warm = solver.solveWarm(qp, sol, DataChange::VectorsOnly);
    EXPECT_EQ(scope.count(), 0u) << pairs;
    EXPECT_EQ(cold.simd_pairs, pairs ? 1 : 0);
    EXPECT_EQ(warm.simd_pairs, pairs ? 1 : 0);
  }
}

}  // namespace
}  // namespace slung::qp
