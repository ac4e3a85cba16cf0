#include "slung/sim/inner_loop.hpp"

#include "slung/model/attitude.hpp"
#include "slung/sim/plant.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace slung::sim {
namespace {

bool finiteCommand(const control::Command& c) {
  return std::isfinite(c.roll) && std::isfinite(c.pitch) && std::isfinite(c.yaw) &&
         std::isfinite(c.thrust);
}

}  // namespace

FieldErrors validate(const InnerLoopSettings& s) {
  FieldChecker c;
  c.inRange("rate_hz", s.rate_hz, 250.0, 1000.0, "Hz");
  c.eachPositive("attitude_p", s.attitude_p, "1/s");
  c.eachPositive("max_rate", s.max_rate, "rad/s");
  c.eachPositive("rate_p", s.rate_p, "1/s");
  c.eachNonNegative("rate_i", s.rate_i, "1/s^2");
  c.eachNonNegative("rate_d", s.rate_d);
  c.eachNonNegative("integrator_limit", s.integrator_limit, "rad/s^2");
  c.positive("derivative_cutoff_hz", s.derivative_cutoff_hz, "Hz");
  return c.take();
}

const InnerLoopSettings& requireValid(const InnerLoopSettings& s) {
  throwIfInvalid("InnerLoopSettings", validate(s));
  return s;
}

InnerLoop::InnerLoop(const InnerLoopSettings& settings, const PlantParams& airframe)
    : settings_(requireValid(settings)), mixer_(airframe), inertia_(airframe.uav_inertia) {
  dt_ = 1.0 / settings_.rate_hz;
  thrust_max_total_ = 4.0 * airframe.rotorMaxThrust();
  reset();
}

void InnerLoop::reset() {
  integral_.setZero();
  prev_rates_.setZero();
  d_filtered_.setZero();
  first_ = true;
  last_good_ = control::Command{};
}

std::array<double, 4> InnerLoop::update(const control::Command& command,
                                        const Eigen::Quaterniond& attitude,
                                        const Eigen::Vector3d& body_rates) {
  if (finiteCommand(command)) last_good_ = command;
  const control::Command& c = last_good_;
  // Attitude: rotation error q_e = q⁻¹·q_d in the body frame; the shorter way round (w ≥ 0).
  const Eigen::Quaterniond qd(model::rotationFromEuler(Eigen::Vector3d(c.roll, c.pitch, c.yaw)));
  Eigen::Quaterniond qe = attitude.conjugate() * qd;
  if (qe.w() < 0.0) qe.coeffs() = -qe.coeffs();
  Eigen::Vector3d rate_sp = 2.0 * settings_.attitude_p.cwiseProduct(qe.vec());
  rate_sp = rate_sp.cwiseMax(-settings_.max_rate).cwiseMin(settings_.max_rate);

  // Rate PID; D acts on the measured rate (no set-point kick), low-pass filtered.
  const Eigen::Vector3d err = rate_sp - body_rates;
  if (first_) { prev_rates_ = body_rates; first_ = false; }
  const Eigen::Vector3d raw_d = (body_rates - prev_rates_) / dt_;
  prev_rates_ = body_rates;
  const double alpha = 1.0 - std::exp(-2.0 * M_PI * settings_.derivative_cutoff_hz * dt_);
  d_filtered_ += alpha * (raw_d - d_filtered_);
  const Eigen::Vector3d accel_cmd = settings_.rate_p.cwiseProduct(err) +
                                    integral_ - settings_.rate_d.cwiseProduct(d_filtered_);
  const Eigen::Vector3d j_omega = inertia_.cwiseProduct(body_rates);
  const Eigen::Vector3d torque = inertia_.cwiseProduct(accel_cmd) + body_rates.cross(j_omega);

  const double collective = std::clamp(c.thrust, 0.0, thrust_max_total_);
  bool saturated = false;
  const auto thrust = mixer_.mix(collective, torque, &saturated);
  // Anti-windup: integrate only while the mixer could deliver the request.
  if (!saturated) {
    integral_ += settings_.rate_i.cwiseProduct(err) * dt_;
    integral_ = integral_.cwiseMax(-settings_.integrator_limit).cwiseMin(settings_.integrator_limit);
  }
  return thrust;
}

}  // namespace slung::sim
