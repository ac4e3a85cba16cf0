#include "slung/control/reference_shaper.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>
#include <stdexcept>

namespace slung::control {
namespace {

// Wraps an angle to (−π, π].
double wrapAngle(double a) {
  a = std::remainder(a, 2.0 * std::numbers::pi);
  return a <= -std::numbers::pi ? a + 2.0 * std::numbers::pi : a;
}

// Scales v into the ball of radius r (keeps direction).
void clampNorm(Eigen::Vector3d& v, double r) {
  const double n = v.norm();
  if (n > r) v *= r / n;
}

}  // namespace

FieldErrors validate(const ReferenceShaperSettings& s) {
  FieldChecker c;
  c.positive("v_max", s.v_max, "m/s");
  c.positive("a_max", s.a_max, "m/s^2");
  c.positive("j_max", s.j_max, "m/s^3");
  c.positive("yaw_rate_max", s.yaw_rate_max, "rad/s");
  c.inRange("bandwidth", s.bandwidth, 0.1, 50.0, "rad/s");
  c.inRange("step", s.step, 1e-5, 0.05, "s");
  // Explicit integration of the jerk loop needs k_a·h ≤ 1 (k_a = 3ω) to stay monotone.
  if (s.step >= 1e-5 && s.step <= 0.05 && 3.0 * s.bandwidth * s.step > 1.0)
    c.check("step", s.step, false, "<= 1/(3*bandwidth) s, so that the jerk loop stays stable");
  return c.take();
}

const ReferenceShaperSettings& requireValid(const ReferenceShaperSettings& s) {
  throwIfInvalid("ReferenceShaperSettings", validate(s));
  return s;
}

ReferenceShaper::ReferenceShaper(const ReferenceShaperSettings& settings)
    : settings_(requireValid(settings)) {
  const double w = settings_.bandwidth;
  k_a_ = 3.0 * w;
  k_v_ = w;
  k_p_ = w / 3.0;
}

bool ReferenceShaper::setWaypoints(std::span<const Waypoint> waypoints, double earliest_time) {
  std::ostringstream err;
  if (waypoints.empty()) {
    error_ = "no waypoints given: at least one is needed";
    return false;
  }
  for (std::size_t i = 0; i < waypoints.size(); ++i) {
    const Waypoint& w = waypoints[i];
    if (!std::isfinite(w.t)) {
      err << "waypoint " << i << ": t = " << w.t << " is not finite";
    } else if (!w.position.allFinite()) {
      err << "waypoint " << i << ": position = (" << w.position.x() << ", " << w.position.y()
          << ", " << w.position.z() << ") is not finite";
    } else if (!std::isfinite(w.yaw)) {
      err << "waypoint " << i << ": yaw = " << w.yaw << " is not finite";
    } else if (w.t < earliest_time) {
      err << "waypoint " << i << ": t = " << w.t << " s is in the past (current time "
          << earliest_time << " s); allowed t >= " << earliest_time;
    } else if (i > 0 && !(w.t > waypoints[i - 1].t)) {
      err << "waypoint " << i << ": t = " << w.t << " s does not come after waypoint " << i - 1
          << " (t = " << waypoints[i - 1].t << " s); times must strictly increase";
    } else {
      continue;
    }
    error_ = err.str();
    return false;
  }
  waypoints_.assign(waypoints.begin(), waypoints.end());
  error_.clear();
  anchor_pending_ = true;  // anchored at the next advance(), from wherever the shaper is then
  return true;
}

void ReferenceShaper::start(double t, const Eigen::Vector3d& p, double yaw) noexcept {
  state_ = ReferenceState{};
  state_.t = t;
  state_.p = p;
  state_.yaw = wrapAngle(yaw);
  started_ = true;
  anchor();
}

void ReferenceShaper::anchor() noexcept {
  anchor_t_ = state_.t;
  anchor_p_ = state_.p;
  anchor_yaw_ = state_.yaw;
  anchor_pending_ = false;
}

void ReferenceShaper::target(double t, Eigen::Vector3d& r, Eigen::Vector3d& r_dot) const noexcept {
  r_dot.setZero();
  if (waypoints_.empty()) {
    r = anchor_p_;
    return;
  }
  // First waypoint after t (binary search: no allocation, O(log n)).
  const auto next = std::upper_bound(waypoints_.begin(), waypoints_.end(), t,
                                     [](double tt, const Waypoint& w) { return tt < w.t; });
  if (next == waypoints_.end()) {
    r = waypoints_.back().position;
    return;
  }
  const bool first = next == waypoints_.begin();
  const double t0 = first ? anchor_t_ : std::prev(next)->t;
  const Eigen::Vector3d& p0 = first ? anchor_p_ : std::prev(next)->position;
  const double span = next->t - t0;
  if (!(span > 0.0) || t <= t0) {
    // Waypoint due no later than the anchor (or t before it): the target is the waypoint.
    r = span > 0.0 ? p0 : next->position;
    return;
  }
  const double s = (t - t0) / span;
  r = p0 + s * (next->position - p0);
  r_dot = (next->position - p0) / span;
}

double ReferenceShaper::targetYaw(double t) const noexcept {
  if (waypoints_.empty()) return anchor_yaw_;
  const auto next = std::upper_bound(waypoints_.begin(), waypoints_.end(), t,
                                     [](double tt, const Waypoint& w) { return tt < w.t; });
  if (next == waypoints_.end()) return wrapAngle(waypoints_.back().yaw);
  const bool first = next == waypoints_.begin();
  const double t0 = first ? anchor_t_ : std::prev(next)->t;
  const double y0 = first ? anchor_yaw_ : std::prev(next)->yaw;
  const double span = next->t - t0;
  if (!(span > 0.0) || t <= t0) return wrapAngle(span > 0.0 ? y0 : next->yaw);
  // Shortest way round between consecutive headings.
  return wrapAngle(y0 + (t - t0) / span * wrapAngle(next->yaw - y0));
}

double ReferenceShaper::stoppingSpeed(double d) const noexcept {
  // Largest v from which a stop with jerk j and deceleration a covers d:
  // d = v²/(2a) + v·a/(2j) (ramp of a up and down, approximated) → positive root in v.
  const double a = 0.8 * settings_.a_max;  // margin for the lag of the jerk loop
  const double c = a / (2.0 * settings_.j_max);
  return a * (-c + std::sqrt(c * c + 2.0 * d / a));
}

double ReferenceShaper::stoppingSpeedSlope(double d) const noexcept {
  const double a = 0.8 * settings_.a_max;
  const double c = a / (2.0 * settings_.j_max);
  return 1.0 / std::sqrt(c * c + 2.0 * d / a);  // d v_stop / d d
}

void ReferenceShaper::segmentEnd(double t, Eigen::Vector3d& end, double& speed_after) const noexcept {
  speed_after = 0.0;
  if (waypoints_.empty()) {
    end = anchor_p_;
    return;
  }
  const auto next = std::upper_bound(waypoints_.begin(), waypoints_.end(), t,
                                     [](double tt, const Waypoint& w) { return tt < w.t; });
  if (next == waypoints_.end()) {
    end = waypoints_.back().position;
    return;
  }
  end = next->position;
  const auto after = std::next(next);
  if (after != waypoints_.end())
    speed_after = (after->position - next->position).norm() / (after->t - next->t);
}

void ReferenceShaper::step(double h) noexcept {
  ReferenceState& s = state_;
  Eigen::Vector3d r, r_dot;
  target(s.t + h, r, r_dot);

  // Velocity set-point: target velocity plus a pull towards the target that a jerk-limited stop
  // can always undo; its rate of change along the way is fed forward to the acceleration.
  const Eigen::Vector3d e = r - s.p;
  const double d = e.norm();
  Eigen::Vector3d v_des = r_dot;
  Eigen::Vector3d a_ff = Eigen::Vector3d::Zero();
  if (d > 1e-12) {
    const Eigen::Vector3d e_hat = e / d;
    const double v_lin = k_p_ * d, v_stop = stoppingSpeed(d);
    v_des += std::min(v_lin, v_stop) * e_hat;
    // Feed-forward only on the braking branch; the linear branch is the triple pole as is.
    if (v_stop < v_lin) a_ff = stoppingSpeedSlope(d) * e_hat.dot(r_dot - s.v) * e_hat;
  }
  // Brake in time for the end of the target's segment when the target slows down there.
  Eigen::Vector3d w;
  double speed_after = 0.0;
  segmentEnd(s.t + h, w, speed_after);
  const Eigen::Vector3d e_w = w - s.p;
  const double d_w = e_w.norm();
  const double cap = std::min(stoppingSpeed(d_w) + speed_after, settings_.v_max);
  const double v_des_norm = v_des.norm();
  if (v_des_norm > cap) {
    v_des *= cap / v_des_norm;
    // Along the capped direction the set-point changes at v_stop'(d_w)·ḋ_w.
    const double d_w_dot = d_w > 1e-12 ? -(e_w / d_w).dot(s.v) : 0.0;
    a_ff = (cap < settings_.v_max ? stoppingSpeedSlope(d_w) * d_w_dot : 0.0) * (v_des / cap);
  }

  Eigen::Vector3d a_des = a_ff + k_v_ * (v_des - s.v);
  clampNorm(a_des, settings_.a_max);
  // Speed can still level off at v_max: accelerating along v at a_par needs a_par²/(2j) of
  // speed margin to ramp a_par back to zero.
  const double speed = s.v.norm();
  if (speed > 1e-9) {
    const Eigen::Vector3d v_hat = s.v / speed;
    const double a_par = a_des.dot(v_hat);
    const double a_par_max = std::sqrt(2.0 * settings_.j_max * std::max(settings_.v_max - speed, 0.0));
    if (a_par > a_par_max) a_des -= (a_par - a_par_max) * v_hat;
  }

  Eigen::Vector3d j = k_a_ * (a_des - s.a);
  clampNorm(j, settings_.j_max);

  // Exact integration with constant jerk over the step.
  s.p += h * (s.v + h * (0.5 * s.a + h / 6.0 * j));
  s.v += h * (s.a + 0.5 * h * j);
  s.a += h * j;
  s.j = j;
  // Hard limits (projections are no-ops in normal operation; they guard against round-off and
  // corner cases of the cascade).
  clampNorm(s.a, settings_.a_max);
  const double v_norm = s.v.norm();
  if (v_norm > settings_.v_max) {
    const Eigen::Vector3d v_hat = s.v / v_norm;
    s.v = settings_.v_max * v_hat;
    const double a_par = s.a.dot(v_hat);
    if (a_par > 0.0) s.a -= a_par * v_hat;
  }

  // Heading: rate-limited tracking of the interpolated waypoint heading.
  const double yaw_err = wrapAngle(targetYaw(s.t + h) - s.yaw);
  s.yaw_rate = std::clamp(settings_.bandwidth * yaw_err, -settings_.yaw_rate_max, settings_.yaw_rate_max);
  s.yaw = wrapAngle(s.yaw + h * s.yaw_rate);
  s.t += h;
}

const ReferenceState& ReferenceShaper::advance(double t) noexcept {
  if (!started_ || !std::isfinite(t)) return state_;
  if (anchor_pending_) anchor();
  const double dt = t - state_.t;
  if (!(dt > 0.0)) return state_;
  // Bounded work per call: after a gap longer than kMaxSteps steps (a stalled caller) the
  // reference pauses for the excess and is integrated over the last kMaxSteps steps only, so
  // the step never grows past the configured one (stability of the jerk loop needs k_a·h ≤ 1).
  constexpr double kMaxSteps = 1000.0;
  if (dt > kMaxSteps * settings_.step) state_.t = t - kMaxSteps * settings_.step;
  const double n = std::max(1.0, std::ceil((t - state_.t) / settings_.step - 1e-9));
  const double h = (t - state_.t) / n;
  const double t_end = t;
  for (int i = 0; i < static_cast<int>(n); ++i) step(h);
  state_.t = t_end;  // no drift from summing h
  return state_;
}

}  // namespace slung::control
