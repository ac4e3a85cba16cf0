#include "slung/control/se3_controller.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "slung/model/attitude.hpp"

namespace slung::control {
namespace {

bool finite(const Command& c) {
  return std::isfinite(c.roll) && std::isfinite(c.pitch) && std::isfinite(c.yaw) &&
         std::isfinite(c.thrust);
}

}  // namespace

FieldErrors validate(const Se3Settings& s, const model::VehicleParams& vehicle) {
  FieldChecker c;
  // The baseline needs only the masses and gravity (a payload of 0 is allowed: no load).
  c.positive("vehicle.uav_mass", vehicle.uav_mass, "kg");
  c.nonNegative("vehicle.payload_mass", vehicle.payload_mass, "kg");
  c.positive("vehicle.gravity", vehicle.gravity, "m/s^2");
  const bool vehicle_ok = c.errors().empty();
  c.eachNonNegative("kx", s.kx, "1/s^2");
  c.eachNonNegative("kv", s.kv, "1/s");
  c.eachNonNegative("ki", s.ki, "1/s^3");
  c.nonNegative("integral_limit", s.integral_limit, "m/s^2");
  c.inRange("jerk_lead", s.jerk_lead, 0.0, 1.0, "s");
  c.check("tilt_max", s.tilt_max, s.tilt_max > 0.0 && s.tilt_max <= 1.4, "in (0, 1.4]", "rad");
  if (vehicle_ok) {
    const double hover = vehicle.hoverThrust();
    std::ostringstream h;
    h << hover;
    c.check("thrust_min", s.thrust_min, s.thrust_min >= 0.0 && s.thrust_min < hover,
            "in [0, hover thrust M_t*g = " + h.str() + ")", "N");
    c.checkNotNan("thrust_max", s.thrust_max, s.thrust_max > hover,
                  "> hover thrust M_t*g = " + h.str() + " (inf: the vehicle's capacity)", "N");
  }
  c.check("bad_measurement_hold_ticks", s.bad_measurement_hold_ticks,
          s.bad_measurement_hold_ticks >= 0, ">= 0");
  c.nested("reference", validate(s.reference));
  c.nested("estimator", validate(s.estimator));
  return c.take();
}

const Se3Settings& requireValid(const Se3Settings& s, const model::VehicleParams& vehicle) {
  throwIfInvalid("Se3Settings", validate(s, vehicle));
  return s;
}

Se3Controller::Se3Controller(const model::VehicleParams& vehicle, const Se3Settings& settings)
    : settings_(requireValid(settings, vehicle)),
      mass_(vehicle.totalMass()),
      gravity_(vehicle.gravity),
      thrust_max_(std::min(settings.thrust_max, vehicle.maxThrust())),
      shaper_(settings.reference),
      estimator_(settings.estimator) {
  last_command_ = levelHover();
}

bool Se3Controller::setWaypoints(std::span<const Waypoint> waypoints) {
  const double now = have_time_ ? t_last_ : -std::numeric_limits<double>::infinity();
  return shaper_.setWaypoints(waypoints, now);
}

Command Se3Controller::levelHover() const noexcept {
  Command c;
  c.yaw = std::isfinite(last_command_.yaw) ? last_command_.yaw : 0.0;
  c.thrust = std::clamp(mass_ * gravity_, settings_.thrust_min, thrust_max_);
  return c;
}

Command Se3Controller::control(const Eigen::Vector3d& p, const Eigen::Vector3d& v,
                               double dt) noexcept {
  const ReferenceState& ref = shaper_.state();
  const Eigen::Vector3d e_x = p - ref.p;
  const Eigen::Vector3d e_v = v - ref.v;
  if (dt > 0.0 && shaper_.waypointCount() > 0) {
    integral_ += dt * settings_.ki.cwiseProduct(e_x);
    integral_ = integral_.cwiseMax(-settings_.integral_limit).cwiseMin(settings_.integral_limit);
  }
  // Lee et al. (2010), eq. for the desired thrust vector, with z up: f = M(−kx e_x − kv e_v
  // + g e3 + ẍ_d), plus the integral and the jerk lead.
  const Eigen::Vector3d acc = -settings_.kx.cwiseProduct(e_x) - settings_.kv.cwiseProduct(e_v) -
                              integral_ + ref.a + settings_.jerk_lead * ref.j +
                              Eigen::Vector3d(0.0, 0.0, gravity_);
  Eigen::Vector3d f = mass_ * acc;

  // Tilt cone: keep the vertical part (altitude first), scale the horizontal part. A floor on
  // f_z keeps the direction defined when the reference asks to fall faster than g.
  const double fz_min = std::max(settings_.thrust_min, 0.01 * mass_ * gravity_);
  f.z() = std::max(f.z(), fz_min);
  const double h = std::hypot(f.x(), f.y());
  const double h_max = f.z() * std::tan(settings_.tilt_max);
  if (h > h_max) {
    f.x() *= h_max / h;
    f.y() *= h_max / h;
  }

  const Eigen::Vector3d att = model::attitudeFromThrustVector(f, ref.yaw);
  Command c;
  c.roll = att.x();
  c.pitch = att.y();
  c.yaw = att.z();
  // Lee's thrust: the projection of f onto the measured body z axis.
  const double thrust = f.dot(model::thrustDirection(attitude_));
  c.thrust = std::clamp(thrust, settings_.thrust_min, thrust_max_);
  return c;
}

Output Se3Controller::update(const Measurement& m) noexcept {
  Output out;
  const bool time_ok = std::isfinite(m.t) && !(have_time_ && m.t < t_last_);
  if (!time_ok) {
    // Cannot propagate anything without a usable time stamp: repeat the last command briefly,
    // then level out.
    ++bad_ticks_;
    out.command = (have_command_ && bad_ticks_ <= settings_.bad_measurement_hold_ticks)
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
      a = last_command_.thrust / mass_ * model::thrustDirection(attitude_) -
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
