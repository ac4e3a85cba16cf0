#include "slung/sim/disturbances.hpp"

#include <algorithm>
#include <cmath>

namespace slung::sim {

Wind::Wind(const WindParams& params, std::uint64_t seed)
    : params_(params), rng_(seed), velocity_(params.mean) {
  // Start the gusts from their stationary distribution, not from calm.
  for (int i = 0; i < 3; ++i) gust_[i] = params_.gust_std[i] * normal_(rng_);
  velocity_ = params_.mean + gust_;
}

const Eigen::Vector3d& Wind::step(double dt) {
  const double a = std::exp(-dt / params_.gust_time_constant);
  const double b = std::sqrt(std::max(0.0, 1.0 - a * a));
  for (int i = 0; i < 3; ++i) gust_[i] = a * gust_[i] + params_.gust_std[i] * b * normal_(rng_);
  velocity_ = params_.mean + gust_;
  return velocity_;
}

Eigen::Vector3d ScriptedForce::forceOver(double t, double dt) const {
  const double end = start + duration;  // may be +inf for a step
  const double overlap = std::min(t + dt, end) - std::max(t, start);
  if (overlap <= 0.0 || dt <= 0.0) return Eigen::Vector3d::Zero();
  const Eigen::Vector3d force = kind == Kind::Impulse ? Eigen::Vector3d(value / duration) : value;
  return force * (overlap / dt);
}

void scriptedForces(const std::vector<ScriptedForce>& forces, double t, double dt,
                    Eigen::Vector3d& on_uav, Eigen::Vector3d& on_payload) {
  on_uav.setZero();
  on_payload.setZero();
  for (const auto& f : forces) {
    (f.target == ScriptedForce::Target::Payload ? on_payload : on_uav) += f.forceOver(t, dt);
  }
}

}  // namespace slung::sim
