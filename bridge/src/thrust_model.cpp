#include "slung/bridge/thrust_model.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace slung::bridge {
FieldErrors validate(const ThrustModelSettings& s) {
  FieldChecker c;
  c.check("hover_throttle", s.hover_throttle, s.hover_throttle > 0.0 && s.hover_throttle < 1.0,
          "in (0, 1)");
  c.inRange("curve", s.curve, 0.0, 1.0);
  c.inRange("min", s.min, 0.0, 1.0);
  c.check("max", s.max, s.max > s.min && s.max <= 1.0, "in (min, 1]");
  c.check("hover_min", s.hover_min, s.hover_min > 0.0 && s.hover_min < 1.0, "in (0, 1)");
  c.check("hover_max", s.hover_max, s.hover_max > s.hover_min && s.hover_max < 1.0,
          "in (hover_min, 1)");
  c.positive("hover_time_constant", s.hover_time_constant, "s");
  return c.take();
}

const ThrustModelSettings& requireValid(const ThrustModelSettings& s) {
  throwIfInvalid("ThrustModelSettings", validate(s));
  return s;
}

ThrustModel::ThrustModel(const ThrustModelSettings& settings, double hover_force)
    : settings_(requireValid(settings)) {
  if (!(std::isfinite(hover_force) && hover_force > 0.0)) {
    throw std::invalid_argument("thrust model: hover force must be > 0 N");
  }
  hover_force_ = hover_force;
  hover_ = settings_.hover_throttle;
}

void ThrustModel::setHoverThrottle(double h) noexcept {
  if (std::isfinite(h)) hover_ = std::clamp(h, settings_.hover_min, settings_.hover_max);
}

double ThrustModel::force(double u) const noexcept { return hover_force_ * curve(u) / curve(hover_); }

double ThrustModel::normalised(double force) const noexcept {
  if (!std::isfinite(force)) return std::clamp(hover_, settings_.min, settings_.max);
  const double c = std::max(0.0, force) / hover_force_ * curve(hover_);  // = g(u)
  const double k = settings_.curve;
  double u = c;
  if (k > 1e-9) u = (-(1.0 - k) + std::sqrt((1.0 - k) * (1.0 - k) + 4.0 * k * c)) / (2.0 * k);
  return std::clamp(u, settings_.min, settings_.max);
}

bool HoverThrottleEstimator::update(double u, double cos_tilt, double a_z, double gravity, double dt) noexcept {
  const ThrustModelSettings& s = model_.settings();
  if (!s.estimate_hover) return false;
  if (!(std::isfinite(u) && std::isfinite(cos_tilt) && std::isfinite(a_z) && std::isfinite(dt))) return false;
  if (std::abs(a_z) > 3.0 || cos_tilt < std::cos(0.5) || dt <= 0.0 || u <= s.min || u >= s.max) return false;
  const double k = s.curve;
  const double gu = (1.0 - k) * u + k * u * u;
  const double g_hover = gu * cos_tilt / (1.0 + a_z / gravity);  // g(h) this sample implies
  double h = g_hover;
  if (k > 1e-9) h = (-(1.0 - k) + std::sqrt((1.0 - k) * (1.0 - k) + 4.0 * k * g_hover)) / (2.0 * k);
  const double alpha = std::min(1.0, dt / s.hover_time_constant);
  model_.setHoverThrottle(model_.hoverThrottle() + alpha * (h - model_.hoverThrottle()));
  ++used_;
  return true;
}

double angleBoostCompensated(double u, double roll, double pitch, double u_min, double u_max) noexcept {
  return std::clamp(u * std::cos(roll) * std::cos(pitch), u_min, u_max);
}

}  // namespace slung::bridge
