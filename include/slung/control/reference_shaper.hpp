#pragma once
// Payload-unaware reference shaping for the SE(3) baseline (thesis 6.5.2): timed waypoints →
// a smooth position/velocity/acceleration/jerk reference that honours speed, acceleration and
// jerk limits, in the spirit of the MRS system's MPC tracker (Baca et al. 2021), which filters
// the user's set-points through a constrained triple integrator before the SE(3) controller.
//
// Target path. The waypoints, preceded by an anchor (the shaper's own position when the
// waypoints take effect), define a target r(t) that moves linearly in time from one waypoint to
// the next (arrive at p_i at t_i) and holds the last one. To hold and then step, give a waypoint
// at the current position with the hold time, followed by the step target a moment later.
//
// Shaping. A triple integrator p⃛ = j tracks r(t) with a cascade of saturated loops (all norms
// Euclidean in W, so the limits do not depend on the direction of flight):
//   v_des = sat_vmax( ṙ + ê·s(|e|) ),  e = r − p,  s(d) = min(k_p·d, v_stop(d)),
//           |v_des| also ≤ v_stop(|w − p|) + |ṙ_next|: brake for the end w of the target's
//           current segment when the target slows down there (ṙ_next: its velocity after w),
//   a_des = sat_amax( dv_des/dt + k_v·(v_des − v) ), the feed-forward dv_des/dt = ê·s'(d)·ḋ
//           removing the lag of the velocity loop while braking; its component along v capped
//           so that the speed can still level off at v_max with the jerk limit,
//   j     = sat_jmax( k_a·(a_des − a) ),
// with v_stop(d) the speed from which a jerk-limited stop at 0.8·a_max covers d, and gains from
// a triple pole at −ω in the unsaturated regime: k_a = 3ω, k_v = ω, k_p = ω/3. |a| ≤ a_max and
// |j| ≤ j_max hold by construction; |v| ≤ v_max is enforced by a final projection that is
// inactive in normal operation. A target the limits cannot follow in time is simply reached as
// soon as they allow. Integration is exact for piecewise-constant jerk over internal steps.
//
// Allocation: setWaypoints() copies the waypoints (setup path); start()/advance() allocate
// nothing and never throw. Not thread-safe.
#include <Eigen/Core>

#include <cstddef>
#include <span>
#include <string>
#include <vector>

#include "slung/common/validation.hpp"
#include "slung/control/controller.hpp"

namespace slung::control {

/// Limits and tuning of the reference shaper. Defaults: agile flight of the thesis's 2 kg UAV
/// with a 0.5 kg payload (speed as the thesis's MPC soft limit, acceleration ≈ 22° of tilt).
struct ReferenceShaperSettings {
  double v_max = 5.0;         ///< speed limit |v| [m/s], > 0; default 5
  double a_max = 4.0;         ///< acceleration limit |a| [m/s²], > 0; default 4
  double j_max = 20.0;        ///< jerk limit |j| [m/s³], > 0; default 20
  double yaw_rate_max = 1.5;  ///< heading rate limit [rad/s], > 0; default 1.5
  double bandwidth = 6.0;     ///< ω of the unsaturated regime (triple pole) [rad/s], in [0.1, 50]; default 6
  /// Internal integration step [s], in [1e-5, 0.05] and ≤ 1/(3·bandwidth); default 0.001.
  double step = 0.001;
};

/// Every setting outside its range (slung/common/validation.hpp); empty when valid.
FieldErrors validate(const ReferenceShaperSettings& s);
/// Throws ValidationError when validate(s) is not empty; returns s.
const ReferenceShaperSettings& requireValid(const ReferenceShaperSettings& s);

/// The shaped reference at time t (all in W, SI).
struct ReferenceState {
  double t = 0.0;                               ///< [s]
  Eigen::Vector3d p = Eigen::Vector3d::Zero();  ///< position [m]
  Eigen::Vector3d v = Eigen::Vector3d::Zero();  ///< velocity [m/s]
  Eigen::Vector3d a = Eigen::Vector3d::Zero();  ///< acceleration [m/s²]
  Eigen::Vector3d j = Eigen::Vector3d::Zero();  ///< jerk [m/s³]
  double yaw = 0.0;                             ///< heading ψ [rad], wrapped to (−π, π]
  double yaw_rate = 0.0;                        ///< [rad/s]
};

class ReferenceShaper {
 public:
  /// Throws ValidationError when the settings are invalid.
  explicit ReferenceShaper(const ReferenceShaperSettings& settings = {});

  /// Replaces the waypoints (setup path: allocates). Rejects an empty list, non-finite values,
  /// times that do not strictly increase and times before `earliest_time` [s] (pass the current
  /// time; −∞ when unknown). On rejection returns false, keeps the old waypoints and sets
  /// lastError() to a message naming the waypoint index and the offending value. The new target
  /// path starts from the shaper's state at the next advance() (no jump in p, v, a).
  bool setWaypoints(std::span<const Waypoint> waypoints, double earliest_time);
  const std::string& lastError() const { return error_; }

  /// (Re)starts the shaper at rest at position p [m] with heading yaw [rad] at time t [s]; with
  /// no waypoints it holds p. Waypoints already set are kept and anchored here.
  void start(double t, const Eigen::Vector3d& p, double yaw) noexcept;
  bool started() const { return started_; }

  /// Integrates the shaper up to time t [s] (no-op if t is not after the current time or not
  /// finite) and returns the reference there.
  const ReferenceState& advance(double t) noexcept;
  const ReferenceState& state() const { return state_; }

  /// The piecewise-linear target r(t) [m] and its velocity ṙ [m/s] that the shaper follows.
  void target(double t, Eigen::Vector3d& r, Eigen::Vector3d& r_dot) const noexcept;

  /// Number of waypoints in use.
  std::size_t waypointCount() const { return waypoints_.size(); }
  const ReferenceShaperSettings& settings() const { return settings_; }

 private:
  void anchor() noexcept;
  void step(double h) noexcept;
  double targetYaw(double t) const noexcept;
  double stoppingSpeed(double distance) const noexcept;
  double stoppingSpeedSlope(double distance) const noexcept;
  // The waypoint where the target's current segment ends, and the target speed after it.
  void segmentEnd(double t, Eigen::Vector3d& end, double& speed_after) const noexcept;

  ReferenceShaperSettings settings_;
  double k_p_, k_v_, k_a_;  // cascade gains from the bandwidth
  std::vector<Waypoint> waypoints_;
  // Anchor of the target path: where the shaper was when the current waypoints took effect.
  double anchor_t_ = 0.0;
  Eigen::Vector3d anchor_p_ = Eigen::Vector3d::Zero();
  double anchor_yaw_ = 0.0;
  bool anchor_pending_ = false;
  bool started_ = false;
  ReferenceState state_;
  std::string error_;
};

}  // namespace slung::control
