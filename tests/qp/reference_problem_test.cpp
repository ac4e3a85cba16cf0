// The shipped reference problem (UAV + payload MPC, N = 100) against HPIPM's solution.
#include "slung/io/qp_problem_json.hpp"
#include "slung/qp/ocp_qp_solver.hpp"

#include <gtest/gtest.h>

namespace slung::qp {
namespace {

const std::string kProblem = std::string(SLUNG_SOURCE_DIR) + "/data/qp/uav_payload_N100.json";
const std::string kSolution =
    std::string(SLUNG_SOURCE_DIR) + "/tests/qp/data/hpipm_solution_N100.json";

class ReferenceProblem : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    qp_ = new OcpQp(io::loadQpProblem(kProblem));
    ref_ = new io::QpReferenceSolution(io::loadQpReferenceSolution(kSolution));
  }
  static void TearDownTestSuite() {
    delete qp_;
    delete ref_;
  }
  static OcpQp* qp_;
  static io::QpReferenceSolution* ref_;
};
OcpQp* ReferenceProblem::qp_ = nullptr;
io::QpReferenceSolution* ReferenceProblem::ref_ = nullptr;

TEST_F(ReferenceProblem, DataIsValid) { EXPECT_TRUE(checkData(*qp_).ok()) << checkData(*qp_).message; }

// Both paths: the three independent chains (x: 5 states + θ_d, y: 5 + φ_d, z: 2 + F) solved
// apart, and the coupled 12×3 problem.
class ReferenceBothPaths : public ReferenceProblem, public ::testing::WithParamInterface<bool> {};

TEST_P(ReferenceBothPaths, ObjectiveInputAndActiveSetsMatchHpipm) {
  const OcpQp& qp = *qp_;
  OcpQpSettings set;
  set.decompose = GetParam();
  OcpQpSolver solver(qp.dims, set);
  OcpQpSolution sol(qp.dims);
  const SolveInfo info = solver.solve(qp, sol);
  ASSERT_EQ(info.status, SolveStatus::Solved);
  EXPECT_EQ(info.components, GetParam() ? 3 : 1);
  EXPECT_NEAR(info.objective, 171825.15252504576, 1e-6 * 171825.15252504576);
  EXPECT_NEAR(ref_->obj_full, 171825.15252504576, 1e-9);
  const Eigen::Vector3d u0(0.5, -0.5, 12.2625);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(sol.u[0][i], u0[i], 1e-6 * std::abs(u0[i])) << i;

  // Whole trajectories.
  for (int k = 0; k < qp.dims.N; ++k)
    EXPECT_LT((sol.u[k] - ref_->u[k]).lpNorm<Eigen::Infinity>(), 1e-5) << "u_" << k;
  for (int k = 0; k <= qp.dims.N; ++k)
    EXPECT_LT((sol.x[k] - ref_->x[k]).lpNorm<Eigen::Infinity>(), 1e-5) << "x_" << k;

  // Active sets: 100 input-bound rows (of 300), 15 soft velocity bounds (upper slacks > 0), the
  // same rows as HPIPM's. A row of ours is active when its multiplier exceeds its slack (the
  // IPM's own classification: at tol_comp = 1e-8 a weakly active row, lam ≈ 0.06, may still sit
  // a few 1e-6 inside its bound); HPIPM's when its input is within 1e-6 of the bound.
  const auto& lb = qp.stage[0].bu.lower;
  const auto& ub = qp.stage[0].bu.upper;
  int activeU = 0, agreeU = 0, activeS = 0, agreeS = 0;
  for (int k = 0; k < qp.dims.N; ++k) {
    for (int j = 0; j < 3; ++j) {
      auto atBound = [&](double v) { return std::abs(v - lb[j]) < 1e-6 || std::abs(v - ub[j]) < 1e-6; };
      const bool a = sol.lam_lb[k][j] > sol.t_lb[k][j] || sol.lam_ub[k][j] > sol.t_ub[k][j];
      activeU += a;
      agreeU += a == atBound(ref_->u[k][j]);
    }
  }
  for (int k = 1; k <= qp.dims.N; ++k) {
    for (int j = 0; j < 2; ++j) {
      const bool a = sol.su[k][j] > 1e-6 || sol.sl[k][j] > 1e-6;
      activeS += a;
      agreeS += a == (ref_->su[k][j] > 1e-6 || ref_->sl[k][j] > 1e-6);
    }
  }
  EXPECT_EQ(activeU, 100);
  EXPECT_EQ(agreeU, 300);
  EXPECT_EQ(activeS, 15);
  EXPECT_EQ(agreeS, 200);
}

INSTANTIATE_TEST_SUITE_P(Paths, ReferenceBothPaths, ::testing::Values(true, false),
                         [](const auto& i) { return i.param ? "decomposed" : "coupled"; });

TEST_F(ReferenceProblem, RediscretisedModelMatchesTheFile) {
  // The loader's --horizon path rebuilds A, B with slung::model's exact ZOH; at the file's own
  // step it must reproduce the file's matrices.
  const io::QpHoverModel m = io::qpFileHoverModel(kProblem);  // at the file's Ts
  EXPECT_LT((m.A - qp_->stage[0].A).lpNorm<Eigen::Infinity>(), 1e-10);
  EXPECT_LT((m.B - qp_->stage[0].B).lpNorm<Eigen::Infinity>(), 1e-10);
  const OcpQp q250 = io::loadQpProblem(kProblem, 250);
  EXPECT_EQ(q250.dims.N, 250);
  EXPECT_TRUE(checkData(q250).ok());
}

TEST_P(ReferenceBothPaths, Horizon250Solves) {
  // The trajectory-generator horizon: T = 2.5·2π·sqrt(l/g)/250, same weights and limits.
  const OcpQp q = io::loadQpProblem(kProblem, 250);
  OcpQpSettings set;
  set.decompose = GetParam();
  OcpQpSolver solver(q.dims, set);
  OcpQpSolution sol(q.dims);
  const SolveInfo info = solver.solve(q, sol);
  ASSERT_EQ(info.status, SolveStatus::Solved) << toString(info.status);
  const KktResiduals r = kktResiduals(q, sol);
  EXPECT_LT(r.stat, 1e-5);
  EXPECT_LT(r.eq, 1e-7);
  EXPECT_NEAR(sol.u[0][0], 0.5, 1e-6);
}

}  // namespace
}  // namespace slung::qp
