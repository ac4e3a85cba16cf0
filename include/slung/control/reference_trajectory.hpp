#pragma once
// A planned reference: states x_ref and feed-forward inputs u_ff on a uniform time grid, produced
// by the trajectory generator and sampled by the MPC at its own step. Storage is sized once
// (reserve); filling and sampling allocate nothing.
#include "slung/model/state.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

namespace slung::control {

struct ReferenceTrajectory {
  double t0 = 0.0;  ///< time of knot 0 [s]
  double dt = 0.0;  ///< knot spacing [s], > 0 when count > 0
  int count = 0;    ///< knots in use (≤ capacity())
  std::vector<model::State> x;  ///< [capacity] reference states (docs/conventions.md order, world frame)
  std::vector<model::Input> u;  ///< [capacity] feed-forward inputs [θ_d, φ_d, F] (absolute F)
  std::vector<double> yaw;      ///< [capacity] reference heading ψ [rad]

  /// Sizes the storage for up to `knots` knots (setup path: allocates).
  void reserve(int knots) {
    x.assign(knots, model::State::Zero());
    u.assign(knots, model::Input::Zero());
    yaw.assign(knots, 0.0);
    count = 0;
  }
  int capacity() const { return static_cast<int>(x.size()); }
  bool empty() const { return count == 0; }
  double tEnd() const { return t0 + dt * std::max(count - 1, 0); }

  /// Linear interpolation at time t [s]; before t0 gives knot 0, after the end the last knot
  /// (the plan ends at rest). Returns false (outputs untouched) when the trajectory is empty.
  bool sample(double t, model::State& xs, model::Input& us, double& yaws) const noexcept {
    if (count <= 0) return false;
    if (count == 1 || !(t > t0)) {
      xs = x[0];
      us = u[0];
      yaws = yaw[0];
      return true;
    }
    const double s = (t - t0) / dt;
    if (!(s < count - 1)) {
      xs = x[count - 1];
      us = u[count - 1];
      yaws = yaw[count - 1];
      return true;
    }
    const int k = static_cast<int>(std::floor(s));
    const double a = s - k;
    xs = (1.0 - a) * x[k] + a * x[k + 1];
    us = (1.0 - a) * u[k] + a * u[k + 1];
    yaws = (1.0 - a) * yaw[k] + a * yaw[k + 1];
    return true;
  }
};

}  // namespace slung::control
