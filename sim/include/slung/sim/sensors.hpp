#pragma once
// What the controller gets to see: position like RTK GPS (rate, noise, latency, dropouts),
// attitude from the flight controller's estimate (rate, noise, constant offset, dropouts), and
// the flight controller's accelerometer (specific force, averaged over each sample interval as
// its filters do, in the frame of the attitude estimate — a mis-mounted IMU tilts both alike).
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
  bool enabled = true;               ///< false: the channel delivers nothing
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
  /// Accelerometer: 100 Hz, 0.2 m/s² per axis (vibration after the flight controller's
  /// filtering), no latency by default; noise_std in m/s².
  SensorChannelParams accelerometer{100.0, 0.2, 0.0, 0.0, {}};
};

/// Samples the truth at the sensors' rates and delivers the samples after their latency.
class Sensors {
 public:
  Sensors(const SensorParams& params, std::uint64_t seed);

  /// Call every physics step with the true UAV position [m] and velocity [m/s] in W, the flight
  /// controller's attitude estimate (φ, θ, ψ) [rad] (offset included) and the rotation of its
  /// frame (body → W, offset included), and gravity g [m/s²], at time t [s]; samples when a
  /// channel is due. The accelerometer reads R_fcᵀ(Δv/Δt + g·e_z) over its last interval.
  void sample(double t, const Eigen::Vector3d& position, const Eigen::Vector3d& velocity,
              const Eigen::Vector3d& attitude_estimate, const Eigen::Matrix3d& fc_rotation,
              double gravity);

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
    bool due(double t) const { return p.enabled && t + 1e-9 >= next_sample; }
    void sample(double t, const Eigen::Vector3d& truth);
    void deliver(double t);
  };
  SensorParams params_;
  Channel position_, attitude_, accelerometer_;
  Eigen::Vector3d accel_v_prev_ = Eigen::Vector3d::Zero();  // velocity at the last accel sample
  double accel_t_prev_ = 0.0;
  bool accel_started_ = false;
};

}  // namespace slung::sim
