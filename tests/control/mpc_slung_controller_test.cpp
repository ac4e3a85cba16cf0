// SlungController (filter + generator + MPC) in closed loop on the nonlinear model, fed only the
// UAV's position and attitude; waypoint validation; ground-truth mode; no allocation per tick.
#include "slung/control/slung_controller.hpp"

#include "alloc_counter.hpp"
#include "test_vehicles.hpp"

#include "slung/model/dynamics.hpp"
#include "slung/model/helpers.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <vector>

namespace slung::control {
namespace {

namespace ix = model::ix;

SlungControllerSettings simSettings(bool truth = false) {
  SlungControllerSettings s;
  s.planner.mode = PlannerMode::Synchronous;
  s.mpc.horizon = 40;  // fast test; the rule gives T_d ≈ 125 ms
  s.mpc.time_limit = std::numeric_limits<double>::infinity();  // max_iterations bounds each solve
  s.generator.horizon = 150;
  s.use_ground_truth = truth;
  return s;
}

struct FlightLog {
  model::StateYaw x = model::StateYaw::Zero();
  double swing_peak = 0.0, swing_late = 0.0, est_err_late = 0.0;
  /// Largest |x_used − truth| over the ticks, in ground-truth mode (truth: the 12 states with the
  /// world-aligned tilt the MPC takes, which equals the body tilt at ψ = 0).
  double used_vs_truth = 0.0;
  /// Largest |x_used| swing angle over the ticks: the MPC did see a swinging load.
  double used_swing_peak = 0.0;
  int nonfinite = 0, not_ok = 0;
};

/// Flies the nonlinear plant (RK4, 2 ms) with the controller at 100 Hz for `duration` seconds.
FlightLog fly(SlungController& c, const model::VehicleParams& v, model::StateYaw x, double duration,
        double late_from) {
  const model::Dynamics plant(v);
  FlightLog r;
  const int n = static_cast<int>(std::lround(duration / 0.01));
  for (int i = 0; i < n; ++i) {
    const double t = 0.01 * i;
    if (c.wantsGroundTruth()) c.setGroundTruth(t, x);
    Measurement m;
    m.t = t;
    m.position = x.head<3>();
    m.attitude = Eigen::Vector3d(x(ix::PHI), x(ix::THETA), x(ix::PSI));
    const Output o = c.update(m);
    if (c.wantsGroundTruth() && std::abs(x(ix::PSI)) < 1e-9) {
      r.used_vs_truth = std::max(r.used_vs_truth, (c.lastTick().x_used - x.head<ix::N>()).cwiseAbs().maxCoeff());
      r.used_swing_peak = std::max(r.used_swing_peak, model::swing(c.lastTick().x_used));
    }
    const Command& cmd = o.command;
    if (!(std::isfinite(cmd.roll) && std::isfinite(cmd.pitch) && std::isfinite(cmd.thrust) &&
          std::isfinite(cmd.yaw)))
      ++r.nonfinite;
    if (i > 0 && o.status != Status::Ok) ++r.not_ok;
    const model::InputYaw u(cmd.pitch, cmd.roll, cmd.thrust, cmd.yaw);
    for (int j = 0; j < 5; ++j) plant.step(x, u, 0.002);
    const double sw = model::swing(x(ix::PHI_L), x(ix::THETA_L));
    r.swing_peak = std::max(r.swing_peak, sw);
    if (t >= late_from) {
      r.swing_late = std::max(r.swing_late, sw);
      const Eigen::Vector2d e = c.estimator().payloadAngles() -
                                Eigen::Vector2d(x(ix::PHI_L), x(ix::THETA_L));
      r.est_err_late = std::max(r.est_err_late, e.norm());
    }
  }
  r.x = x;
  return r;
}

TEST(SlungController, StepWithFilterAndGeneratorReachesTargetSwingDamped) {
  const model::VehicleParams v;
  SlungController c(v, simSettings());
  const std::vector<Waypoint> wps = {{1.0, Eigen::Vector3d(4, -2, 2), 0.5}};
  ASSERT_TRUE(c.setWaypoints(wps)) << c.lastError();
  model::StateYaw x = model::StateYaw::Zero();
  x(ix::Z) = 2.0;
  const FlightLog r = fly(c, v, x, 14.0, 11.0);
  EXPECT_EQ(r.nonfinite, 0);
  EXPECT_EQ(r.not_ok, 0);
  EXPECT_LT((r.x.head<3>() - Eigen::Vector3d(4, -2, 2)).norm(), 0.05);
  EXPECT_NEAR(r.x(ix::PSI), 0.5, 0.01);
  EXPECT_GT(r.swing_peak, 0.01);
  EXPECT_LT(r.swing_late, 0.01);
  EXPECT_LT(r.est_err_late, 0.01);
  EXPECT_TRUE(c.lastTick().has_plan);
}

// The same flight on the other vehicle (test_vehicles.hpp: 1.7 kg + 0.8 kg on 2.3 m): filter,
// generator and MPC are all told that vehicle and the plant is its nonlinear model, so a wrong
// factor of l or of a mass anywhere in the stack shows as swing or as a missed target. The step
// takes longer on the longer cable (T_l 3.0 s instead of 2.0 s): the late window starts later.
TEST(SlungController, StepOnAnotherVehicleReachesTargetSwingDamped) {
  const model::VehicleParams v = test::otherVehicle();
  SlungController c(v, simSettings());
  const std::vector<Waypoint> wps = {{1.0, Eigen::Vector3d(4, -2, 2), 0.5}};
  ASSERT_TRUE(c.setWaypoints(wps)) << c.lastError();
  model::StateYaw x = model::StateYaw::Zero();
  x(ix::Z) = 2.0;
  const FlightLog r = fly(c, v, x, 18.0, 15.0);
  std::printf("other vehicle: final error %.4f m, swing peak %.3f late %.4f rad, estimate error late %.4f rad\n",
              (r.x.head<3>() - Eigen::Vector3d(4, -2, 2)).norm(), r.swing_peak, r.swing_late, r.est_err_late);
  EXPECT_EQ(r.nonfinite, 0);
  EXPECT_EQ(r.not_ok, 0);
  EXPECT_LT((r.x.head<3>() - Eigen::Vector3d(4, -2, 2)).norm(), 0.05);
  EXPECT_NEAR(r.x(ix::PSI), 0.5, 0.01);
  EXPECT_GT(r.swing_peak, 0.01);
  EXPECT_LT(r.swing_late, 0.01);
  EXPECT_LT(r.est_err_late, 0.01);
}

TEST(SlungController, GroundTruthModeFliesOnTheTruth) {
  const model::VehicleParams v;
  SlungController c(v, simSettings(true));
  ASSERT_TRUE(c.wantsGroundTruth());
  const std::vector<Waypoint> wps = {{0.5, Eigen::Vector3d(-3, 1, 1), 0.0}};
  ASSERT_TRUE(c.setWaypoints(wps));
  model::StateYaw x = model::StateYaw::Zero();
  x(ix::Z) = 1.0;
  x(ix::DTHETA_L) = 0.5;  // the load already swings
  const FlightLog r = fly(c, v, x, 12.0, 10.0);
  EXPECT_EQ(r.nonfinite, 0);
  EXPECT_LT((r.x.head<3>() - Eigen::Vector3d(-3, 1, 1)).norm(), 0.05);
  EXPECT_LT(r.swing_late, 0.01);
  // The state the MPC got, on every tick, is the truth handed over before it (world-aligned
  // tilt at ψ = 0 equals the body tilt; ψ stays 0 here): any estimate, even a good one, differs
  // by more than rounding — and the load did swing, so a near-zero state would not pass either.
  EXPECT_LT(r.used_vs_truth, 1e-12);
  EXPECT_GT(r.used_swing_peak, 0.05);
}

TEST(SlungController, BadWaypointsRejectedWithReason) {
  const model::VehicleParams v;
  SlungController c(v, simSettings());
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const std::vector<Waypoint> with_nan = {{1.0, Eigen::Vector3d(nan, 0, 1), 0.0}};
  EXPECT_FALSE(c.setWaypoints(with_nan));
  EXPECT_FALSE(c.lastError().empty());
  const std::vector<Waypoint> backwards = {{2.0, Eigen::Vector3d(1, 0, 1), 0.0},
                                           {1.0, Eigen::Vector3d(2, 0, 1), 0.0}};
  EXPECT_FALSE(c.setWaypoints(backwards));
  EXPECT_FALSE(c.lastError().empty());
  // Still flies (holds) after the rejections, and an unreachable waypoint is re-timed, not fatal.
  const std::vector<Waypoint> far = {{0.2, Eigen::Vector3d(30, 0, 1), 0.0}};
  EXPECT_TRUE(c.setWaypoints(far)) << c.lastError();
  model::StateYaw x = model::StateYaw::Zero();
  x(ix::Z) = 1.0;
  const FlightLog r = fly(c, v, x, 2.0, 1.0);
  EXPECT_EQ(r.nonfinite, 0);
  EXPECT_GT(r.x(ix::X), 0.05);  // on its way
}

TEST(SlungController, TickAllocatesNothingAndBadMeasurementIsReported) {
  const model::VehicleParams v;
  SlungController c(v, simSettings());
  const std::vector<Waypoint> wps = {{0.5, Eigen::Vector3d(1, 0, 1), 0.0}};
  ASSERT_TRUE(c.setWaypoints(wps));
  Measurement m;
  m.position = Eigen::Vector3d(0, 0, 1);
  for (int i = 0; i < 5; ++i) {
    m.t = 0.01 * i;
    c.update(m);
  }
  test::AllocationScope scope;
  Status st = Status::Ok;
  for (int i = 5; i < 60; ++i) {  // the plan is computed inside (synchronous mode)
    m.t = 0.01 * i;
    if (i == 40) m.position(0) = std::numeric_limits<double>::quiet_NaN();
    if (i == 41) m.position(0) = 0.0;
    const Output o = c.update(m);
    if (i == 40) st = o.status;
  }
  EXPECT_EQ(scope.count(), 0u);
  EXPECT_EQ(st, Status::BadMeasurement);
}

TEST(SlungController, PlanTimeReportedOnTheTicksAPlanIsAdopted) {
  const model::VehicleParams v;
  SlungControllerSettings s = simSettings();
  s.planner.replan_period = 0.5;
  s.planner.latency = 0.03;  // a plan becomes visible 3 ticks after it was computed
  SlungController c(v, s);
  const std::vector<Waypoint> wps = {{0.5, Eigen::Vector3d(1, 0, 1), 0.0}};
  ASSERT_TRUE(c.setWaypoints(wps));
  Measurement m;
  m.position = Eigen::Vector3d(0, 0, 1);
  std::vector<int> adopted;
  for (int i = 0; i < 160; ++i) {
    m.t = 0.01 * i;
    const Output o = c.update(m);
    ASSERT_GE(o.plan_solve_time_ms, 0.0);
    if (o.plan_solve_time_ms > 0.0) {
      adopted.push_back(i);
      // The figure is the adopted plan's own plan() wall time.
      EXPECT_DOUBLE_EQ(o.plan_solve_time_ms, c.planner().currentInfo().plan_time * 1e3);
    }
  }
  // Requested at the first tick with a ready filter (tick 0), then every 0.5 s; each visible
  // 30 ms later: ticks 3, 53, 103, 153 — once each, never on the ticks in between.
  EXPECT_EQ(adopted, (std::vector<int>{3, 53, 103, 153}));
}

TEST(SlungController, RecedingReplanStartsFromThePlanWhileTrackingItElseFromTheEstimate) {
  const model::VehicleParams v;
  for (const double radius : {0.3, 0.0}) {
    SlungControllerSettings s = simSettings();
    s.planner.replan_period = 0.5;
    s.replan_from_plan_radius = radius;
    SlungController c(v, s);
    // 1 m in 4 s: the timed path has moved about 1 cm by 0.5 s, within the radius.
    const std::vector<Waypoint> wps = {{4.0, Eigen::Vector3d(1, 0, 1), 0.0}};
    ASSERT_TRUE(c.setWaypoints(wps));
    Measurement m;
    m.position = Eigen::Vector3d(0, 0, 1);  // the vehicle stays put: a little off the plan at 0.5 s
    model::State on_plan = model::State::Zero();
    for (int i = 0; i <= 50; ++i) {
      m.t = 0.01 * i;
      if (i == 50) {  // re-plan tick: the plan in use, sampled now
        model::Input u;
        double yaw = 0.0;
        c.planner().current().sample(m.t, on_plan, u, yaw);
      }
      c.update(m);
    }
    const model::State& knot0 = c.planner().current().x[0];
    ASSERT_DOUBLE_EQ(c.planner().current().t0, 0.5);
    if (radius > 0.0) {
      EXPECT_LT((knot0 - on_plan).norm(), 1e-9) << "re-plan should start on the plan";
    } else {
      EXPECT_LT((knot0.head<3>() - c.lastTick().x_used.head<3>()).norm(), 1e-9) << "from x̂";
      EXPECT_GT((knot0 - on_plan).head<3>().norm(), 1e-3);
    }
  }
}

// The swing gate: a swing 0.15 rad off the plan's is within what the filter's estimate is off
// by in gusts (a re-plan from it moved a reached target's reference by 0.4 m to damp a swing that
// was not there); 0.25 rad is a knock the plan must start from.
TEST(SlungController, ARecedingReplanLeavesThePlanOnlyForASwingBeyondTheGate) {
  const model::VehicleParams v;
  for (const double swing : {0.15, 0.25}) {
    SCOPED_TRACE(swing);
    SlungControllerSettings s = simSettings();
    s.planner.replan_period = 0.5;
    s.use_ground_truth = true;
    ASSERT_DOUBLE_EQ(s.replan_from_plan_swing, 0.2);
    SlungController c(v, s);
    const std::vector<Waypoint> wps = {{0.0, Eigen::Vector3d(0, 0, 1), 0.0}};
    ASSERT_TRUE(c.setWaypoints(wps));
    Measurement m;
    m.position = Eigen::Vector3d(0, 0, 1);
    model::StateYaw x = model::StateYaw::Zero();
    x(ix::Z) = 1.0;
    for (int i = 0; i <= 50; ++i) {
      m.t = 0.01 * i;
      if (i == 50) x(ix::THETA_L) = swing;  // at the re-plan tick
      c.setGroundTruth(m.t, x);
      c.update(m);
    }
    ASSERT_DOUBLE_EQ(c.planner().current().t0, 0.5);
    const double planned = c.planner().current().x[0](ix::THETA_L);
    if (swing < 0.2) {
      EXPECT_NEAR(planned, 0.0, 1e-6) << "the plan's own hanging payload";
    } else {
      EXPECT_NEAR(planned, swing, 1e-9) << "the swing seen";
    }
  }
}

// A vehicle leaning into the wind at rest (or flying on an attitude offset): the filter's force
// prior holds that tilt, and the generator, whose model has no disturbance, must start from the
// tilt that accelerates the vehicle — none — else its first plan steers against an acceleration
// of g·0.05 that is not there, and the MPC follows it before the target has moved.
TEST(SlungController, TheFirstPlanStartsWithoutTheTiltThatHoldsTheEstimatedForce) {
  const model::VehicleParams v;
  for (const bool dhat : {true, false}) {
    SCOPED_TRACE(dhat);
    SlungControllerSettings s = simSettings();
    s.mpc.use_disturbance = dhat;
    SlungController c(v, s);
    const std::vector<Waypoint> wps = {{2.0, Eigen::Vector3d(0, 0, 1), 0.0}};
    ASSERT_TRUE(c.setWaypoints(wps));
    Measurement m;
    m.position = Eigen::Vector3d(0, 0, 1);
    m.attitude = Eigen::Vector3d(0.03, -0.05, 0.0);  // roll, pitch, yaw: leaning, at rest
    for (int i = 0; i < 3; ++i) {
      m.t = 0.01 * i;
      c.update(m);
    }
    ASSERT_FALSE(c.planner().current().empty());
    const model::State& knot0 = c.planner().current().x[0];
    EXPECT_NEAR(c.lastTick().x_used(ix::THETA), -0.05, 0.01);  // the MPC sees the lean
    if (dhat) {
      EXPECT_NEAR(knot0(ix::THETA), 0.0, 0.005);
      EXPECT_NEAR(knot0(ix::PHI), 0.0, 0.005);
    } else {  // the plain MPC has no force estimate to hold the lean: the plan keeps it
      EXPECT_NEAR(knot0(ix::THETA), -0.05, 0.01);
      EXPECT_NEAR(knot0(ix::PHI), 0.03, 0.01);
    }
  }
}

}  // namespace
}  // namespace slung::control
