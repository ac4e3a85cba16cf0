// SE(3) baseline in closed loop on the nonlinear slung-load model (slung::model::Dynamics, yaw
// variant, first-order inner loop), controller at 100 Hz, plant RK4 at 1 ms.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "slung/control/se3_controller.hpp"
#include "slung/model/dynamics.hpp"
#include "slung/model/helpers.hpp"

namespace slung::control {
namespace {

namespace ix = model::ix;
namespace iu = model::iu;

struct Flight {
  std::vector<double> t;
  std::vector<Eigen::Vector3d> p;      // UAV position [m]
  std::vector<double> swing;           // payload swing sqrt(φ_l² + θ_l²) [rad]
  std::vector<Output> out;
  bool model_ok = true;
};

struct Options {
  double duration = 10.0;
  double position_noise = 0.0;  // σ [m] of the position fixes
  unsigned seed = 1;
};

// Flies `ctrl` on the model from hover at p0 (payload at rest below); `wps` (times relative to
// the start) are sent after the first tick.
Flight fly(const model::VehicleParams& vehicle, Se3Controller& ctrl, const Eigen::Vector3d& p0,
           std::vector<Waypoint> wps, const Options& opt = {}) {
  const model::Dynamics plant(vehicle);
  model::StateYaw x = model::StateYaw::Zero();
  x.head<3>() = p0;
  model::InputYaw u = model::hoverInputYaw(vehicle);
  std::mt19937 rng(opt.seed);
  std::normal_distribution<double> noise(0.0, 1.0);
  Flight f;
  const double dt_ctrl = 0.01, dt_sim = 0.001;
  const int n = static_cast<int>(std::lround(opt.duration / dt_ctrl));
  for (int k = 0; k <= n; ++k) {
    Measurement m;
    m.t = k * dt_ctrl;
    m.position = x.head<3>();
    if (opt.position_noise > 0.0)
      m.position += opt.position_noise * Eigen::Vector3d(noise(rng), noise(rng), noise(rng));
    m.attitude = Eigen::Vector3d(x(ix::PHI), x(ix::THETA), x(ix::PSI));
    const Output out = ctrl.update(m);
    if (k == 0 && !wps.empty()) {
      EXPECT_TRUE(ctrl.setWaypoints(wps)) << ctrl.lastError();
    }
    u(iu::THETA_D) = out.command.pitch;
    u(iu::PHI_D) = out.command.roll;
    u(iu::F) = out.command.thrust;
    u(iu::PSI_D) = out.command.yaw;
    f.t.push_back(m.t);
    f.p.push_back(x.head<3>());
    f.swing.push_back(model::swing(x(ix::PHI_L), x(ix::THETA_L)));
    f.out.push_back(out);
    for (int s = 0; s < 10; ++s)
      if (!model::hasResult(plant.step(x, u, dt_sim))) f.model_ok = false;
  }
  return f;
}

TEST(Se3ClosedLoop, HoversStillWithThePayloadAtRest) {
  const model::VehicleParams vehicle;
  Se3Controller ctrl(vehicle);
  const Eigen::Vector3d p0(1, 2, 3);
  const std::vector<Waypoint> hold = {{5.0, p0, 0.0}};
  const Flight f = fly(vehicle, ctrl, p0, hold, {.duration = 10.0});
  ASSERT_TRUE(f.model_ok);
  double max_dev = 0.0, max_swing = 0.0;
  for (std::size_t k = 0; k < f.p.size(); ++k) {
    max_dev = std::max(max_dev, (f.p[k] - p0).norm());
    max_swing = std::max(max_swing, f.swing[k]);
    ASSERT_NE(f.out[k].status, Status::BadMeasurement);
  }
  EXPECT_LT(max_dev, 1e-6);   // M_t·g exactly compensates gravity: nothing moves
  EXPECT_LT(max_swing, 1e-6);
  EXPECT_EQ(f.out.back().status, Status::Ok);
}

TEST(Se3ClosedLoop, HoversWithinCentimetresOnNoisyFixes) {
  const model::VehicleParams vehicle;
  Se3Controller ctrl(vehicle);
  const Eigen::Vector3d p0(0, 0, 2);
  const std::vector<Waypoint> hold = {{1.0, p0, 0.0}};
  const Flight f = fly(vehicle, ctrl, p0, hold, {.duration = 10.0, .position_noise = 0.02});
  ASSERT_TRUE(f.model_ok);
  double sq = 0.0, max_swing = 0.0;
  int n = 0;
  for (std::size_t k = 200; k < f.p.size(); ++k, ++n) {
    sq += (f.p[k] - p0).squaredNorm();
    max_swing = std::max(max_swing, f.swing[k]);
  }
  EXPECT_LT(std::sqrt(sq / n), 0.03);  // RMS deviation below the 2 cm-per-axis fix noise
  EXPECT_LT(max_swing, 0.04);  // noise-driven swing stays a few centimetres at the load
}

TEST(Se3ClosedLoop, ReachesAFiveMetreStep) {
  // A 5 m forward step from hover, no payload swing feedback: within 10 cm after the stated
  // time and staying there (the swing it excites decays through the cable's coupling only).
  model::VehicleParams vehicle;
  vehicle.payload_drag = 0.05;  // a little air drag on the load, as any real payload has
  Se3Controller ctrl(vehicle);
  const Eigen::Vector3d p0(0, 0, 2), goal(5, 0, 2);
  const std::vector<Waypoint> step = {{0.01, goal, 0.0}};
  const Flight f = fly(vehicle, ctrl, p0, step, {.duration = 12.0});
  ASSERT_TRUE(f.model_ok);
  constexpr double kReachTime = 5.0;  // [s] stated: inside 0.1 m from here on
  double max_err_after = 0.0, x_max = 0.0;
  for (std::size_t k = 0; k < f.p.size(); ++k) {
    x_max = std::max(x_max, f.p[k].x());
    if (f.t[k] >= kReachTime) max_err_after = std::max(max_err_after, (f.p[k] - goal).norm());
    ASSERT_TRUE(std::isfinite(f.out[k].command.thrust));
  }
  double t_in = f.t.back();  // from when on it stays within 0.1 m
  for (std::size_t k = f.p.size(); k-- > 0;) {
    if ((f.p[k] - goal).norm() > 0.1) break;
    t_in = f.t[k];
  }
  std::printf("[ figures  ] 5 m step: within 0.1 m from t = %.2f s, overshoot %.3f m\n", t_in,
              x_max - goal.x());
  EXPECT_LT(max_err_after, 0.1);
  EXPECT_LT(x_max - goal.x(), 0.3);  // overshoot [m]
  EXPECT_LT((f.p.back() - goal).norm(), 0.05);
}

TEST(Se3ClosedLoop, AggressiveStepMakesThePayloadSwingLarge) {
  // The point of the comparison (thesis 6.2.1, 6.5.2): the payload-unaware baseline flies the
  // step at its limits and leaves the load swinging hard.
  const model::VehicleParams vehicle;
  Se3Controller ctrl(vehicle);
  const Eigen::Vector3d p0(0, 0, 2), goal(5, 0, 2);
  const std::vector<Waypoint> step = {{0.01, goal, 0.0}};
  const Flight f = fly(vehicle, ctrl, p0, step, {.duration = 8.0});
  ASSERT_TRUE(f.model_ok);
  // The shaped reference arrives after ≈ 2.5 s (the time-optimal profile: d/v + v/a + a/j).
  double max_swing = 0.0, late_swing = 0.0;
  for (std::size_t k = 0; k < f.p.size(); ++k) {
    max_swing = std::max(max_swing, f.swing[k]);
    if (f.t[k] > 3.0 && f.t[k] < 5.0) late_swing = std::max(late_swing, f.swing[k]);
  }
  std::printf("[ figures  ] 5 m step: swing max %.3f rad, max in 3-5 s %.3f rad\n", max_swing,
              late_swing);
  EXPECT_GT(max_swing, 0.5);   // [rad]
  EXPECT_GT(late_swing, 0.15);  // still swinging after the reference has arrived
}

TEST(Se3ClosedLoop, TracksAFigureEightWithYaw) {
  // Dense timed waypoints (the figure-8 of the comparison, slowed to 30 s per lap so that it is
  // inside the limits) with a turning heading: the shaped reference follows, the UAV follows it.
  const model::VehicleParams vehicle;
  Se3Controller ctrl(vehicle);
  const Eigen::Vector3d p0(0, 0, 2);
  std::vector<Waypoint> wps;
  const double lap = 30.0;
  for (int i = 1; i <= 150; ++i) {
    const double t = 0.1 * i;
    const double w = 2 * M_PI * t / lap;
    wps.push_back({t, Eigen::Vector3d(10 * std::sin(w), 5 * std::sin(2 * w), 2), 0.3 * std::sin(w)});
  }
  const Flight f = fly(vehicle, ctrl, p0, wps, {.duration = 15.0});
  ASSERT_TRUE(f.model_ok);
  double max_err = 0.0;
  for (std::size_t k = 0; k < f.p.size(); ++k)
    max_err = std::max(max_err, (f.p[k] - f.out[k].reference_position).norm());
  EXPECT_LT(max_err, 0.25);  // UAV vs shaped reference [m]
  EXPECT_NEAR(f.out.back().command.yaw, 0.3 * std::sin(2 * M_PI * 15.0 / lap), 0.05);
}

}  // namespace
}  // namespace slung::control
