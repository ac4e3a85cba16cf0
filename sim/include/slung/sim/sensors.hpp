#pragma once
// What the controller gets to see: position like RTK GPS (rate, noise, latency, dropouts) and
// attitude from the flight controller's estimate (rate, noise, constant offset, dropouts).
// Every random draw comes from seeded generators: the same seed gives the same measurements.
#include "slung/control/controller.hpp"

#include <Eigen/Core>

#include <cstdint>
#include <deque>
#include <random>
#include <vector>

namespace slung::sim {

/// A time window [from, to) [s] in which a sensor delivers nothing.
struct Outage {
  double from = 0.0;
  double to = 0.0;
};

struct SensorChannelParams {
  double rate_hz = 10.0;     ///< sample rate [Hz], > 0
  double noise_std = 0.0;    ///< white noise per axis [m or rad], ≥ 0
  double latency = 0.0;      ///< delivery delay after sampling [s], ≥ 0
  double dropout_probability = 0.0;  ///< each sample is lost with this probability, in [0, 1)
  std::vector<Outage> outages;       ///< scripted outages
};

struct SensorParams {
  /// RTK GPS: 10 Hz, 1 cm noise, 50 ms latency by default.
  SensorChannelParams position{10.0, 0.01, 0.05, 0.0, {}};
  /// Flight controller attitude estimate: 100 Hz, 0.005 rad noise, no latency by default.
  SensorChannelParams attitude{100.0, 0.005, 0.0, 0.0, {}};
  /// Constant offset of the flight controller's estimate (φ, θ, ψ) [rad]: the flight controller
  /// also flies on it, so the true attitude is off by −offset while the estimate follows the
  /// set-point (the "sensor offset" disturbance).
  Eigen::Vector3d attitude_offset = Eigen::Vector3d::Zero();
};

/// Samples the truth at the sensors' rates and delivers the samples after their latency.
class Sensors {
 public:
  Sensors(const SensorParams& params, std::uint64_t seed);

  /// Call every physics step with the true UAV position [m] and the flight controller's attitude
  /// estimate (φ, θ, ψ) [rad] (offset included) at time t [s]; samples when a channel is due.
  void sample(double t, const Eigen::Vector3d& position, const Eigen::Vector3d& attitude_estimate);

  /// The measurement the controller gets at time t: the newest delivered samples; the valid
  /// flags say whether a new sample arrived since the previous call.
  control::Measurement measure(double t);

  const SensorParams& params() const { return params_; }

 private:
  struct Sample {
    double delivery;  // [s]
    Eigen::Vector3d value;
  };
  struct Channel {
    SensorChannelParams p;
    std::mt19937_64 rng;
    double next_sample = 0.0;
    std::int64_t count = 0;
    std::deque<Sample> pending;
    Eigen::Vector3d latest = Eigen::Vector3d::Zero();
    bool fresh = false;
    std::normal_distribution<double> normal{0.0, 1.0};
    std::uniform_real_distribution<double> uniform{0.0, 1.0};
    void sample(double t, const Eigen::Vector3d& truth);
    void deliver(double t);
  };
  SensorParams params_;
  Channel position_, attitude_;
};

}  // namespace slung::sim
