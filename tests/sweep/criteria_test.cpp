// The envelope's criteria on runs built by hand: each one passes, fails, or does not apply where
// docs/sweep.md says it should; feasibility at the generator's limits.
#include "slung/sweep/criteria.hpp"
#include "sweep_test_support.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace slung::sweep {
namespace {

using ::testing::HasSubstr;
using testing::constructedRun;
using testing::scenarioFrom;
using testing::Trace;

const std::string kVehicle = std::string(SLUNG_SOURCE_DIR) + "/config/f450.yaml";

Limits limits(const sim::Scenario& s) { return limitsFor(s, kVehicle, CriteriaSettings{}); }

Verdict judge(const sim::Scenario& s, const Trace& trace, Criterion c, int physics_warnings = 0) {
  sim::Result r = constructedRun(s, trace);
  r.physics_warnings = physics_warnings;
  return at(evaluateRun(s, r, limits(s), CriteriaSettings{}), c);
}

Trace still(const Eigen::Vector3d& p) { return {[p](double) { return p; }}; }

/// Moves linearly from a to b over [t0, t1], holds before and after.
Trace ramp(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double t0, double t1) {
  return {[=](double t) { return a + (b - a) * std::clamp((t - t0) / (t1 - t0), 0.0, 1.0); }};
}

const char* kHover = "duration: 30\nreference: {type: waypoints, points: [{t: 0, position: [0, 0, 5]}]}\n";
const char* kStep = "duration: 20\nreference: {type: step, from: [0, 0, 5], to: [10, 0, 5], time: 0}\n";
const char* kPreviewStep = "duration: 20\nreference: {type: step, from: [0, 0, 5], to: [10, 0, 5], time: 2}\n";
// 10 m from t = 2 to t = 8 s with a 90 degree heading change: feasible (5.8 s needed at the limits).
const char* kTimed =
    "duration: 20\nreference: {type: waypoints, points: [{t: 0, position: [0, 0, 5]}, {t: 2, position: [0, 0, 5]},"
    " {t: 8, position: [10, 0, 5], yaw: 1.5708}]}\n";

sim::Scenario figure8(double period) {
  return scenarioFrom("duration: 70\nreference: {type: figure8, centre: [0, 0, 5], period: " + std::to_string(period) +
                      ", laps: 2, ramp: 3, start: 2}\n");
}

TEST(Criteria, NoNanNoCrash) {
  const sim::Scenario s = scenarioFrom(kHover);
  EXPECT_EQ(judge(s, still({0, 0, 5}), Criterion::NoNanNoCrash).outcome, Outcome::Pass);
  Trace nan = still({0, 0, 5});
  nan.thrust = [](double t) { return t > 3.005 && t < 3.045 ? std::numeric_limits<double>::quiet_NaN() : 24.5; };
  const Verdict v = judge(s, nan, Criterion::NoNanNoCrash);
  EXPECT_EQ(v.outcome, Outcome::Fail);
  EXPECT_EQ(v.value, 4.0);  // the ticks at 3.01 ... 3.04 s
  EXPECT_EQ(judge(s, still({0, 0, 5}), Criterion::NoNanNoCrash, 1).outcome, Outcome::Fail);
  EXPECT_THAT(judge(s, ramp({0, 0, 5}, {0, 0, -1}, 1, 4), Criterion::NoNanNoCrash).note, HasSubstr("below the ground"));
  const Verdicts crash = evaluateCrash("MuJoCo rejected the plant model");
  EXPECT_EQ(at(crash, Criterion::NoNanNoCrash).outcome, Outcome::Fail);
  EXPECT_EQ(at(crash, Criterion::PeakSwing).outcome, Outcome::NotApplicable);
}

TEST(Criteria, ThrustAgainstTheRotors) {
  const sim::Scenario s = scenarioFrom(kHover);
  EXPECT_DOUBLE_EQ(limits(s).thrust_capacity, 4 * 9.5e-6 * 1000.0 * 1000.0);  // 4 rotors x 9.5 N
  Trace t = still({0, 0, 5});
  t.thrust = [](double time) { return time < 5.0 ? 37.9 : 24.5; };
  EXPECT_EQ(judge(s, t, Criterion::Thrust).outcome, Outcome::Pass);
  t.thrust = [](double time) { return time < 5.0 ? 44.1 : 24.5; };
  const Verdict v = judge(s, t, Criterion::Thrust);
  EXPECT_EQ(v.outcome, Outcome::Fail);
  EXPECT_DOUBLE_EQ(v.value, 44.1);
}

TEST(Criteria, NeverMovesAwayOnAMove) {
  const sim::Scenario s = scenarioFrom(kStep);
  EXPECT_EQ(judge(s, ramp({0, 0, 5}, {10, 0, 5}, 0, 6), Criterion::NeverMovesAway).outcome, Outcome::Pass);
  // Backs off 1.4 m first (issue 11's heavy-payload step), then goes.
  const Trace back = {[](double t) {
    return t < 2 ? Eigen::Vector3d(-0.7 * t, 0, 5) : Eigen::Vector3d(std::min(-1.4 + 2.0 * (t - 2), 10.0), 0, 5);
  }};
  const Verdict v = judge(s, back, Criterion::NeverMovesAway);
  EXPECT_EQ(v.outcome, Outcome::Fail);
  EXPECT_NEAR(v.value, 1.4, 0.01);
  // A hover and a figure-8 are not moves.
  EXPECT_EQ(judge(scenarioFrom(kHover), still({0, 0, 5}), Criterion::NeverMovesAway).outcome, Outcome::NotApplicable);
  EXPECT_EQ(judge(figure8(30), still({0, 0, 5}), Criterion::NeverMovesAway).outcome, Outcome::NotApplicable);
  // A timed move is one.
  EXPECT_EQ(judge(scenarioFrom(kTimed), ramp({0, 0, 5}, {10, 0, 5}, 2, 8), Criterion::NeverMovesAway).outcome,
            Outcome::Pass);
}

TEST(Criteria, QuietStartHoldBeforeTheTargetMoves) {
  const sim::Scenario s = scenarioFrom(std::string(kPreviewStep) + "initial: {at_rest: true}\n");
  Trace t = ramp({0, 0, 5}, {10, 0, 5}, 2, 8);
  t.angles = [](double time) { return Eigen::Vector2d(0.0, time < 2 ? 0.02 : 0.3); };  // swings after the step only
  EXPECT_EQ(judge(s, t, Criterion::QuietStartHold).outcome, Outcome::Pass);
  t.angles = [](double time) { return Eigen::Vector2d(0.0, time > 1 && time < 1.5 ? 0.1 : 0.0); };
  const Verdict v = judge(s, t, Criterion::QuietStartHold);
  EXPECT_EQ(v.outcome, Outcome::Fail);
  EXPECT_NEAR(v.value, 0.1, 1e-12);
  // Measured from the resting angle in the wind: a light payload hangs 0.11 rad off at 7 m/s.
  const sim::Scenario windy = scenarioFrom(std::string(kPreviewStep) +
                                           "payload_mass: 0.1\ninitial: {at_rest: true}\n"
                                           "disturbances: {wind: {speed: 7, direction: 0}}\n");
  const Eigen::Vector2d rest = windy.initial_payload_angles;
  ASSERT_GT(rest.norm(), 0.1);
  Trace at_rest = still({0, 0, 5});
  at_rest.angles = [rest](double) { return rest; };
  EXPECT_EQ(judge(windy, at_rest, Criterion::QuietStartHold).outcome, Outcome::Pass);
  EXPECT_EQ(judge(windy, still({0, 0, 5}), Criterion::QuietStartHold).outcome, Outcome::Fail);  // hanging straight
  // In still air hanging straight down is at rest; started swinging, or with the target moving at
  // once, the criterion does not apply; a hover is judged over its first 5 s.
  EXPECT_EQ(judge(scenarioFrom(kPreviewStep), still({0, 0, 5}), Criterion::QuietStartHold).outcome, Outcome::Pass);
  EXPECT_EQ(judge(scenarioFrom(std::string(kPreviewStep) + "initial: {payload_angles: [0.2, 0]}\n"), still({0, 0, 5}),
                  Criterion::QuietStartHold).outcome,
            Outcome::NotApplicable);
  EXPECT_EQ(judge(scenarioFrom(kStep), still({0, 0, 5}), Criterion::QuietStartHold).outcome, Outcome::NotApplicable);
  Trace late = still({0, 0, 5});
  late.angles = [](double time) { return Eigen::Vector2d(time > 6 ? 0.2 : 0.0, 0.0); };
  EXPECT_EQ(judge(scenarioFrom(kHover), late, Criterion::QuietStartHold).outcome, Outcome::Pass);
}

TEST(Criteria, QuietStartEntryAgainstSteadyFlight) {
  const sim::Scenario s = figure8(30);
  Trace t = still({0, 0, 5});
  // The figure starts at 2 s: swinging 0.3 rad in its first 2.5 s against 0.2 rad later fails.
  t.angles = [](double time) { return Eigen::Vector2d(time > 2 && time < 4 ? 0.3 : 0.2 * std::sin(time), 0.0); };
  const Verdict v = judge(s, t, Criterion::QuietStartEntry);
  EXPECT_EQ(v.outcome, Outcome::Fail);
  EXPECT_NEAR(v.value, 0.1, 1e-3);
  t.angles = [](double time) { return Eigen::Vector2d(time < 4.5 ? 0.2 : 0.21 * std::sin(time), 0.0); };
  EXPECT_EQ(judge(s, t, Criterion::QuietStartEntry).outcome, Outcome::Pass);
  EXPECT_EQ(judge(scenarioFrom(kStep), t, Criterion::QuietStartEntry).outcome, Outcome::NotApplicable);
}

TEST(Criteria, PeakSwingWhereTheReferenceIsFeasible) {
  Trace t = still({0, 0, 5});
  t.angles = [](double time) { return Eigen::Vector2d(0.0, 0.3 * std::sin(time)); };
  EXPECT_EQ(judge(figure8(30), t, Criterion::PeakSwing).outcome, Outcome::Pass);
  t.angles = [](double time) { return Eigen::Vector2d(0.0, 0.4 * std::sin(time)); };
  EXPECT_EQ(judge(figure8(30), t, Criterion::PeakSwing).outcome, Outcome::Fail);
  EXPECT_EQ(judge(scenarioFrom(kStep), t, Criterion::PeakSwing).outcome, Outcome::Fail);  // a step is always feasible
  // The thesis's period (20 s) reaches 4.4 m/s, beyond the generator's 4 m/s.
  const Verdict v = judge(figure8(20), t, Criterion::PeakSwing);
  EXPECT_EQ(v.outcome, Outcome::NotApplicable);
  EXPECT_THAT(v.note, HasSubstr("4.44 m/s, speed_max is 4.00 m/s"));
}

TEST(Criteria, SettlingAgainstTheBaseline) {
  const sim::Scenario step = scenarioFrom(kStep), preview = scenarioFrom(kPreviewStep);
  const CriteriaSettings cs;
  EXPECT_EQ(judgeSettling(step, 3.0, 8.0, true, false, cs).outcome, Outcome::Pass);
  EXPECT_EQ(judgeSettling(preview, 4.0, 8.0, true, false, cs).outcome, Outcome::Pass);  // exactly half
  const Verdict slow = judgeSettling(step, 5.0, 8.0, true, false, cs);
  EXPECT_EQ(slow.outcome, Outcome::Fail);
  EXPECT_DOUBLE_EQ(slow.value, 0.625);
  const Verdict never = judgeSettling(step, std::nullopt, 8.0, true, false, cs);
  EXPECT_EQ(never.outcome, Outcome::Fail);
  EXPECT_TRUE(std::isinf(never.value));
  EXPECT_EQ(judgeSettling(step, 3.0, std::nullopt, true, false, cs).outcome, Outcome::NotApplicable);
  EXPECT_EQ(judgeSettling(step, 3.0, 8.0, false, false, cs).outcome, Outcome::NotApplicable);
  EXPECT_EQ(judgeSettling(step, 8.0, 8.0, true, true, cs).outcome, Outcome::NotApplicable);
  EXPECT_EQ(judgeSettling(scenarioFrom(kTimed), 3.0, 8.0, true, false, cs).outcome, Outcome::NotApplicable);
  EXPECT_EQ(judgeSettling(figure8(30), 3.0, 8.0, true, false, cs).outcome, Outcome::NotApplicable);
}

TEST(Criteria, OnTimeAtAFeasibleWaypoint) {
  const sim::Scenario s = scenarioFrom(kTimed);
  EXPECT_EQ(judge(s, ramp({0, 0, 5}, {10, 0, 5}, 2, 8.2), Criterion::OnTime).outcome, Outcome::Pass);
  const Verdict late = judge(s, ramp({0, 0, 5}, {10, 0, 5}, 2, 9), Criterion::OnTime);
  EXPECT_EQ(late.outcome, Outcome::Fail);
  EXPECT_NEAR(late.value, 1.0 - 0.1 / 10 * 7, 0.011);  // within 0.1 m of the waypoint at 8.93 s
  // Lateness only: in the band before its time passes (a gentle approach enters it early).
  const Verdict early = judge(s, ramp({0, 0, 5}, {10, 0, 5}, 2, 6), Criterion::OnTime);
  EXPECT_EQ(early.outcome, Outcome::Pass);
  EXPECT_NEAR(early.value, -2.0 - 0.1 / 10 * 4, 0.011);
  const Verdict never = judge(s, ramp({0, 0, 5}, {9, 0, 5}, 2, 8), Criterion::OnTime);
  EXPECT_EQ(never.outcome, Outcome::Fail);
  EXPECT_THAT(never.note, HasSubstr("never reached"));
  // 10 m in 1 s is beyond the limits; a step has no timing to keep.
  const sim::Scenario rushed = scenarioFrom(
      "duration: 20\nreference: {type: waypoints, points: [{t: 0, position: [0, 0, 5]}, {t: 2, position: [0, 0, 5]},"
      " {t: 3, position: [10, 0, 5]}]}\n");
  EXPECT_EQ(judge(rushed, ramp({0, 0, 5}, {10, 0, 5}, 2, 3), Criterion::OnTime).outcome, Outcome::NotApplicable);
  EXPECT_EQ(judge(scenarioFrom(kStep), still({10, 0, 5}), Criterion::OnTime).outcome, Outcome::NotApplicable);
}

TEST(Criteria, SteadyErrorInTheWindRange) {
  const sim::Scenario s = scenarioFrom(kHover);
  EXPECT_EQ(judge(s, still({0.03, 0, 5}), Criterion::SteadyError).outcome, Outcome::Pass);
  const Verdict v = judge(s, still({0.06, 0, 5}), Criterion::SteadyError);
  EXPECT_EQ(v.outcome, Outcome::Fail);
  EXPECT_NEAR(v.value, 0.06, 1e-12);
  // Only the last 10 s count.
  EXPECT_EQ(judge(s, ramp({1, 0, 5}, {0, 0, 5}, 0, 19), Criterion::SteadyError).outcome, Outcome::Pass);
  EXPECT_EQ(judge(scenarioFrom(std::string(kHover) + "disturbances: {wind: {speed: 8}}\n"), still({0, 0, 5}),
                  Criterion::SteadyError).outcome,
            Outcome::NotApplicable);
  EXPECT_EQ(judge(scenarioFrom("duration: 12\nreference: {type: waypoints, points: [{t: 0, position: [0, 0, 5]}]}\n"),
                  still({0, 0, 5}), Criterion::SteadyError).outcome,
            Outcome::NotApplicable);
}

TEST(Criteria, DisabledCriteriaDoNotApply) {
  const sim::Scenario s = scenarioFrom(kHover);
  CriteriaSettings cs;
  cs.enabled[static_cast<std::size_t>(Criterion::SteadyError)] = false;
  const Verdicts v = evaluateRun(s, constructedRun(s, still({1, 0, 5})), limits(s), cs);
  EXPECT_EQ(at(v, Criterion::SteadyError).outcome, Outcome::NotApplicable);
  EXPECT_EQ(at(v, Criterion::Thrust).outcome, Outcome::Pass);
}

TEST(Feasibility, TimedMovesFiguresAndThrust) {
  const sim::Scenario timed = scenarioFrom(kTimed);
  const Feasibility f = feasibility(timed, limits(timed));
  EXPECT_TRUE(f.reference) << f.why;
  ASSERT_EQ(f.waypoints.size(), 3u);
  EXPECT_TRUE(f.waypoints[2]);
  // 10 m in 5 s: 3.8 s of bang-coast-bang at g*tan(0.3) and 4 m/s, plus a 2 s pendulum period.
  const sim::Scenario tight = scenarioFrom(
      "duration: 20\nreference: {type: waypoints, points: [{t: 0, position: [0, 0, 5]}, {t: 2, position: [0, 0, 5]},"
      " {t: 7, position: [10, 0, 5]}]}\n");
  EXPECT_FALSE(feasibility(tight, limits(tight)).reference);
  EXPECT_TRUE(feasibility(figure8(23), limits(figure8(23))).reference);
  EXPECT_FALSE(feasibility(figure8(22), limits(figure8(22))).reference);
  // Without the speed ramp the figure starts at full speed: an infinite acceleration.
  const sim::Scenario abrupt = scenarioFrom("duration: 70\nreference: {type: figure8, centre: [0, 0, 5], period: 30}\n");
  EXPECT_THAT(feasibility(abrupt, limits(abrupt)).why, HasSubstr("accelerates"));
  // 1.8 kg hovers on 38 N but cannot hold 0.3 rad of tilt. A told 2 kg is refused by the loader
  // (the vehicle's thrust capacity); a true 2.08 kg behind a told 1.6 kg cannot hover.
  const sim::Scenario heavy = scenarioFrom(std::string(kStep) + "payload_mass: 1.8\n");
  EXPECT_THAT(feasibility(heavy, limits(heavy)).why, HasSubstr("holding tilt_max"));
  const sim::Scenario heavier =
      scenarioFrom(std::string(kHover) + "payload_mass: 1.6\nplant: {payload_mass_scale: 1.3}\n");
  EXPECT_THAT(feasibility(heavier, limits(heavier)).why, HasSubstr("hover needs"));
  const sim::Scenario light = scenarioFrom(std::string(kHover) + "payload_mass: 1.8\n");
  EXPECT_TRUE(feasibility(light, limits(light)).reference);  // hovering needs no tilt
}

TEST(Criteria, ReferenceShapes) {
  EXPECT_TRUE(isStep(scenarioFrom(kStep)));
  EXPECT_TRUE(isStep(scenarioFrom(kPreviewStep)));
  EXPECT_FALSE(isStep(scenarioFrom(kTimed)));
  EXPECT_FALSE(isStep(scenarioFrom(kHover)));
  EXPECT_TRUE(isMove(scenarioFrom(kTimed)));
  EXPECT_FALSE(isMove(figure8(30)));
  EXPECT_EQ(firstMoveTime(scenarioFrom(kStep)), 0.0);
  EXPECT_EQ(firstMoveTime(scenarioFrom(kPreviewStep)), 2.0);
  EXPECT_EQ(firstMoveTime(scenarioFrom(kTimed)), 2.0);
  EXPECT_EQ(firstMoveTime(figure8(30)), 2.0);
  EXPECT_TRUE(std::isinf(firstMoveTime(scenarioFrom(kHover))));
}

}  // namespace
}  // namespace slung::sweep
