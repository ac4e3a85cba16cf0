#pragma once
// Disturbances acting on the plant: wind (constant plus gusts) that drags on UAV and payload by
// their airspeed, and scripted forces (the thesis's impulse on the load, 6.2.2; steps).
#include <Eigen/Core>

#include <cstdint>
#include <random>
#include <vector>

namespace slung::sim {

struct WindParams {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();  ///< constant wind in W [m/s]
  /// Gust standard deviation per axis [m/s], ≥ 0. Gusts are first-order Gauss–Markov processes
  /// (the low-pass-filtered white noise of a first-order Dryden-like spectrum).
  Eigen::Vector3d gust_std = Eigen::Vector3d::Zero();
  double gust_time_constant = 2.0;  ///< correlation time of the gusts [s], > 0
};

/// Wind velocity w(t) = mean + g(t), g_k+1 = a·g_k + σ·sqrt(1 − a²)·n_k with a = exp(−dt/τ)
/// (exact discretisation: the gust variance is σ² at every step size). Seeded, reproducible.
class Wind {
 public:
  Wind(const WindParams& params, std::uint64_t seed);
  /// Advances the gust state by dt [s] and returns the wind velocity [m/s].
  const Eigen::Vector3d& step(double dt);
  const Eigen::Vector3d& velocity() const { return velocity_; }

 private:
  WindParams params_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  Eigen::Vector3d gust_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d velocity_;
};

/// A force scripted over time, on the payload or on the UAV.
struct ScriptedForce {
  enum class Kind { Impulse, Step };
  enum class Target { Payload, Uav };
  Kind kind = Kind::Impulse;
  Target target = Target::Payload;
  double start = 0.0;  ///< [s]
  /// Impulse: pulse length [s] (> 0). Step: how long it lasts [s] (infinity = until the end).
  double duration = 0.05;
  /// Impulse: the impulse J [N·s] in W (the force is J/duration). Step: the force [N] in W.
  Eigen::Vector3d value = Eigen::Vector3d::Zero();
  /// Mean force [N] this script applies over [t, t + dt) — exact impulse at any step size.
  Eigen::Vector3d forceOver(double t, double dt) const;
};

/// Sum of the scripted forces on each target over [t, t + dt) [N].
void scriptedForces(const std::vector<ScriptedForce>& forces, double t, double dt,
                    Eigen::Vector3d& on_uav, Eigen::Vector3d& on_payload);

}  // namespace slung::sim
