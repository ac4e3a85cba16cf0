#pragma once
// Closed loop of the MPC on the nonlinear model (slung::model::Dynamics, yaw variant, RK4 at
// 2 ms) with an optional constant disturbance rate, for the MPC tests.
#include "slung/control/mpc_controller.hpp"
#include "slung/control/reference_trajectory.hpp"
#include "slung/estimation/heading.hpp"
#include "slung/model/dynamics.hpp"
#include "slung/model/helpers.hpp"

#include <algorithm>
#include <cmath>

namespace slung::test {

/// A constant reference: hold `p` at heading `yaw`, hover feed-forward.
inline control::ReferenceTrajectory holdReference(const model::VehicleParams& v,
                                                  const Eigen::Vector3d& p, double yaw = 0.0,
                                                  double t0 = 0.0) {
  control::ReferenceTrajectory r;
  r.reserve(2);
  r.t0 = t0;
  r.dt = 1.0;
  r.count = 2;
  for (int k = 0; k < 2; ++k) {
    r.x[k].setZero();
    r.x[k].head<3>() = p;
    r.u[k] = model::hoverInput(v);
    r.yaw[k] = yaw;
  }
  return r;
}

struct LoopStats {
  model::StateYaw x_end = model::StateYaw::Zero();
  double swing_peak = 0.0;
  double max_tilt_cmd = 0.0;
  int ticks = 0, ok = 0, nonfinite = 0;
};

/// 13-state truth → the MPC's 12-state world-frame state + heading.
inline control::MpcInput toMpcInput(const model::StateYaw& xs, double t,
                                    const control::ReferenceTrajectory& ref) {
  control::MpcInput in;
  in.t = t;
  in.x = xs.head<model::ix::N>();
  in.yaw = xs(model::ix::PSI);
  // Body Euler tilt → world-aligned tilt (model coordinates).
  const Eigen::Vector2d tw =
      estimation::worldTiltFromBody(xs(model::ix::PHI), xs(model::ix::THETA), in.yaw);
  in.x(model::ix::THETA) = tw(0);
  in.x(model::ix::PHI) = tw(1);
  in.reference = &ref;
  return in;
}

/// Runs `duration` seconds. `d` is the true additive rate on the 13-state ẋ (plant
/// disturbance); `d_hat` is what the MPC is told (12 rows). `each(t, x)` is called every tick.
template <class Each>
LoopStats runLoop(control::MpcController& mpc, const model::Dynamics& plant,
                  const control::ReferenceTrajectory& ref, model::StateYaw x, double duration,
                  const model::StateYaw& d, const model::State& d_hat, Each&& each) {
  LoopStats s;
  const double tick = mpc.settings().tick;
  const int sub = 5;
  const double h = tick / sub;
  const int n = static_cast<int>(std::lround(duration / tick));
  for (int i = 0; i < n; ++i) {
    const double t = i * tick;
    control::MpcInput in = toMpcInput(x, t, ref);
    in.disturbance = d_hat;
    const control::MpcOutput out = mpc.update(in);
    ++s.ticks;
    if (out.status == control::Status::Ok) ++s.ok;
    const control::Command& c = out.command;
    if (!(std::isfinite(c.roll) && std::isfinite(c.pitch) && std::isfinite(c.yaw) &&
          std::isfinite(c.thrust)))
      ++s.nonfinite;
    s.max_tilt_cmd = std::max({s.max_tilt_cmd, std::abs(c.roll), std::abs(c.pitch)});
    const model::InputYaw u(c.pitch, c.roll, c.thrust, c.yaw);
    for (int j = 0; j < sub; ++j) {
      // RK4 with the constant disturbance added to every stage.
      model::StateYaw k1, k2, k3, k4;
      plant.derivative(x, u, k1);
      k1 += d;
      plant.derivative(model::StateYaw(x + 0.5 * h * k1), u, k2);
      k2 += d;
      plant.derivative(model::StateYaw(x + 0.5 * h * k2), u, k3);
      k3 += d;
      plant.derivative(model::StateYaw(x + h * k3), u, k4);
      k4 += d;
      x += h / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4);
    }
    s.swing_peak = std::max(s.swing_peak, model::swing(x(model::ix::PHI_L), x(model::ix::THETA_L)));
    each(t + tick, x);
  }
  s.x_end = x;
  return s;
}

}  // namespace slung::test
