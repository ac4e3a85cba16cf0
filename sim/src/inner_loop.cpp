#include "slung/sim/inner_loop.hpp"

#include "slung/sim/plant.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace slung::sim {
namespace {

void requireVec(const Eigen::Vector3d& v, bool positive, const char* field) {
  for (int i = 0; i < 3; ++i) {
    const bool ok = std::isfinite(v[i]) && (positive ? v[i] > 0.0 : v[i] >= 0.0);
    if (!ok) {
      std::ostringstream msg;
      msg << "inner loop parameter '" << field << "' has " << v[i] << " on axis " << i
          << ": must be " << (positive ? "> 0" : ">= 0");
      throw std::invalid_argument(msg.str());
    }
  }
}

bool finiteCommand(const control::Command& c) {
  return std::isfinite(c.roll) && std::isfinite(c.pitch) && std::isfinite(c.yaw) &&
         std::isfinite(c.thrust);
}

}  // namespace

void InnerLoopParams::validate() const {
  if (!(std::isfinite(rate_hz) && rate_hz >= 250.0 && rate_hz <= 1000.0)) {
    std::ostringstream msg;
    msg << "inner loop parameter 'rate_hz' = " << rate_hz << " is invalid: must be in [250, 1000] Hz";
    throw std::invalid_argument(msg.str());
  }
  requireVec(attitude_p, true, "attitude_p");
  requireVec(max_rate, true, "max_rate");
  requireVec(rate_p, true, "rate_p");
  requireVec(rate_i, false, "rate_i");
  requireVec(rate_d, false, "rate_d");
  requireVec(integrator_limit, false, "integrator_limit");
  if (!(std::isfinite(derivative_cutoff_hz) && derivative_cutoff_hz > 0.0)) {
    throw std::invalid_argument("inner loop parameter 'derivative_cutoff_hz' must be > 0 Hz");
  }
}

InnerLoop::InnerLoop(const InnerLoopParams& params, const PlantParams& airframe)
    : params_(params), mixer_(airframe), inertia_(airframe.uav_inertia) {
  params_.validate();
  dt_ = 1.0 / params_.rate_hz;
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
  const Eigen::Quaterniond qd(rotationFromEuler(Eigen::Vector3d(c.roll, c.pitch, c.yaw)));
  Eigen::Quaterniond qe = attitude.conjugate() * qd;
  if (qe.w() < 0.0) qe.coeffs() = -qe.coeffs();
  Eigen::Vector3d rate_sp = 2.0 * params_.attitude_p.cwiseProduct(qe.vec());
  rate_sp = rate_sp.cwiseMax(-params_.max_rate).cwiseMin(params_.max_rate);

  // Rate PID; D acts on the measured rate (no set-point kick), low-pass filtered.
  const Eigen::Vector3d err = rate_sp - body_rates;
  if (first_) { prev_rates_ = body_rates; first_ = false; }
  const Eigen::Vector3d raw_d = (body_rates - prev_rates_) / dt_;
  prev_rates_ = body_rates;
  const double alpha = 1.0 - std::exp(-2.0 * M_PI * params_.derivative_cutoff_hz * dt_);
  d_filtered_ += alpha * (raw_d - d_filtered_);
  const Eigen::Vector3d accel_cmd = params_.rate_p.cwiseProduct(err) +
                                    integral_ - params_.rate_d.cwiseProduct(d_filtered_);
  const Eigen::Vector3d j_omega = inertia_.cwiseProduct(body_rates);
  const Eigen::Vector3d torque = inertia_.cwiseProduct(accel_cmd) + body_rates.cross(j_omega);

  const double collective = std::clamp(c.thrust, 0.0, thrust_max_total_);
  bool saturated = false;
  const auto thrust = mixer_.mix(collective, torque, &saturated);
  // Anti-windup: integrate only while the mixer could deliver the request.
  if (!saturated) {
    integral_ += params_.rate_i.cwiseProduct(err) * dt_;
    integral_ = integral_.cwiseMax(-params_.integrator_limit).cwiseMin(params_.integrator_limit);
  }
  return thrust;
}

}  // namespace slung::sim
