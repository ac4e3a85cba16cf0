#include "slung/sim/sensors.hpp"

#include <cmath>

namespace slung::sim {

Sensors::Sensors(const SensorParams& params, std::uint64_t seed) : params_(params) {
  position_.p = params.position;
  attitude_.p = params.attitude;
  // Independent streams: changing one sensor's settings leaves the other's noise unchanged.
  position_.rng.seed(seed * 0x9E3779B97F4A7C15ULL + 1);
  attitude_.rng.seed(seed * 0x9E3779B97F4A7C15ULL + 2);
  accelerometer_.p = params.accelerometer;
  accelerometer_.rng.seed(seed * 0x9E3779B97F4A7C15ULL + 4);
}

void Sensors::Channel::sample(double t, const Eigen::Vector3d& truth) {
  // Half a physics step of slack so that a 10 Hz channel samples at exactly 0, 0.1, 0.2 … s.
  if (!due(t)) return;
  ++count;
  next_sample = static_cast<double>(count) / p.rate_hz;
  Eigen::Vector3d noisy = truth;
  for (int i = 0; i < 3; ++i) noisy[i] += p.noise_std * normal(rng);
  // Draw the dropout every time so that the noise sequence does not depend on the outages.
  const bool dropped = uniform(rng) < p.dropout_probability;
  bool in_outage = false;
  for (const auto& o : p.outages) in_outage |= t >= o.from && t < o.to;
  if (dropped || in_outage) return;
  pending.push_back({t + p.latency, noisy});
}

void Sensors::Channel::deliver(double t) {
  while (!pending.empty() && pending.front().delivery <= t + 1e-9) {
    latest = pending.front().value;
    fresh = true;
    pending.pop_front();
  }
}

void Sensors::sample(double t, const Eigen::Vector3d& position, const Eigen::Vector3d& velocity,
                     const Eigen::Vector3d& attitude_estimate, const Eigen::Matrix3d& fc_rotation,
                     double gravity) {
  position_.sample(t, position);
  attitude_.sample(t, attitude_estimate);
  if (!accelerometer_.due(t)) return;
  // Mean acceleration since the previous sample (the first sample reads the hover value).
  Eigen::Vector3d a = Eigen::Vector3d::Zero();
  if (accel_started_ && t > accel_t_prev_) a = (velocity - accel_v_prev_) / (t - accel_t_prev_);
  accel_started_ = true;
  accel_v_prev_ = velocity;
  accel_t_prev_ = t;
  accelerometer_.sample(t, fc_rotation.transpose() * (a + Eigen::Vector3d(0.0, 0.0, gravity)));
}

control::Measurement Sensors::measure(double t) {
  position_.deliver(t);
  attitude_.deliver(t);
  accelerometer_.deliver(t);
  control::Measurement m;
  m.t = t;
  m.position = position_.latest;
  m.attitude = attitude_.latest;
  m.position_valid = position_.fresh;
  m.attitude_valid = attitude_.fresh;
  m.specific_force = accelerometer_.latest;
  m.specific_force_valid = accelerometer_.fresh;
  position_.fresh = attitude_.fresh = accelerometer_.fresh = false;
  return m;
}

}  // namespace slung::sim
