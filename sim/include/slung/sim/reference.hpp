#pragma once
// What the UAV is asked to do: timestamped waypoints (a step is two of them) or the fixed
// figure-8 of the thesis (6.5.1). It gives both the waypoint list the controller receives
// (preview) and the requested target at any time, which the metrics measure against.
#include "slung/control/controller.hpp"

#include <Eigen/Core>

#include <vector>

namespace slung::sim {

struct Figure8 {
  Eigen::Vector3d centre{0.0, 0.0, 2.0};  ///< [m]; flown at the centre's height
  double amplitude_x = 10.0;  ///< x = centre.x + a_x·sin(2πτ/P) [m]
  double amplitude_y = 5.0;   ///< y = centre.y + a_y·sin(4πτ/P) [m]
  double period = 20.0;       ///< P [s], one lap
  int laps = 2;
  double start = 0.0;         ///< time the figure starts [s] (τ = t − start); holds the centre before
  /// Speed ramp [s], ≥ 0: the figure's phase speeds up from 0 over the first `ramp` seconds and
  /// slows to 0 over the last (a raised cosine), so it can be entered from and left to hover;
  /// the figure then lasts laps·period + ramp. 0: the thesis's form, entered at full speed
  /// (4.4 m/s for the default), which nothing starting from rest can follow.
  double ramp = 0.0;
  /// Phase s(τ) [s] of the figure at τ = t − start (τ itself when ramp = 0), and its end τ.
  double phase(double tau) const;
  double duration() const { return laps * period + ramp; }
  double sample_interval = 0.1;  ///< waypoint spacing given to the controller [s]
};

class Reference {
 public:
  enum class Kind { Waypoints, Figure8 };

  /// Waypoints with arrival times, strictly increasing, at least one; the target moves linearly
  /// in time from one to the next and holds the last. Throws std::invalid_argument.
  static Reference fromWaypoints(std::vector<control::Waypoint> waypoints);
  /// A step: hold `from` until `time`, then the target is `to` (jumping within kStepRise).
  /// time = 0: one waypoint `to` (no preview; the vehicle is expected to start at `from`).
  static Reference step(const Eigen::Vector3d& from, const Eigen::Vector3d& to, double time, double yaw = 0.0);
  static constexpr double kStepRise = 0.01;  ///< [s]
  /// The figure-8; after the last lap the target holds the centre. Throws std::invalid_argument.
  static Reference fromFigure8(const Figure8& f);

  Kind kind() const { return kind_; }
  /// Requested target position at time t [m].
  Eigen::Vector3d target(double t) const;
  /// Desired heading at time t [rad].
  double yaw(double t) const;
  /// The waypoints handed to Controller::setWaypoints (the figure-8 sampled densely).
  const std::vector<control::Waypoint>& waypoints() const { return waypoints_; }
  /// Time of the last change of the target [s] (the last waypoint; the figure-8's end).
  double lastChangeTime() const;
  /// The target before the last change, and after it (the last move, for overshoot metrics).
  Eigen::Vector3d previousTarget() const;
  Eigen::Vector3d finalTarget() const { return waypoints_.back().position; }
  /// Where the vehicle starts: the target at t = 0.
  Eigen::Vector3d initialPosition() const { return target(0.0); }
  const Figure8& figure8() const { return figure8_; }

 private:
  Kind kind_ = Kind::Waypoints;
  std::vector<control::Waypoint> waypoints_;
  Figure8 figure8_;
};

}  // namespace slung::sim
