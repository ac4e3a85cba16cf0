// Trajectory generator (thesis 5.3, 6.3) and its planner wrapper: arrival, soft limits on a 30 m
// step, sway-free end, dynamic consistency, preview, the knots' phase, bad waypoints, re-timing, solver failure,
// warm start without allocation, deterministic and threaded hand-over.
#include "slung/control/trajectory_generator.hpp"
#include "slung/control/trajectory_planner.hpp"
#include "slung/model/discretization.hpp"
#include "slung/model/dynamics.hpp"
#include "slung/model/helpers.hpp"
#include "slung/model/linearization.hpp"

#include <alloc_counter.hpp>
#include <test_vehicles.hpp>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <thread>
#include <vector>

namespace {

using namespace slung;
using control::PlanStatus;
using control::TrajectoryGenerator;
using control::TrajectoryGeneratorSettings;
using control::Waypoint;
namespace ix = model::ix;
namespace iu = model::iu;

model::State hoverAt(const Eigen::Vector3d& p) {
  model::State x = model::State::Zero();
  x.head<3>() = p;
  return x;
}

struct Peaks {
  double swing = 0, tilt = 0, tilt_cmd = 0, speed = 0;
};
Peaks peaks(const control::ReferenceTrajectory& tr) {
  Peaks p;
  for (int k = 0; k < tr.count; ++k) {
    const auto& x = tr.x[k];
    p.swing = std::max(p.swing, model::swing(x));
    p.tilt = std::max({p.tilt, std::abs(x(ix::THETA)), std::abs(x(ix::PHI))});
    p.tilt_cmd = std::max({p.tilt_cmd, std::abs(tr.u[k](iu::THETA_D)), std::abs(tr.u[k](iu::PHI_D))});
    p.speed = std::max({p.speed, std::abs(x(ix::VX)), std::abs(x(ix::VY))});
  }
  return p;
}

Eigen::Vector3d positionAt(const control::ReferenceTrajectory& tr, double t) {
  model::State x;
  model::Input u;
  double yaw;
  EXPECT_TRUE(tr.sample(t, x, u, yaw));
  return x.head<3>();
}

const Eigen::Vector3d kStart(0, 0, 2);

TEST(TrajectoryGenerator, ShortStepReachesTargetAndEndsAtRest) {
  TrajectoryGenerator tg(model::VehicleParams{});
  const std::vector<Waypoint> wps = {{0.0, {2, 0, 2}, 0.0}};
  ASSERT_TRUE(tg.setWaypoints(wps, 0.0)) << tg.lastError();
  const auto info = tg.plan(0.0, hoverAt(kStart));
  ASSERT_TRUE(info.ok()) << control::toString(info.status) << " " << qp::toString(info.solver_status);
  // A step due now cannot be met: re-timed to the rest-to-rest time plus settling.
  EXPECT_EQ(info.retimed, 1);
  const double ta = tg.arrivalTimes()[0];
  EXPECT_GT(ta, 1.5);
  EXPECT_LT(ta, 5.0);
  EXPECT_LT((positionAt(tg.trajectory(), ta) - wps[0].position).norm(), 0.1);
  const auto& tr = tg.trajectory();
  const auto& xe = tr.x[tr.count - 1];
  EXPECT_LT((xe.head<3>() - wps[0].position).norm(), 1e-3);
  EXPECT_LT(xe.segment<5>(ix::VX).norm(), 1e-3);  // velocities and cable rates
  EXPECT_LT(model::swing(xe), 1e-3);
  // Plan starts at x0 and at t.
  EXPECT_DOUBLE_EQ(tr.t0, 0.0);
  EXPECT_LT((tr.x[0] - hoverAt(kStart)).norm(), 1e-9);
}

TEST(TrajectoryGenerator, PreviewLowersPeakSwingAndTilt) {
  // Thesis 6.3: the same 2 m step, at once vs announced 7.5 s ahead.
  TrajectoryGenerator now(model::VehicleParams{}), ahead(model::VehicleParams{});
  ASSERT_TRUE(now.setWaypoints(std::vector<Waypoint>{{0.0, {2, 0, 2}, 0.0}}, 0.0));
  ASSERT_TRUE(ahead.setWaypoints(std::vector<Waypoint>{{0.0, kStart, 0.0}, {7.5, {2, 0, 2}, 0.0}}, 0.0));
  ASSERT_TRUE(now.plan(0.0, hoverAt(kStart)).ok());
  const auto info = ahead.plan(0.0, hoverAt(kStart));
  ASSERT_TRUE(info.ok());
  EXPECT_EQ(info.retimed, 0);  // 7.5 s is enough
  const Peaks a = peaks(now.trajectory()), b = peaks(ahead.trajectory());
  EXPECT_LT(b.swing, 0.6 * a.swing) << "preview " << b.swing << " vs none " << a.swing;
  EXPECT_LT(b.tilt, a.tilt);
  // With preview the plan is on time: issue 11's criterion is a waypoint whose time is
  // feasible reached (within the 0.1 m settle band of sim/metrics.hpp) within 0.5 s of it. A
  // waypoint is where the UAV should be at its time, so the plan moves all along the 7.5 s.
  double reached = -1.0;
  for (double t = 0.0; t < 12.0 && reached < 0.0; t += 0.01)
    if ((positionAt(ahead.trajectory(), t) - Eigen::Vector3d(2, 0, 2)).norm() < 0.1) reached = t;
  std::printf("preview: %.3f m from the target at 7.5 s, in the 0.1 m band from %.2f s\n",
              (positionAt(ahead.trajectory(), 7.5) - Eigen::Vector3d(2, 0, 2)).norm(), reached);
  ASSERT_GT(reached, 0.0) << "never within 0.1 m of the target";
  // Not late (a smooth rest-to-rest approach enters the 0.1 m band before its time: 2 m over
  // 7.5 s decelerates gently), and there at 7.5 s.
  EXPECT_LT(reached - 7.5, 0.5);
  EXPECT_LT((positionAt(ahead.trajectory(), 7.5) - Eigen::Vector3d(2, 0, 2)).norm(), 0.1);
  EXPECT_LT((positionAt(ahead.trajectory(), 8.5) - Eigen::Vector3d(2, 0, 2)).norm(), 0.05);
  EXPECT_GT(positionAt(ahead.trajectory(), 3.75).x(), 0.5);
  EXPECT_LT(positionAt(ahead.trajectory(), 3.75).x(), 1.5);
  // Monotone: no backing off before the move, no overshoot beyond 2 cm at the end.
  const auto& tr = ahead.trajectory();
  for (int k = 1; k < tr.count; ++k) {
    EXPECT_GE(tr.x[k](ix::X), tr.x[k - 1](ix::X) - 0.005) << "t = " << tr.t0 + k * tr.dt;
    EXPECT_LT(tr.x[k](ix::X), 2.02) << "t = " << tr.t0 + k * tr.dt;
  }
}

/// A figure-8 announced 2 s ahead, as the sim writes it: the centre (0, 0, 5) at 0 and 2 s, then
/// a knot every 0.1 s of the 10 x 5 m figure (period [s]) with a 3 s speed ramp, for `knots`
/// (`start`: when the figure starts instead of 2 s [s]).
std::vector<Waypoint> announcedFigure8(double period = 15.5, int knots = 80, double start = 2.0) {
  std::vector<Waypoint> wps{{0.0, {0, 0, 5}, 0.0}};
  const double ramp = 3.0, w = 2.0 * M_PI / period;
  for (int k = 0; k <= knots; ++k) {
    const double tau = 0.1 * k;
    const double s = tau < ramp ? 0.5 * tau - ramp / (2.0 * M_PI) * std::sin(M_PI * tau / ramp) : tau - 0.5 * ramp;
    wps.push_back({start + tau, {10.0 * std::sin(w * s), 5.0 * std::sin(2.0 * w * s), 5.0}, 0.0});
  }
  return wps;
}

// A figure-8 announced 2 s ahead (the sim's form: the centre at 0 and 2 s, then a knot every
// 0.1 s of the 10 x 5 m figure with a 3 s speed ramp), on a 2.8 m cable. The plan holds: before
// the reference moves the UAV stays within centimetres and the payload hangs still, and the tilt
// commands do not bang from knot to knot. Without hold_weight, tilt_rate_weight and arrival_ramp
// the same plan pre-swings the long cable to meet the figure's first acceleration (measured:
// 0.10 rad, 0.7 m, commands ±0.6 rad knot to knot), which the test checks too: the settings are
// what holds it.
TEST(TrajectoryGenerator, AHoldBeforeAnAnnouncedMoveIsHeld) {
  model::VehicleParams vp;
  vp.cable_length = 2.76;
  vp.payload_mass = 0.48;
  const std::vector<Waypoint> wps = announcedFigure8();
  struct Before {
    double swing = 0, offset = 0, command_step = 0;
  };
  const auto before = [&](double hold, double rate, double ramp) {
    TrajectoryGeneratorSettings s;
    s.hold_weight = hold;
    s.tilt_rate_weight = rate;
    s.arrival_ramp = ramp;
    TrajectoryGenerator tg(vp, s);
    EXPECT_TRUE(tg.setWaypoints(wps, 0.0));
    EXPECT_TRUE(tg.plan(0.0, hoverAt({0, 0, 5})).ok());
    const auto& tr = tg.trajectory();
    Before b;
    for (int k = 0; k < tr.count && tr.t0 + k * tr.dt < 1.95; ++k) {
      b.swing = std::max(b.swing, model::swing(tr.x[k]));
      b.offset = std::max(b.offset, (tr.x[k].head<3>() - Eigen::Vector3d(0, 0, 5)).norm());
      if (k > 0) b.command_step = std::max(b.command_step, (tr.u[k] - tr.u[k - 1]).head<2>().cwiseAbs().maxCoeff());
    }
    return b;
  };
  const TrajectoryGeneratorSettings defaults;
  const Before held = before(defaults.hold_weight, defaults.tilt_rate_weight, defaults.arrival_ramp);
  const Before free = before(0.0, 0.0, 0.0);
  std::printf("before the move: swing %.3f / %.3f rad, offset %.3f / %.3f m, command step %.3f / %.3f rad (held / free)\n",
              held.swing, free.swing, held.offset, free.offset, held.command_step, free.command_step);
  EXPECT_LT(held.swing, 0.05);  // the quiet-start criterion's 0.05 rad (docs/sweep.md)
  EXPECT_LT(held.offset, 0.15);
  EXPECT_LT(held.command_step, 0.3);
  EXPECT_GT(free.swing, 0.1);
  EXPECT_GT(free.command_step, 0.4);
}

// The same figure entered from the hold, slow (period 28 s) on a 2.6 m cable: its 3 s speed ramp
// asks for more acceleration than the figure itself, a quasi-static swing atan(|a|/g) of about
// 0.16 rad. The payload cannot lean into the moving path at once, so the plan lags it at first;
// with full arrival costs on the first waypoints it then catches up with more acceleration than
// the path asks and swings the payload 37 % beyond the demand (arrival_ramp 0: 0.224 rad). The
// entry ramp of the arrival costs makes the lag up over the entry: 20 % (0.197 rad), at a mean
// distance to the path over the entry of 0.19 m against 0.10 m (arrival_ramp 10: 0.25 m).
TEST(TrajectoryGenerator, AFigureEnteredFromAHoldSwingsNoMoreThanItAsks) {
  model::VehicleParams vp;
  vp.cable_length = 2.6;
  vp.payload_mass = 0.6;
  struct Entry {
    double swing = 0, error = 0;  // peak plan swing [rad], mean distance to the path [m]
  };
  // Plans wps from hover at `from`, moving at vx [m/s]; the entry is the 2.5 s after t_move.
  const auto entry = [&](const std::vector<Waypoint>& wps, double t_move, double ramp,
                         const Eigen::Vector3d& from, double vx = 0.0) {
    TrajectoryGeneratorSettings s;
    s.arrival_ramp = ramp;
    TrajectoryGenerator tg(vp, s);
    EXPECT_TRUE(tg.setWaypoints(wps, 0.0));
    model::State x0 = hoverAt(from);
    x0(ix::VX) = vx;
    EXPECT_TRUE(tg.plan(0.0, x0).ok());
    const auto& tr = tg.trajectory();
    Entry e;
    int n = 0;
    for (const Waypoint& w : wps) {  // the knots fall on the waypoints (both every 0.1 s)
      if (w.t < t_move || w.t >= t_move + 2.5) continue;
      e.swing = std::max(e.swing, model::swing(tr.x[static_cast<std::size_t>(std::lround(w.t / tr.dt))]));
      e.error += (positionAt(tr, w.t) - w.position).norm();
      ++n;
    }
    e.error /= std::max(n, 1);
    return std::pair{e, tg.trajectory()};
  };
  const std::vector<Waypoint> wps = announcedFigure8(28.0, 240);
  double demand = 0.0;  // the path's own quasi-static swing over the entry
  for (std::size_t i = 2; i + 1 < wps.size() && wps[i].t < 4.5; ++i) {
    const Eigen::Vector3d a = (wps[i + 1].position - 2.0 * wps[i].position + wps[i - 1].position) / (0.1 * 0.1);
    demand = std::max(demand, std::atan(a.head<2>().norm() / vp.gravity));
  }
  const double dflt = TrajectoryGeneratorSettings{}.arrival_ramp;
  const Entry ramped = entry(wps, 2.0, dflt, {0, 0, 5}).first, full = entry(wps, 2.0, 0.0, {0, 0, 5}).first;
  std::printf("entry: the path asks %.3f rad; the plan swings %.3f rad, %.3f m off the path (arrival_ramp 0: %.3f rad, %.3f m)\n",
              demand, ramped.swing, ramped.error, full.swing, full.error);
  EXPECT_GT(demand, 0.14);
  EXPECT_LT(ramped.swing, 1.25 * demand);
  EXPECT_LT(ramped.swing, full.swing - 0.02);
  EXPECT_GT(full.swing, 1.3 * demand);
  EXPECT_LT(ramped.error, 0.22);  // the price: the lag, bounded

  // After a 1 m move and a hold, the figure is entered from rest again: ramped as well.
  std::vector<Waypoint> later{{0.0, {-1, 0, 5}, 0.0}, {3.0, {0, 0, 5}, 0.0}};
  const std::vector<Waypoint> fig = announcedFigure8(28.0, 200, 6.0);
  later.insert(later.end(), fig.begin() + 1, fig.end());
  const Entry later_ramped = entry(later, 6.0, dflt, {-1, 0, 5}).first, later_full = entry(later, 6.0, 0.0, {-1, 0, 5}).first;
  std::printf("entered after a move and a hold: %.3f rad (arrival_ramp 0: %.3f)\n", later_ramped.swing, later_full.swing);
  EXPECT_LT(later_ramped.swing, later_full.swing - 0.02);

  // Kept at full cost, so the plan is the same as without the ramp: a vehicle already flying
  // when the waypoints arrive (here 1 m/s), and a timed path whose waypoints are seconds apart.
  const auto same = [](const control::ReferenceTrajectory& a, const control::ReferenceTrajectory& b) {
    ASSERT_EQ(a.count, b.count);
    for (int k = 0; k < a.count; ++k) EXPECT_EQ(a.x[k], b.x[k]) << k;
  };
  same(entry(wps, 2.0, dflt, {0, 0, 5}, 1.0).second, entry(wps, 2.0, 0.0, {0, 0, 5}, 1.0).second);
  const std::vector<Waypoint> timed{{0.0, {0, 0, 5}, 0.0}, {2.0, {0, 0, 5}, 0.0}, {4.5, {4, 0, 5}, 0.0},
                                    {7.0, {8, 3, 5}, 0.0}, {10.0, {12, 3, 5}, 0.0}};
  same(entry(timed, 2.0, dflt, {0, 0, 5}).second, entry(timed, 2.0, 0.0, {0, 0, 5}).second);

  for (const double bad : {-0.5, 10.5, std::numeric_limits<double>::quiet_NaN()}) {
    TrajectoryGeneratorSettings s;
    s.arrival_ramp = bad;
    const FieldErrors errors = control::validate(s);
    ASSERT_EQ(errors.size(), 1u) << bad;
    EXPECT_EQ(errors[0].field, "arrival_ramp");
    EXPECT_NE(errors[0].message.find("in [0, 10]"), std::string::npos) << errors[0].message;
  }
}

TEST(TrajectoryGenerator, AStartMillimetresOffTheFirstWaypointIsAHold) {
  // A vehicle hovering at its first waypoint, as a 1 cm position fix sees it: a few millimetres
  // off. The same figure-8 announced 2 s ahead as above, on a 2.76 m cable.
  model::VehicleParams vp;
  vp.cable_length = 2.76;
  vp.payload_mass = 0.48;
  const std::vector<Waypoint> wps = announcedFigure8();
  struct Start {
    double swing = 0, delay = 0;
  };
  const auto plan = [&](double radius, const Eigen::Vector3d& from) {
    TrajectoryGeneratorSettings s;
    s.start_radius = radius;
    TrajectoryGenerator tg(vp, s);
    EXPECT_TRUE(tg.setWaypoints(wps, 0.0));
    const control::PlanInfo info = tg.plan(0.0, hoverAt(from));
    EXPECT_TRUE(info.ok());
    const auto& tr = tg.trajectory();
    Start r;
    r.delay = info.max_delay;
    for (int k = 0; k < tr.count && tr.t0 + k * tr.dt < 1.95; ++k) r.swing = std::max(r.swing, model::swing(tr.x[k]));
    return r;
  };
  const Eigen::Vector3d off(0.004, -0.003, 4.998);
  const double radius = TrajectoryGeneratorSettings{}.start_radius;
  const Start exact = plan(radius, {0, 0, 5}), near = plan(radius, off), strict = plan(0.0, off);
  std::printf("swing before the move %.3f / %.3f / %.3f rad, latest arrival %.2f / %.2f / %.2f s late "
              "(exact start / %.0f cm radius / none)\n",
              exact.swing, near.swing, strict.swing, exact.delay, near.delay, strict.delay, radius * 100.0);
  EXPECT_LT(near.swing, 0.05);                    // held, as from the waypoint itself
  EXPECT_NEAR(near.delay, exact.delay, 1e-9);     // and on the same schedule
  EXPECT_GT(strict.swing, 10.0 * near.swing);     // a millimetre leg: a transfer, not a hold
  EXPECT_GT(strict.delay, exact.delay + 0.5);     // re-timed by most of a pendulum period
  TrajectoryGeneratorSettings bad;
  bad.start_radius = -0.1;
  EXPECT_FALSE(control::validate(bad).empty());
}

// Where the waypoints fall between the plan's knots must not move the plan: the sim's figure-8
// has a knot every 0.1 s and is planned on 0.2 s steps (its long horizon), and the controller
// re-plans every second from the plan's own state, at a phase set by when the filter was ready.
// Re-planned at whole seconds or 0.05, 0.1, 0.15 s later, the plan follows the figure equally
// well. Two things made it depend on that phase (measured, mean distance to the figure at phases
// 0 and 0.05 s: 0.148 and 0.062 m; with only one of the two fixed 0.046 / 0.066 and 0.151 /
// 0.036 m): each waypoint's arrival cost on its nearest knot, aimed at the waypoint itself,
// pulled the plan up to dt/2 early or late; and the path's acceleration by central differences
// over ±0.05 s doubled on a knot at a waypoint and vanished on one between two.
TEST(TrajectoryGenerator, TheKnotsPhaseDoesNotShiftThePlan) {
  model::VehicleParams vp;  // the thesis's 0.5 kg on 1 m
  const std::vector<Waypoint> wps = announcedFigure8();
  const auto target = [&](double t) {
    const auto it = std::lower_bound(wps.begin(), wps.end(), t, [](const Waypoint& w, double v) { return w.t < v; });
    if (it == wps.begin()) return wps.front().position;
    if (it == wps.end()) return wps.back().position;
    const double a = (t - std::prev(it)->t) / (it->t - std::prev(it)->t);
    return Eigen::Vector3d(std::prev(it)->position + a * (it->position - std::prev(it)->position));
  };
  const auto follow = [&](double phase) {
    TrajectoryGeneratorSettings s;
    s.step = 0.2;
    TrajectoryGenerator tg(vp, s);
    EXPECT_TRUE(tg.setWaypoints(wps, 0.0));
    EXPECT_TRUE(tg.plan(0.0, hoverAt({0, 0, 5})).ok());
    for (int i = 1; i <= 6; ++i) {  // receding re-plans from the plan's own state
      const double t = i + phase;
      model::State x;
      model::Input u;
      double yaw;
      EXPECT_TRUE(tg.trajectory().sample(t, x, u, yaw));
      EXPECT_TRUE(tg.plan(t, x).ok());
    }
    // The last plan over the figure's next 3 s (before its end at 10 s).
    double sum = 0.0;
    int n = 0;
    for (double t = 6.0 + phase; t < 9.0; t += 0.01, ++n) sum += (positionAt(tg.trajectory(), t) - target(t)).norm();
    return sum / n;
  };
  const double on_grid = follow(0.0);
  EXPECT_LT(on_grid, 0.05);
  for (double phase : {0.05, 0.1, 0.15}) {
    const double off_grid = follow(phase);
    std::printf("mean distance of the plan to the figure: %.3f m re-planned at whole seconds, %.3f m %.2f s later\n",
                on_grid, off_grid, phase);
    EXPECT_NEAR(off_grid, on_grid, 0.005) << "phase " << phase << " s";
  }
}

TEST(TrajectoryGenerator, ThirtyMetreStepRespectsSoftLimitsAndIsSwayFree) {
  TrajectoryGenerator tg(model::VehicleParams{});
  ASSERT_TRUE(tg.setWaypoints(std::vector<Waypoint>{{0.0, {30, 0, 2}, 0.0}}, 0.0));
  const auto info = tg.plan(0.0, hoverAt(kStart));
  ASSERT_TRUE(info.ok()) << qp::toString(info.solver_status);
  const Peaks p = peaks(tg.trajectory());
  EXPECT_GT(p.speed, 3.9);    // the speed limit is active...
  EXPECT_LT(p.speed, 4.02);   // ...and held (exact penalty)
  EXPECT_LT(p.tilt, 0.302);
  EXPECT_LT(p.tilt_cmd, 0.302);
  EXPECT_LT(p.swing, 0.302);  // the load hangs along the thrust axis at most
  const double ta = tg.arrivalTimes()[0];
  EXPECT_GT(ta, 30.0 / 4.0);
  EXPECT_LT((positionAt(tg.trajectory(), ta + 1.0) - Eigen::Vector3d(30, 0, 2)).norm(), 0.15);
  // Sway-free: after arrival the load is at rest, no residual swing.
  const auto& tr = tg.trajectory();
  double late_swing = 0.0;
  for (int k = 0; k < tr.count; ++k)
    if (tr.t0 + k * tr.dt > ta + 2.0) late_swing = std::max(late_swing, model::swing(tr.x[k]));
  EXPECT_LT(late_swing, 0.02);
}

TEST(TrajectoryGenerator, PlanIsDynamicallyConsistent) {
  // Simulating the model module's discrete hover model from x_ref[0] with u_ff reproduces
  // x_ref, on the thesis's vehicle and on the other one (test_vehicles.hpp).
  for (const model::VehicleParams& vp : {model::VehicleParams{}, test::otherVehicle()}) {
    SCOPED_TRACE(vp.cable_length);
    TrajectoryGenerator tg(vp);
    ASSERT_TRUE(tg.setWaypoints(std::vector<Waypoint>{{0.5, {3, -2, 3}, 0.0}}, 0.0));
    ASSERT_TRUE(tg.plan(0.0, hoverAt(kStart)).ok());
    const auto& tr = tg.trajectory();
    const auto d = model::discretize(model::hoverLinearization(vp), tr.dt);
    model::State x = tr.x[0];
    double err = 0.0;
    for (int k = 0; k + 1 < tr.count; ++k) {
      x = d.A * x + d.B * tr.u[k] + d.c;
      err = std::max(err, (x - tr.x[k + 1]).cwiseAbs().maxCoeff());
    }
    EXPECT_LT(err, 1e-5);
    // Thrust within its hard limits, and about hover at the end.
    for (int k = 0; k < tr.count; ++k) {
      EXPECT_GE(tr.u[k](iu::F), 0.5 * vp.hoverThrust() - 1e-6);
      EXPECT_LE(tr.u[k](iu::F), 1.5 * vp.hoverThrust() + 1e-6);
    }
    EXPECT_NEAR(tr.u[tr.count - 1](iu::F), vp.hoverThrust(), 1e-3);
  }
}

// The plan's inputs flown open loop on the nonlinear model of the vehicle (RK4, 10 ms steps):
// the load arrives at rest. The plan is sway-free on the generator's linear model; the
// nonlinear model differs from it by terms of second order in the angles (≤ 0.3 rad), which
// leave a residual swing of a few percent of the peak, while a wrong factor of l or of a mass in
// the generator leaves the load swinging at the peak's order (a generator told l = 1 m on the
// other vehicle: 70 %). Bound: a damped swing as docs/mpc.md reads the thesis (6.4.2), below
// 10 % of the peak, here from arrival + T_l on (measured 3.4 % and 3.1 %). The position is not
// checked: open loop, the thrust's cos θ loss the hover model leaves out sinks the UAV by
// decimetres — the closed loops correct it. On both vehicles; times scale with T_l.
TEST(TrajectoryGenerator, PlanFlownOpenLoopOnTheNonlinearModelEndsSwayFree) {
  for (const model::VehicleParams& vp : {model::VehicleParams{}, test::otherVehicle()}) {
    SCOPED_TRACE(vp.cable_length);
    TrajectoryGenerator tg(vp);
    const Eigen::Vector3d target(2, 0, 2);
    ASSERT_TRUE(tg.setWaypoints(std::vector<Waypoint>{{0.0, target, 0.0}}, 0.0));
    ASSERT_TRUE(tg.plan(0.0, hoverAt(kStart)).ok());
    const auto& tr = tg.trajectory();
    const double ta = tg.arrivalTimes()[0];
    const double tl = 2.0 * M_PI * std::sqrt(vp.cable_length / vp.gravity);
    const model::Dynamics plant(vp);
    model::State x = tr.x[0];
    double peak = 0.0, late = 0.0;
    for (int k = 0; k + 1 < tr.count && tr.t0 + k * tr.dt < ta + 3.0 * tl; ++k) {
      for (int j = 0; j < 10; ++j) ASSERT_EQ(plant.step(x, tr.u[k], tr.dt / 10), model::ModelStatus::Ok);
      const double t = tr.t0 + (k + 1) * tr.dt;
      peak = std::max(peak, model::swing(x));
      if (t > ta + tl) late = std::max(late, model::swing(x));
    }
    std::printf("l = %.1f m: arrival %.2f s, swing peak %.3f rad, from arrival + T_l %.4f rad (%.1f %%)\n",
                vp.cable_length, ta, peak, late, 100.0 * late / peak);
    EXPECT_GT(peak, 0.05);  // the step does swing the load on the way
    EXPECT_LT(late, 0.1 * peak);
  }
}

TEST(TrajectoryGenerator, BadWaypointsAreRejectedWithClearErrors) {
  TrajectoryGenerator tg(model::VehicleParams{});
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const auto rejects = [&](std::vector<Waypoint> w, double t_now, std::vector<std::string> parts) {
    EXPECT_FALSE(tg.setWaypoints(w, t_now));
    for (const auto& s : parts) EXPECT_NE(tg.lastError().find(s), std::string::npos) << tg.lastError();
  };
  rejects({}, 0.0, {"no waypoints"});
  rejects({{1.0, {0, 0, 2}, 0.0}, {nan, {1, 0, 2}, 0.0}}, 0.0, {"waypoint 1", "t = nan", "not finite"});
  rejects({{1.0, {0, nan, 2}, 0.0}}, 0.0, {"waypoint 0", "position", "not finite"});
  rejects({{1.0, {0, 0, 2}, nan}}, 0.0, {"waypoint 0", "yaw"});
  rejects({{1.0, {0, 0, 2}, 0.0}, {2.0, {1, 0, 2}, 0.0}}, 1.5,
          {"waypoint 0", "t = 1 s", "in the past", "allowed t >= 1.5"});
  rejects({{1.0, {0, 0, 2}, 0.0}, {3.0, {1, 0, 2}, 0.0}, {3.0, {2, 0, 2}, 0.0}}, 0.0,
          {"waypoint 2", "t = 3 s", "allowed t > 3"});
  // Nothing was accepted: planning says so and does not crash.
  EXPECT_EQ(tg.plan(0.0, hoverAt(kStart)).status, PlanStatus::NoWaypoints);
  EXPECT_FALSE(tg.hasPlan());
  // A bad state is refused too.
  ASSERT_TRUE(tg.setWaypoints(std::vector<Waypoint>{{1.0, {1, 0, 2}, 0.0}}, 0.0));
  model::State bad = hoverAt(kStart);
  bad(ix::VX) = nan;
  EXPECT_EQ(tg.plan(0.0, bad).status, PlanStatus::BadState);
  // Bad settings name the field and range.
  TrajectoryGeneratorSettings s;
  s.speed_max = -1.0;
  EXPECT_NE(joinMessages(control::validate(s)).find("speed_max = -1"), std::string::npos);
  EXPECT_THROW(TrajectoryGenerator(model::VehicleParams{}, s), std::invalid_argument);
}

TEST(TrajectoryGenerator, UnreachableWaypointsAreRetimedInOrder) {
  TrajectoryGenerator tg(model::VehicleParams{});
  // 20 m in 1 s, then back 20 m 1 s later: both re-timed, arrivals increasing.
  ASSERT_TRUE(tg.setWaypoints(
      std::vector<Waypoint>{{1.0, {20, 0, 2}, 0.0}, {2.0, {0, 0, 2}, 0.0}}, 0.0));
  const auto info = tg.plan(0.0, hoverAt(kStart));
  ASSERT_TRUE(info.ok());
  EXPECT_EQ(info.retimed, 2);
  const auto& ta = tg.arrivalTimes();
  EXPECT_GE(ta[0], 20.0 / 4.0);
  EXPECT_GE(ta[1] - ta[0], 20.0 / 4.0 - 1e-9);
  EXPECT_GT(info.max_delay, 8.0);
  EXPECT_LT(peaks(tg.trajectory()).speed, 4.02);
}

TEST(TrajectoryGenerator, WarmReplanAllocatesNothingAndFailureKeepsPlan) {
  TrajectoryGenerator tg(model::VehicleParams{});
  ASSERT_TRUE(tg.setWaypoints(std::vector<Waypoint>{{0.0, {5, 0, 2}, 0.0}}, 0.0));
  {
    test::AllocationScope scope;  // the first plan too: the constructor prepared the solver
    ASSERT_TRUE(tg.plan(0.0, hoverAt(kStart)).ok());
    EXPECT_EQ(scope.count(), 0u);
  }
  model::State x;
  model::Input u;
  double yaw;
  tg.trajectory().sample(0.5, x, u, yaw);
  control::PlanInfo info;
  {
    test::AllocationScope scope;
    info = tg.plan(0.5, x);
    EXPECT_EQ(scope.count(), 0u);
  }
  ASSERT_TRUE(info.ok());
  EXPECT_TRUE(info.warm_started);
  EXPECT_DOUBLE_EQ(tg.trajectory().t0, 0.5);
  // Injected solver failure (one iteration allowed): status says so, the old plan stays.
  auto s = tg.settings();
  s.solver.max_iterations = 1;
  ASSERT_TRUE(tg.setSettings(s)) << tg.lastError();
  const auto failed = tg.plan(1.0, x);
  EXPECT_EQ(failed.status, PlanStatus::SolverFailed);
  EXPECT_DOUBLE_EQ(tg.trajectory().t0, 0.5);
  EXPECT_TRUE(tg.trajectory().x[10].allFinite());
  // Horizon cannot change at run time.
  s.horizon = 100;
  EXPECT_FALSE(tg.setSettings(s));
}

TEST(TrajectoryPlanner, SynchronousModeModelsLatencyDeterministically) {
  control::PlannerSettings ps;
  ps.mode = control::PlannerMode::Synchronous;
  ps.latency = 0.2;
  control::Planner planner(model::VehicleParams{}, {}, ps);
  ASSERT_TRUE(planner.setWaypoints(std::vector<Waypoint>{{0.0, {2, 0, 2}, 0.0}}, 0.0));
  const auto x = hoverAt(kStart);
  EXPECT_TRUE(planner.update(0.0, x).empty());
  EXPECT_TRUE(planner.busy());
  EXPECT_TRUE(planner.update(0.19, x).empty());  // still planning (simulated)
  EXPECT_TRUE(planner.busy());
  const auto& ref = planner.update(0.2, x);
  ASSERT_FALSE(ref.empty());
  EXPECT_FALSE(planner.busy());
  EXPECT_DOUBLE_EQ(ref.t0, 0.0);  // planned at the request time
  // Same inputs → bit-identical plan.
  control::Planner again(model::VehicleParams{}, {}, ps);
  ASSERT_TRUE(again.setWaypoints(std::vector<Waypoint>{{0.0, {2, 0, 2}, 0.0}}, 0.0));
  again.update(0.0, x);
  const auto& ref2 = again.update(0.2, x);
  for (int k = 0; k < ref.count; ++k) ASSERT_EQ(ref.x[k], ref2.x[k]);
}

// Ticks at t = 0 until one has posted the first request (a tick that finds the mailbox held by
// the worker, e.g. while it starts, does not wait: it tries again at the next tick).
void postFirstRequest(control::Planner& planner, const model::State& x) {
  for (;;) {
    ASSERT_TRUE(planner.update(0.0, x).empty());  // nothing to fly yet
    if (planner.busy()) return;
    std::this_thread::yield();
  }
}

// The planner's promise to the tick (trajectory_planner.hpp): busy() after an update() says
// whether the plan that update() returned answers the latest request; while it does not, the
// plan is the previous one, intact. Every assertion holds whatever the worker's timing: a tick
// may land before, during or after the re-plan, and the loop checks the promise on each one.
TEST(TrajectoryPlanner, ThreadedTickNeverWaitsNorAllocates) {
  control::PlannerSettings ps;
  ps.mode = control::PlannerMode::Threaded;
  ps.replan_period = 0.5;
  control::Planner planner(model::VehicleParams{}, {}, ps);
  ASSERT_TRUE(planner.setWaypoints(std::vector<Waypoint>{{0.0, {4, 0, 2}, 0.0}}, 0.0));
  const auto x = hoverAt(kStart);
  postFirstRequest(planner, x);
  planner.waitIdle();
  const auto& first = planner.update(0.01, x);
  ASSERT_FALSE(first.empty());
  EXPECT_FALSE(planner.busy());
  EXPECT_DOUBLE_EQ(first.t0, 0.0);

  // 100 Hz of simulated time up to the re-plan due at t = 0.5, then ticks at t = 0.5 as fast as
  // the loop runs. Allocations are counted on this thread only, so the worker's own work is not
  // charged to the tick.
  std::size_t allocations = 0;
  double t = 0.01;
  // Until a tick posts the re-plan: not busy, the first plan. The tick that posts returns the
  // previous plan and says busy. (It may take more than one tick at t = 0.5: while the worker
  // holds the mailbox for a moment the tick does not wait but tries again at the next one.)
  for (;;) {
    t = std::min(t + 0.01, 0.5);
    test::AllocationScope scope;
    const auto& ref = planner.update(t, x);
    allocations += scope.count();
    ASSERT_FALSE(ref.empty());
    ASSERT_DOUBLE_EQ(ref.t0, 0.0) << "t = " << t << ": the first plan";
    if (planner.busy()) {
      ASSERT_GE(t, 0.5) << "no request is due before t = 0.5";
      break;
    }
    if (t >= 0.5) std::this_thread::yield();
  }
  // While the worker plans: busy and the previous plan, intact; once not busy, the re-plan.
  for (int i = 0; i < 2000; ++i) {
    test::AllocationScope scope;
    const auto& ref = planner.update(t, x);
    allocations += scope.count();
    if (planner.busy()) {
      ASSERT_DOUBLE_EQ(ref.t0, 0.0) << "tick " << i << ": the previous plan, intact";
      ASSERT_EQ(planner.currentInfo().status, PlanStatus::Ok);
    } else {
      ASSERT_DOUBLE_EQ(ref.t0, 0.5) << "tick " << i << ": not busy, so the re-plan is in hand";
      break;
    }
  }
  EXPECT_EQ(allocations, 0u);
  planner.waitIdle();
  const auto& next = planner.update(0.5, x);  // swapped in by now, whatever the loop saw
  EXPECT_FALSE(planner.busy());
  EXPECT_DOUBLE_EQ(next.t0, 0.5);
  EXPECT_EQ(planner.currentInfo().status, PlanStatus::Ok);
  EXPECT_EQ(planner.lastAttempt(), PlanStatus::Ok);
}

// A failed attempt publishes nothing, and still ends busy(): the tick is not left waiting for
// a plan that will never come.
TEST(TrajectoryPlanner, ThreadedFailedPlanClearsBusyAndKeepsNothingStale) {
  TrajectoryGeneratorSettings tg;
  tg.solver.max_iterations = 1;  // every plan fails: one IPM iteration never converges
  control::PlannerSettings ps;
  ps.mode = control::PlannerMode::Threaded;
  control::Planner planner(model::VehicleParams{}, tg, ps);
  ASSERT_TRUE(planner.setWaypoints(std::vector<Waypoint>{{0.0, {4, 0, 2}, 0.0}}, 0.0));
  const auto x = hoverAt(kStart);
  postFirstRequest(planner, x);
  planner.waitIdle();
  EXPECT_TRUE(planner.update(0.01, x).empty());
  EXPECT_FALSE(planner.busy());
  EXPECT_EQ(planner.lastAttempt(), PlanStatus::SolverFailed);
  EXPECT_EQ(planner.plansPublished(), 0u);
}

}  // namespace
