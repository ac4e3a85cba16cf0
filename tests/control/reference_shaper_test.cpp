// Reference shaper of the SE(3) baseline: limits, arrival, timing, continuity, bad waypoints.
#include "slung/control/reference_shaper.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

namespace slung::control {
namespace {

using ::testing::HasSubstr;

struct ShaperRun {
  std::vector<ReferenceState> samples;
  double v_max = 0.0, a_max = 0.0, j_max = 0.0;
};

// Advances the shaper from t0 to t1 at the controller's 100 Hz and records every tick.
ShaperRun runShaper(ReferenceShaper& s, double t0, double t1, double dt = 0.01) {
  ShaperRun r;
  for (double t = t0; t <= t1 + 1e-9; t += dt) {
    const ReferenceState& st = s.advance(t);
    r.samples.push_back(st);
    r.v_max = std::max(r.v_max, st.v.norm());
    r.a_max = std::max(r.a_max, st.a.norm());
    r.j_max = std::max(r.j_max, st.j.norm());
  }
  return r;
}

// Time-optimal rest-to-rest duration of a 1-D move of length d with limits v, a, j (S-curve,
// cruise phase present): T = d/v + v/a + a/j.
double minimumTime(double d, double v, double a, double j) { return d / v + v / a + a / j; }

TEST(ReferenceShaper, RespectsSpeedAccelerationAndJerkLimitsOnALongDiagonalMove) {
  ReferenceShaperSettings p;  // defaults: 5 m/s, 4 m/s², 20 m/s³
  ReferenceShaper s(p);
  s.start(0.0, Eigen::Vector3d(0, 0, 2), 0.0);
  const std::vector<Waypoint> wps = {{0.5, Eigen::Vector3d(20, 15, 8), 0.0}};  // far too soon
  ASSERT_TRUE(s.setWaypoints(wps, 0.0));
  const ShaperRun r = runShaper(s, 0.0, 12.0);
  EXPECT_LE(r.v_max, p.v_max + 1e-9);
  EXPECT_LE(r.a_max, p.a_max + 1e-9);
  EXPECT_LE(r.j_max, p.j_max + 1e-9);
  // The limits are used, not merely respected (agile): cruise at ≥ 98 % of v_max.
  EXPECT_GT(r.v_max, 0.98 * p.v_max);
  EXPECT_GT(r.a_max, 0.9 * p.a_max);
  const ReferenceState& end = r.samples.back();
  EXPECT_LT((end.p - Eigen::Vector3d(20, 15, 8)).norm(), 1e-3);
  EXPECT_LT(end.v.norm(), 1e-3);
}

TEST(ReferenceShaper, InfeasibleArrivalTimeIsReachedAsSoonAsTheLimitsAllow) {
  ReferenceShaperSettings p;
  ReferenceShaper s(p);
  s.start(0.0, Eigen::Vector3d::Zero(), 0.0);
  const Eigen::Vector3d goal(10, 0, 0);
  const std::vector<Waypoint> wps = {{0.01, goal, 0.0}};
  ASSERT_TRUE(s.setWaypoints(wps, 0.0));
  const ShaperRun r = runShaper(s, 0.0, 10.0);
  double t_arrive = std::numeric_limits<double>::quiet_NaN();
  for (const auto& st : r.samples)
    if ((st.p - goal).norm() < 0.05) {
      t_arrive = st.t;
      break;
    }
  const double t_min = minimumTime(10.0, p.v_max, p.a_max, p.j_max);  // 3.45 s
  ASSERT_TRUE(std::isfinite(t_arrive)) << "never came within 5 cm of the goal";
  EXPECT_GE(t_arrive, t_min - 0.05);  // cannot beat the time-optimal profile
  EXPECT_LE(t_arrive, 1.25 * t_min);  // within 25 % of it
  // No overshoot past the goal along the move.
  double x_max = 0.0;
  for (const auto& st : r.samples) x_max = std::max(x_max, st.p.x());
  EXPECT_LT(x_max - goal.x(), 0.02);
}

TEST(ReferenceShaper, FeasibleArrivalTimeIsHonoured) {
  ReferenceShaper s;
  s.start(0.0, Eigen::Vector3d::Zero(), 0.0);
  // 4 m in 4 s: 1 m/s on average, well inside the limits.
  const std::vector<Waypoint> wps = {{4.0, Eigen::Vector3d(0, 4, 0), 0.0}};
  ASSERT_TRUE(s.setWaypoints(wps, 0.0));
  const ShaperRun r = runShaper(s, 0.0, 6.0);
  // At t = 2 s the reference is about half-way (it follows the timed target, it does not rush).
  const ReferenceState& mid = r.samples[200];
  ASSERT_NEAR(mid.t, 2.0, 1e-9);
  EXPECT_NEAR(mid.p.y(), 2.0, 0.25);
  // It is at the waypoint shortly after the arrival time (the smoothing lags by ≈ 1/ω).
  const ReferenceState& late = r.samples[450];
  EXPECT_LT((late.p - Eigen::Vector3d(0, 4, 0)).norm(), 0.02);
}

TEST(ReferenceShaper, ReachesEveryWaypointOfAHoldAndStepSequence) {
  ReferenceShaper s;
  s.start(0.0, Eigen::Vector3d(0, 0, 1), 0.0);
  // Hold, then step between corners; each corner is held for 3 s.
  const std::vector<Eigen::Vector3d> corners = {
      {0, 0, 1}, {3, 0, 1}, {3, 3, 2}, {0, 3, 1}, {0, 0, 1}};
  std::vector<Waypoint> wps;
  double t = 0.0;
  for (const auto& c : corners) {
    wps.push_back({t + 0.01, c, 0.0});
    wps.push_back({t + 3.0, c, 0.0});
    t += 3.0;
  }
  ASSERT_TRUE(s.setWaypoints(wps, 0.0));
  const ShaperRun r = runShaper(s, 0.0, t);
  for (std::size_t i = 0; i < corners.size(); ++i) {
    // Sample just before the corner's hold ends.
    const std::size_t k = static_cast<std::size_t>(std::lround((3.0 * (i + 1) - 0.02) / 0.01));
    EXPECT_LT((r.samples[k].p - corners[i]).norm(), 5e-3) << "corner " << i;
  }
  EXPECT_LE(r.v_max, s.settings().v_max + 1e-9);
  EXPECT_LE(r.a_max, s.settings().a_max + 1e-9);
}

TEST(ReferenceShaper, StateIsConsistentPositionIsTheIntegralOfVelocity) {
  ReferenceShaper s;
  s.start(0.0, Eigen::Vector3d::Zero(), 0.0);
  const std::vector<Waypoint> wps = {{1.0, Eigen::Vector3d(6, -2, 1), 0.0},
                                     {3.0, Eigen::Vector3d(0, 4, 3), 0.0}};
  ASSERT_TRUE(s.setWaypoints(wps, 0.0));
  const double dt = 0.002;
  const ShaperRun r = runShaper(s, 0.0, 6.0, dt);
  double worst_v = 0.0, worst_a = 0.0;
  for (std::size_t k = 1; k + 1 < r.samples.size(); ++k) {
    const Eigen::Vector3d v_fd = (r.samples[k + 1].p - r.samples[k - 1].p) / (2 * dt);
    const Eigen::Vector3d a_fd = (r.samples[k + 1].v - r.samples[k - 1].v) / (2 * dt);
    worst_v = std::max(worst_v, (v_fd - r.samples[k].v).norm());
    worst_a = std::max(worst_a, (a_fd - r.samples[k].a).norm());
  }
  // Central differences of a C² signal with |j| ≤ 20: errors O(j·dt²), O(ȷ̇·dt²) — tiny.
  EXPECT_LT(worst_v, 1e-3);
  EXPECT_LT(worst_a, 0.05);
}

TEST(ReferenceShaper, NewWaypointsMidFlightContinueWithoutAJump) {
  ReferenceShaper s;
  s.start(0.0, Eigen::Vector3d::Zero(), 0.0);
  const std::vector<Waypoint> a = {{0.1, Eigen::Vector3d(10, 0, 0), 0.0}};
  ASSERT_TRUE(s.setWaypoints(a, 0.0));
  runShaper(s, 0.0, 1.5);
  const ReferenceState before = s.state();
  ASSERT_GT(before.v.norm(), 2.0);  // moving fast
  const std::vector<Waypoint> b = {{2.0, Eigen::Vector3d(0, 5, 0), 0.0}};
  ASSERT_TRUE(s.setWaypoints(b, 1.5));
  const ReferenceState after = s.advance(1.51);
  EXPECT_LT((after.p - before.p).norm(), 0.01 * 5.0 + 1e-6);  // moved ≤ v_max·dt
  EXPECT_LT((after.v - before.v).norm(), 0.01 * 4.0 + 1e-6);  // changed ≤ a_max·dt
  const ShaperRun r = runShaper(s, 1.52, 8.0);
  EXPECT_LT((r.samples.back().p - Eigen::Vector3d(0, 5, 0)).norm(), 1e-3);
}

TEST(ReferenceShaper, HeadingIsRateLimitedAndTakesTheShortWayRound) {
  ReferenceShaperSettings p;
  p.yaw_rate_max = 1.0;
  ReferenceShaper s(p);
  s.start(0.0, Eigen::Vector3d::Zero(), 3.0);
  const std::vector<Waypoint> wps = {{0.01, Eigen::Vector3d::Zero(), -3.0}};  // 0.28 rad via ±π
  ASSERT_TRUE(s.setWaypoints(wps, 0.0));
  const ShaperRun r = runShaper(s, 0.0, 2.0);
  for (const auto& st : r.samples) EXPECT_LE(std::abs(st.yaw_rate), 1.0 + 1e-12);
  EXPECT_GT(r.samples[5].yaw_rate, 0.0);  // increasing through π, not decreasing through 0
  EXPECT_NEAR(std::remainder(r.samples.back().yaw - (-3.0), 2 * M_PI), 0.0, 1e-3);
}

TEST(ReferenceShaper, WithoutWaypointsItHoldsTheStartPosition) {
  ReferenceShaper s;
  s.start(1.0, Eigen::Vector3d(1, 2, 3), 0.5);
  const ShaperRun r = runShaper(s, 1.0, 3.0);
  EXPECT_EQ(r.samples.back().p, Eigen::Vector3d(1, 2, 3));
  EXPECT_EQ(r.v_max, 0.0);
}

TEST(ReferenceShaper, RejectsBadWaypointsWithTheirIndexAndValueAndKeepsTheOldOnes) {
  ReferenceShaper s;
  s.start(0.0, Eigen::Vector3d::Zero(), 0.0);
  const std::vector<Waypoint> good = {{1.0, Eigen::Vector3d(1, 0, 0), 0.0}};
  ASSERT_TRUE(s.setWaypoints(good, 0.0));
  EXPECT_EQ(s.lastError(), "");

  const std::vector<Waypoint> past = {{4.0, Eigen::Vector3d(1, 0, 0), 0.0},
                                      {6.0, Eigen::Vector3d(2, 0, 0), 0.0}};
  EXPECT_FALSE(s.setWaypoints(past, 5.0));
  EXPECT_THAT(s.lastError(), HasSubstr("waypoint 0: t = 4 s is in the past"));
  EXPECT_THAT(s.lastError(), HasSubstr("allowed t >= 5"));

  const std::vector<Waypoint> order = {{1.0, Eigen::Vector3d(1, 0, 0), 0.0},
                                       {2.0, Eigen::Vector3d(2, 0, 0), 0.0},
                                       {2.0, Eigen::Vector3d(3, 0, 0), 0.0}};
  EXPECT_FALSE(s.setWaypoints(order, 0.0));
  EXPECT_THAT(s.lastError(), HasSubstr("waypoint 2: t = 2 s does not come after waypoint 1"));

  const double nan = std::numeric_limits<double>::quiet_NaN();
  const std::vector<Waypoint> nan_pos = {{1.0, Eigen::Vector3d(1, 0, 0), 0.0},
                                         {2.0, Eigen::Vector3d(1, nan, 0), 0.0}};
  EXPECT_FALSE(s.setWaypoints(nan_pos, 0.0));
  EXPECT_THAT(s.lastError(), HasSubstr("waypoint 1: position = (1, nan, 0) is not finite"));

  const std::vector<Waypoint> nan_t = {{nan, Eigen::Vector3d(1, 0, 0), 0.0}};
  EXPECT_FALSE(s.setWaypoints(nan_t, 0.0));
  EXPECT_THAT(s.lastError(), HasSubstr("waypoint 0: t = nan is not finite"));

  const std::vector<Waypoint> inf_yaw = {{1.0, Eigen::Vector3d(1, 0, 0),
                                          std::numeric_limits<double>::infinity()}};
  EXPECT_FALSE(s.setWaypoints(inf_yaw, 0.0));
  EXPECT_THAT(s.lastError(), HasSubstr("waypoint 0: yaw = inf is not finite"));

  EXPECT_FALSE(s.setWaypoints({}, 0.0));
  EXPECT_THAT(s.lastError(), HasSubstr("no waypoints"));

  // The old reference is still the one flown.
  ASSERT_EQ(s.waypointCount(), 1u);
  const ShaperRun r = runShaper(s, 0.0, 4.0);
  EXPECT_LT((r.samples.back().p - Eigen::Vector3d(1, 0, 0)).norm(), 1e-3);
}

TEST(ReferenceShaper, RejectsBadParametersNamingTheField) {
  ReferenceShaperSettings p;
  p.a_max = -1.0;
  try {
    ReferenceShaper s(p);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("a_max = -1 is out of range: must be > 0"));
  }
  p = {};
  p.step = 0.04;  // with ω = 6: k_a·h = 0.72 ok; raise ω so that it is not
  p.bandwidth = 20.0;
  EXPECT_THAT(joinMessages(validate(p)), HasSubstr("step = 0.04"));
  p = {};
  p.bandwidth = 100.0;
  EXPECT_THAT(joinMessages(validate(p)), HasSubstr("bandwidth = 100 is out of range: must be in [0.1, 50]"));
  EXPECT_TRUE(validate(ReferenceShaperSettings{}).empty());
}

}  // namespace
}  // namespace slung::control
