#include "slung/sim/reference.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace slung::sim {

Reference Reference::fromWaypoints(std::vector<control::Waypoint> waypoints) {
  if (waypoints.empty()) throw std::invalid_argument("reference: at least one waypoint is required");
  for (std::size_t i = 0; i < waypoints.size(); ++i) {
    const auto& w = waypoints[i];
    if (!std::isfinite(w.t) || !w.position.allFinite() || !std::isfinite(w.yaw) || w.t < 0.0) {
      std::ostringstream msg;
      msg << "reference: waypoint " << i << " is not finite or has t < 0 (t = " << w.t << ")";
      throw std::invalid_argument(msg.str());
    }
    if (i > 0 && !(w.t > waypoints[i - 1].t)) {
      std::ostringstream msg;
      msg << "reference: waypoint " << i << " has t = " << w.t
          << " s: times must increase strictly (previous t = " << waypoints[i - 1].t << " s)";
      throw std::invalid_argument(msg.str());
    }
  }
  Reference r;
  r.kind_ = Kind::Waypoints;
  r.waypoints_ = std::move(waypoints);
  return r;
}

Reference Reference::step(const Eigen::Vector3d& from, const Eigen::Vector3d& to, double time, double yaw) {
  if (time <= 0.0) return fromWaypoints({{0.0, to, yaw}});
  return fromWaypoints({{0.0, from, yaw}, {time, from, yaw}, {time + kStepRise, to, yaw}});
}

double Figure8::phase(double tau) const {
  // Ramp: s' = (1 − cos(πτ/ramp))/2 rises 0 → 1; the mirror image at the end.
  const double L = laps * period, D = duration();
  const auto in = [this](double x) { return 0.5 * x - ramp / (2.0 * M_PI) * std::sin(M_PI * x / ramp); };
  if (ramp <= 0.0) return tau;
  if (tau < ramp) return in(tau);
  if (tau > D - ramp) return L - in(D - tau);
  return tau - 0.5 * ramp;
}

Reference Reference::fromFigure8(const Figure8& f) {
  if (!(f.ramp >= 0.0) || f.ramp > 0.5 * f.laps * f.period) {
    throw std::invalid_argument("reference: figure8 ramp must be in [0, laps*period/2] s");
  }
  if (!(f.period > 0.0) || f.laps < 1 || !(f.sample_interval > 0.0) || !(f.start >= 0.0) ||
      !f.centre.allFinite() || !std::isfinite(f.amplitude_x) || !std::isfinite(f.amplitude_y)) {
    throw std::invalid_argument(
        "reference: figure8 needs period > 0, laps >= 1, sample_interval > 0, start >= 0 and finite "
        "centre and amplitudes");
  }
  Reference r;
  r.kind_ = Kind::Figure8;
  r.figure8_ = f;
  const double end = f.start + f.duration();
  if (f.start > 0.0) r.waypoints_.push_back({0.0, f.centre, 0.0});
  const auto n = static_cast<long>(std::llround((end - f.start) / f.sample_interval));
  for (long k = 0; k <= n; ++k) {
    const double t = f.start + (end - f.start) * static_cast<double>(k) / static_cast<double>(n);
    r.waypoints_.push_back({t, r.target(t), 0.0});
  }
  return r;
}

Eigen::Vector3d Reference::target(double t) const {
  if (kind_ == Kind::Figure8) {
    const Figure8& f = figure8_;
    const double tau = t - f.start;
    if (tau <= 0.0 || tau >= f.duration()) return f.centre;
    const double w = 2.0 * M_PI / f.period, s = f.phase(tau);
    return f.centre + Eigen::Vector3d(f.amplitude_x * std::sin(w * s),
                                      f.amplitude_y * std::sin(2.0 * w * s), 0.0);
  }
  // Linear in time from one waypoint to the next (arrive at p_i at t_i); the first before it
  // starts, the last after it ends.
  if (t <= waypoints_.front().t) return waypoints_.front().position;
  if (t >= waypoints_.back().t) return waypoints_.back().position;
  std::size_t i = 0;
  while (waypoints_[i + 1].t <= t) ++i;
  const auto& a = waypoints_[i];
  const auto& b = waypoints_[i + 1];
  return a.position + (b.position - a.position) * ((t - a.t) / (b.t - a.t));
}

double Reference::yaw(double t) const {
  if (kind_ == Kind::Figure8) return 0.0;
  std::size_t i = 0;
  while (i + 1 < waypoints_.size() && waypoints_[i + 1].t <= t) ++i;
  return waypoints_[i].yaw;
}

double Reference::lastChangeTime() const {
  if (kind_ == Kind::Figure8) return figure8_.start + figure8_.duration();
  return waypoints_.back().t;
}

Eigen::Vector3d Reference::previousTarget() const {
  if (kind_ == Kind::Figure8 || waypoints_.size() < 2) return finalTarget();
  return waypoints_[waypoints_.size() - 2].position;
}

}  // namespace slung::sim
