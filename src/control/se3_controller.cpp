#include "slung/control/se3_controller.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "slung/control/se3_attitude.hpp"

namespace slung::control {
namespace {

std::string bad(const std::string& field, double value, const std::string& range) {
  std::ostringstream s;
  s << field << " = " << value << " is invalid: allowed " << range;
  return s.str();
}

bool finiteNonNegative(double x) { return std::isfinite(x) && x >= 0.0; }

std::string checkGains(const char* name, const Eigen::Vector3d& k, const char* unit) {
  for (int i = 0; i < 3; ++i)
    if (!finiteNonNegative(k(i)))
      return bad(std::string("Se3Params.") + name + "[" + std::to_string(i) + "]", k(i),
                 std::string(">= 0 ") + unit);
  return {};
}

bool finite(const Command& c) {
  return std::isfinite(c.roll) && std::isfinite(c.pitch) && std::isfinite(c.yaw) &&
         std::isfinite(c.thrust);
}

}  // namespace

std::string validationError(const Se3Params& p, const model::VehicleParams& vehicle) {
  if (!(std::isfinite(vehicle.uav_mass) && vehicle.uav_mass > 0.0))
    return bad("VehicleParams.uav_mass", vehicle.uav_mass, "> 0 [kg]");
  if (!finiteNonNegative(vehicle.payload_mass))
    return bad("VehicleParams.payload_mass", vehicle.payload_mass, ">= 0 [kg]");
  if (!(std::isfinite(vehicle.gravity) && vehicle.gravity > 0.0))
    return bad("VehicleParams.gravity", vehicle.gravity, "> 0 [m/s^2]");
  if (auto e = checkGains("kx", p.kx, "[1/s^2]"); !e.empty()) return e;
  if (auto e = checkGains("kv", p.kv, "[1/s]"); !e.empty()) return e;
  if (auto e = checkGains("ki", p.ki, "[1/s^3]"); !e.empty()) return e;
  if (!finiteNonNegative(p.integral_limit))
    return bad("Se3Params.integral_limit", p.integral_limit, ">= 0 [m/s^2]");
  if (!(p.jerk_lead >= 0.0 && p.jerk_lead <= 1.0))
    return bad("Se3Params.jerk_lead", p.jerk_lead, "[0, 1] [s]");
  if (!(p.tilt_max > 0.0 && p.tilt_max <= 1.4))
    return bad("Se3Params.tilt_max", p.tilt_max, "(0, 1.4] [rad]");
  const double hover = vehicle.hoverThrust();
  std::ostringstream hover_s;
  hover_s << hover;
  if (!(finiteNonNegative(p.thrust_min) && p.thrust_min < hover))
    return bad("Se3Params.thrust_min", p.thrust_min,
               "[0, hover thrust M_t*g = " + hover_s.str() + ") [N]");
  if (!(p.thrust_max > hover))
    return bad("Se3Params.thrust_max", p.thrust_max, "> hover thrust M_t*g = " + hover_s.str() + " [N]");
  if (p.bad_measurement_hold_ticks < 0)
    return bad("Se3Params.bad_measurement_hold_ticks", p.bad_measurement_hold_ticks, ">= 0");
  if (auto e = validationError(p.reference); !e.empty()) return "Se3Params.reference: " + e;
  if (auto e = validationError(p.estimator); !e.empty()) return "Se3Params.estimator: " + e;
  return {};
}

namespace {
// Validates before any member is built, so that a bad parameter gives the full message.
const Se3Params& validated(const Se3Params& p, const model::VehicleParams& v) {
  if (auto e = validationError(p, v); !e.empty()) throw std::invalid_argument(e);
  return p;
}
}  // namespace

Se3Controller::Se3Controller(const model::VehicleParams& vehicle, const Se3Params& params)
    : params_(validated(params, vehicle)),
      mass_(vehicle.totalMass()),
      gravity_(vehicle.gravity),
      thrust_max_(std::min(params.thrust_max, vehicle.maxThrust())),
      shaper_(params.reference),
      estimator_(params.estimator) {
  last_command_ = levelHover();
}

bool Se3Controller::setWaypoints(std::span<const Waypoint> waypoints) {
  const double now = have_time_ ? t_last_ : -std::numeric_limits<double>::infinity();
  return shaper_.setWaypoints(waypoints, now);
}

Command Se3Controller::levelHover() const noexcept {
  Command c;
  c.yaw = std::isfinite(last_command_.yaw) ? last_command_.yaw : 0.0;
  c.thrust = std::clamp(mass_ * gravity_, params_.thrust_min, thrust_max_);
  return c;
}

Command Se3Controller::control(const Eigen::Vector3d& p, const Eigen::Vector3d& v,
                               double dt) noexcept {
  const ReferenceState& ref = shaper_.state();
  const Eigen::Vector3d e_x = p - ref.p;
  const Eigen::Vector3d e_v = v - ref.v;
  if (dt > 0.0 && shaper_.waypointCount() > 0) {
    integral_ += dt * params_.ki.cwiseProduct(e_x);
    integral_ = integral_.cwiseMax(-params_.integral_limit).cwiseMin(params_.integral_limit);
  }
  // Lee et al. (2010), eq. for the desired thrust vector, with z up: f = M(−kx e_x − kv e_v
  // + g e3 + ẍ_d), plus the integral and the jerk lead.
  const Eigen::Vector3d acc = -params_.kx.cwiseProduct(e_x) - params_.kv.cwiseProduct(e_v) -
                              integral_ + ref.a + params_.jerk_lead * ref.j +
                              Eigen::Vector3d(0.0, 0.0, gravity_);
  Eigen::Vector3d f = mass_ * acc;

  // Tilt cone: keep the vertical part (altitude first), scale the horizontal part. A floor on
  // f_z keeps the direction defined when the reference asks to fall faster than g.
  const double fz_min = std::max(params_.thrust_min, 0.01 * mass_ * gravity_);
  f.z() = std::max(f.z(), fz_min);
  const double h = std::hypot(f.x(), f.y());
  const double h_max = f.z() * std::tan(params_.tilt_max);
  if (h > h_max) {
    f.x() *= h_max / h;
    f.y() *= h_max / h;
  }

  const Eigen::Vector3d att = attitudeFromThrustVector(f, ref.yaw);
  Command c;
  c.roll = att.x();
  c.pitch = att.y();
  c.yaw = att.z();
  // Lee's thrust: the projection of f onto the measured body z axis.
  const double thrust = f.dot(bodyZFromRollPitchYaw(attitude_));
  c.thrust = std::clamp(thrust, params_.thrust_min, thrust_max_);
  return c;
}

Output Se3Controller::update(const Measurement& m) noexcept {
  Output out;
  const bool time_ok = std::isfinite(m.t) && !(have_time_ && m.t < t_last_);
  if (!time_ok) {
    // Cannot propagate anything without a usable time stamp: repeat the last command briefly,
    // then level out.
    ++bad_ticks_;
    out.command = (have_command_ && bad_ticks_ <= params_.bad_measurement_hold_ticks)
                      ? last_command_
                      : levelHover();
    last_command_ = out.command;
    have_command_ = true;
    out.status = Status::BadMeasurement;
    out.reference_position = shaper_.started() ? shaper_.state().p : estimator_.position();
    return out;
  }
  bad_ticks_ = 0;
  const double dt = have_time_ ? m.t - t_last_ : 0.0;
  t_last_ = m.t;
  have_time_ = true;

  const bool pos_finite = m.position.allFinite();
  const bool att_finite = m.attitude.allFinite();
  const bool rejected = (m.position_valid && !pos_finite) || (m.attitude_valid && !att_finite);

  // Predict with the acceleration the last command should have produced over [t_last, t].
  if (estimator_.initialised()) {
    Eigen::Vector3d a = Eigen::Vector3d::Zero();
    if (have_command_)
      a = last_command_.thrust / mass_ * bodyZFromRollPitchYaw(attitude_) -
          Eigen::Vector3d(0.0, 0.0, gravity_);
    estimator_.predict(dt, a);
  }
  if (m.attitude_valid && att_finite) attitude_ = m.attitude;
  if (m.position_valid && pos_finite) estimator_.correct(m.position);

  if (!estimator_.initialised()) {
    // No position fix yet: nothing to hold, so level hover.
    out.command = levelHover();
    out.status = rejected ? Status::BadMeasurement : Status::NotInitialised;
    last_command_ = out.command;
    have_command_ = true;
    return out;
  }
  if (!shaper_.started()) shaper_.start(m.t, estimator_.position(), attitude_.z());
  shaper_.advance(m.t);

  out.command = control(estimator_.position(), estimator_.velocity(), dt);
  out.status = rejected                          ? Status::BadMeasurement
               : shaper_.waypointCount() == 0 ? Status::NotInitialised
                                              : Status::Ok;
  if (!finite(out.command)) {
    // Should not happen (all inputs are finite by now); never let a NaN reach the vehicle.
    out.command = levelHover();
    out.status = Status::HoverFallback;
  }
  last_command_ = out.command;
  have_command_ = true;
  out.reference_position = shaper_.state().p;
  return out;
}

}  // namespace slung::control
