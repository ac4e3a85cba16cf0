// Statuses (infeasible, NaN, time limit, iteration limit) and input errors with their messages.
#include "random_problem.hpp"
#include "slung/qp/ocp_qp_solver.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <limits>

namespace slung::qp {
namespace {

using ::testing::HasSubstr;
constexpr double kNan = std::numeric_limits<double>::quiet_NaN();

bool allFinite(const OcpQpSolution& s) {
  for (const auto& v : s.x) if (!v.allFinite()) return false;
  for (const auto& v : s.u) if (!v.allFinite()) return false;
  for (const auto& v : s.pi) if (!v.allFinite()) return false;
  for (const auto& v : s.lam_lb) if (!v.allFinite()) return false;
  for (const auto& v : s.lam_ub) if (!v.allFinite()) return false;
  return s.K0.allFinite() && std::isfinite(s.objective);
}

TEST(Status, Names) {
  EXPECT_STREQ(toString(SolveStatus::Solved), "solved");
  EXPECT_STREQ(toString(SolveStatus::MaxIterations), "max_iterations");
  EXPECT_STREQ(toString(SolveStatus::TimeLimit), "time_limit");
  EXPECT_STREQ(toString(SolveStatus::StepFailure), "step_failure");
  EXPECT_STREQ(toString(SolveStatus::NanInData), "nan_in_data");
  EXPECT_STREQ(toString(SolveStatus::Infeasible), "infeasible");
  EXPECT_STREQ(toString(InputError::QNotPsd), "q_not_psd");
}

TEST(Status, EmptyBoxIsInfeasible) {
  OcpQp qp = test::randomProblem(6, 4, 2, test::Bounds::Hard, 3);
  qp.stage[2].bu.lower[1] = 0.5;
  qp.stage[2].bu.upper[1] = 0.4;
  OcpQpSolver solver(qp.dims);
  OcpQpSolution sol(qp.dims);
  EXPECT_EQ(solver.solve(qp, sol).status, SolveStatus::Infeasible);
  EXPECT_TRUE(allFinite(sol));
}

TEST(Status, UnreachableStateBoxIsInfeasible) {
  // x_1 = A x0 + B u0 + b with |u0| ≤ 0.3 cannot reach a box far away: a Farkas certificate.
  OcpQp qp = test::randomProblem(6, 4, 2, test::Bounds::Hard, 4);
  qp.stage[1].bx.lower[0] = 100.0;
  qp.stage[1].bx.upper[0] = 101.0;
  OcpQpSolver solver(qp.dims);
  OcpQpSolution sol(qp.dims);
  const SolveInfo info = solver.solve(qp, sol);
  EXPECT_EQ(info.status, SolveStatus::Infeasible) << toString(info.status);
  EXPECT_TRUE(allFinite(sol));
}

TEST(Status, NanInDataIsReportedAndSolutionStaysFinite) {
  OcpQp qp = test::randomProblem(6, 4, 2, test::Bounds::Mixed, 5);
  OcpQpSolver solver(qp.dims);
  OcpQpSolution sol(qp.dims);
  ASSERT_EQ(solver.solve(qp, sol).status, SolveStatus::Solved);
  for (int which = 0; which < 4; ++which) {
    OcpQp bad = qp;
    if (which == 0) bad.stage[3].A(1, 2) = kNan;
    if (which == 1) bad.x0[0] = kNan;
    if (which == 2) bad.stage[2].bu.upper[0] = kNan;
    if (which == 3) bad.stage[4].sx.Zl[0] = kNan;
    EXPECT_EQ(solver.solve(bad, sol).status, SolveStatus::NanInData) << which;
    EXPECT_EQ(solver.solveWarm(bad, sol).status, SolveStatus::NanInData) << which;
    EXPECT_TRUE(allFinite(sol));
    EXPECT_EQ(checkData(bad).error, InputError::NotFinite) << which;
  }
}

// Clocks for the time limit (OcpQpSettings::clock): whether it is reached is decided by the
// clock, never by how fast this machine happens to be.
double g_ticking_now = 0.0;
double tickingClock() noexcept { return g_ticking_now += 1.0; }  // each reading 1 s later
double frozenClock() noexcept { return 0.0; }

TEST(Status, TimeLimitStopsEarlyWithFiniteIterate) {
  const OcpQp qp = test::randomProblem(40, 8, 3, test::Bounds::Mixed, 6);
  OcpQpSettings set;
  set.time_limit = 0.5;
  set.clock = tickingClock;  // more than 0.5 s have passed after the first iteration
  OcpQpSolver solver(qp.dims, set);
  OcpQpSolution sol(qp.dims);
  const SolveInfo info = solver.solve(qp, sol);
  EXPECT_EQ(info.status, SolveStatus::TimeLimit);
  EXPECT_EQ(info.iterations, 1);  // the limit is checked from the second iteration on
  EXPECT_GE(info.solve_time, 1.0);  // measured on the same clock
  EXPECT_TRUE(allFinite(sol));
  // The same tiny limit on a clock that does not move: the solve runs to convergence.
  set.time_limit = 1e-9;
  set.clock = frozenClock;
  ASSERT_TRUE(solver.setSettings(set).empty());
  const SolveInfo frozen = solver.solve(qp, sol);
  EXPECT_EQ(frozen.status, SolveStatus::Solved);
  EXPECT_GT(frozen.iterations, 1);
  EXPECT_EQ(frozen.solve_time, 0.0);
}

TEST(Status, IterationLimit) {
  const OcpQp qp = test::randomProblem(10, 4, 2, test::Bounds::Mixed, 7);
  OcpQpSettings set;
  set.max_iterations = 2;
  OcpQpSolver solver(qp.dims, set);
  OcpQpSolution sol(qp.dims);
  const SolveInfo info = solver.solve(qp, sol);
  EXPECT_EQ(info.status, SolveStatus::MaxIterations);
  EXPECT_EQ(info.iterations, 2);
  EXPECT_TRUE(allFinite(sol));
}

TEST(Status, WrongSizesAreInvalidInput) {
  OcpQp qp = test::randomProblem(5, 4, 2, test::Bounds::Hard, 8);
  OcpQpSolver solver(qp.dims);
  OcpQpSolution sol(qp.dims);
  OcpQp bad = qp;
  bad.stage[2].B.resize(4, 3);
  bad.stage[2].B.setZero();
  EXPECT_EQ(solver.solve(bad, sol).status, SolveStatus::InvalidInput);
  OcpQpSolution wrong(OcpQpDims::uniform(5, 3, 2));
  EXPECT_EQ(solver.solve(qp, wrong).status, SolveStatus::InvalidInput);
}

TEST(InputErrors, NameTheField) {
  const OcpQp good = test::randomProblem(5, 4, 2, test::Bounds::Mixed, 9);
  ASSERT_TRUE(checkData(good).ok());
  {
    OcpQp q = good;
    q.stage[2].Q.resize(3, 4);
    const InputCheck c = checkData(q);
    EXPECT_EQ(c.error, InputError::SizeMismatch);
    EXPECT_THAT(c.message, HasSubstr("stage 2: Q is 3x4, needs 4x4"));
  }
  {
    OcpQp q = good;
    q.stage[1].Q(0, 0) = -5.0;
    const InputCheck c = checkData(q);
    EXPECT_EQ(c.error, InputError::QNotPsd);
    EXPECT_THAT(c.message, HasSubstr("stage 1"));
  }
  {
    OcpQp q = good;
    q.stage[3].R = Eigen::MatrixXd::Zero(2, 2);
    q.stage[3].S.setZero();
    const InputCheck c = checkData(q);
    EXPECT_EQ(c.error, InputError::RNotPd);
    EXPECT_THAT(c.message, HasSubstr("stage 3: R not positive definite"));
  }
  {
    OcpQp q = good;
    q.stage[1].bx.idx[0] = 7;
    const InputCheck c = checkData(q);
    EXPECT_EQ(c.error, InputError::IndexOutOfRange);
    EXPECT_THAT(c.message, HasSubstr("stage 1: bx.idx[0] = 7, allowed 0..3"));
  }
  {
    OcpQp q = good;
    q.stage[2].sx.Zu[0] = -1.0;
    const InputCheck c = checkData(q);
    EXPECT_EQ(c.error, InputError::NegativeWeight);
    EXPECT_THAT(c.message, HasSubstr("sx.Zu[0]"));
  }
  {
    OcpQp q = good;
    q.stage[1].R(0, 1) += 1.0;
    EXPECT_EQ(checkData(q).error, InputError::NotSymmetric);
  }
  {
    OcpQpDims d = OcpQpDims::uniform(5, 4, 2, 2, 2);
    d.nbx[0] = 1;
    const InputCheck c = checkDims(d);
    EXPECT_EQ(c.error, InputError::InvalidDims);
    EXPECT_THAT(c.message, HasSubstr("dims.nbx[0] = 1, allowed 0..0 (x_0 is fixed)"));
    EXPECT_THROW(OcpQpSolver s(d), std::invalid_argument);
  }
  {
    OcpQpSettings s;
    s.mu0 = -1.0;
    const FieldErrors errors = validate(s);
    ASSERT_EQ(errors.size(), 1u);
    EXPECT_EQ(errors[0].field, "mu0");
    EXPECT_THAT(errors[0].message, HasSubstr("mu0 = -1"));
    EXPECT_THROW(OcpQpSolver(OcpQpDims::uniform(5, 4, 2, 2, 2), s), ValidationError);
  }
}

}  // namespace
}  // namespace slung::qp
