#pragma once
// The general-purpose baseline of the thesis's comparison (6.5.2): a geometric SE(3) position
// controller (T. Lee, M. Leok, N. H. McClamroch, "Geometric tracking control of a quadrotor UAV
// on SE(3)", CDC 2010) fed by a smooth, payload-unaware reference (ReferenceShaper), treating the
// payload only as extra mass. It does not know the cable exists: under aggressive references the
// payload swings — that is what the comparison shows.
//
// Usage (the simulator and the CLI construct it like this):
//
//   #include "slung/control/se3_controller.hpp"
//   slung::model::VehicleParams vehicle;             // 2 kg UAV + 0.5 kg payload by default
//   slung::control::Se3Params params;                // documented defaults, agile flight
//   params.reference.v_max = 4.0;                    // e.g. change a limit
//   slung::control::Se3Controller ctrl(vehicle, params);  // throws std::invalid_argument on bad
//                                                          // params (message: field, value, range)
//   std::vector<slung::control::Waypoint> wps = {{/*t*/ 1.0, {5, 0, 2}, /*yaw*/ 0.0}};
//   if (!ctrl.setWaypoints(wps)) std::cerr << ctrl.lastError() << '\n';
//   // every tick (any rate; 100 Hz typical):
//   slung::control::Output out = ctrl.update(measurement);  // noexcept, no allocation
//   // out.command = (roll, pitch, yaw [rad], thrust [N]) for the attitude loop
//
// Control law (Lee et al. 2010, position part, in W with z up; e_x = p − p_d, e_v = v − v_d):
//   f = M_t·( −k_x∘e_x − k_v∘e_v − k_i∘∫e_x + g·e3 + a_d + τ_j·j_d )   desired thrust vector [N]
// (∘: per-axis gains). τ_j·j_d leads the attitude loop's first-order lag with the reference
// jerk. f is limited to the tilt cone (horizontal part scaled so that the angle to vertical is
// at most tilt_max, vertical part kept ≥ thrust_min) and then converted to the attitude set-point
// whose body z is f/|f| and whose yaw is the reference heading (attitudeFromThrustVector). The
// collective thrust is Lee's projection F = f·R·e3 onto the measured body z axis (less thrust
// while the attitude is still turning), clamped to [thrust_min, thrust_max].
//
// Velocity: the measurement has none; Se3VelocityEstimator (a linear Kalman filter on [p, v]
// per axis, driven by the acceleration the last command should produce) provides it.
//
// Measurement handling (the tick never throws and never returns a non-finite command):
// - no waypoints yet: hold the first measured position (hover-safe), Status::NotInitialised;
// - non-finite t, or t earlier than the previous tick: the previous command is repeated (for up
//   to bad_measurement_hold_ticks consecutive ticks, then a level hover command), BadMeasurement;
// - non-finite position or attitude (flagged valid): that part is ignored this tick, the
//   estimate is propagated without it, the control law runs, status BadMeasurement;
// - position_valid / attitude_valid false: prediction only (normal for a slower GPS), status Ok.
#include <Eigen/Core>

#include <limits>
#include <span>
#include <string>
#include <string_view>

#include "slung/control/controller.hpp"
#include "slung/control/reference_shaper.hpp"
#include "slung/control/se3_velocity_estimator.hpp"
#include "slung/model/vehicle_params.hpp"

namespace slung::control {

/// Parameters of the SE(3) baseline. Defaults: agile flight of the thesis's vehicle (2 kg UAV,
/// 0.5 kg payload, inner attitude loop with T ≈ 0.15 s), tuned on the nonlinear model.
struct Se3Params {
  /// k_x [1/s²] per world axis (x, y, z), ≥ 0: position error → acceleration.
  Eigen::Vector3d kx = Eigen::Vector3d(4.0, 4.0, 8.0);
  /// k_v [1/s] per world axis, ≥ 0: velocity error → acceleration.
  Eigen::Vector3d kv = Eigen::Vector3d(3.5, 3.5, 5.0);
  /// k_i [1/s³] per world axis, ≥ 0 (0: no integrator, Lee's original law).
  Eigen::Vector3d ki = Eigen::Vector3d::Zero();
  /// |k_i∘∫e_x| per axis is clamped to this [m/s²], ≥ 0 (anti-windup).
  double integral_limit = 2.0;
  /// τ_j [s] ≥ 0, ≤ 1: jerk feed-forward lead (≈ the inner loop's time constant; 0 = off).
  double jerk_lead = 0.15;
  /// Largest angle between the commanded body z axis and vertical [rad], in (0, 1.4].
  double tilt_max = 0.6;
  double thrust_min = 1.0;   ///< [N], ≥ 0, below hover thrust
  /// [N], > hover thrust; the command never exceeds the vehicle's capacity maxThrust() either
  /// (default: that capacity alone).
  double thrust_max = std::numeric_limits<double>::infinity();
  /// Consecutive unusable ticks (bad time stamp) that repeat the last command before it is
  /// replaced by a level hover command, ≥ 0.
  int bad_measurement_hold_ticks = 10;
  ReferenceShaperParams reference;          ///< v/a/j limits of the shaped reference
  Se3VelocityEstimatorParams estimator;     ///< velocity estimate from position fixes
};

/// "" when valid, else a message naming the field, its value and the allowed range. Checks the
/// vehicle too (masses, gravity, thrust limits against the hover thrust M_t·g).
std::string validationError(const Se3Params& p, const model::VehicleParams& vehicle);

class Se3Controller final : public Controller {
 public:
  /// Setup: validates and sizes everything. Throws std::invalid_argument(validationError(...)).
  explicit Se3Controller(const model::VehicleParams& vehicle, const Se3Params& params = {});

  /// Replaces the reference (setup path: allocates). Rejects an empty list, non-finite values,
  /// non-increasing times and times before the last measurement; then returns false, keeps the
  /// old reference and lastError() names the waypoint index and value. The new reference starts
  /// from the current shaped state (or the first measured position), without a jump.
  bool setWaypoints(std::span<const Waypoint> waypoints) override;
  /// One control tick. Never throws, never returns a non-finite command, allocates nothing.
  Output update(const Measurement& m) noexcept override;
  std::string_view name() const override { return "se3"; }

  /// Why the last setWaypoints() failed ("" after a success).
  const std::string& lastError() const { return shaper_.lastError(); }
  /// The shaped reference tracked at the last tick.
  const ReferenceState& reference() const { return shaper_.state(); }
  /// Estimated UAV velocity in W [m/s] at the last tick.
  const Eigen::Vector3d& estimatedVelocity() const { return estimator_.velocity(); }
  /// Estimated UAV position in W [m] at the last tick.
  const Eigen::Vector3d& estimatedPosition() const { return estimator_.position(); }
  const Se3Params& params() const { return params_; }

 private:
  Command control(const Eigen::Vector3d& p, const Eigen::Vector3d& v, double dt) noexcept;
  Command levelHover() const noexcept;

  Se3Params params_;
  double mass_;     // M_t [kg]: UAV + payload, the payload as extra mass only
  double gravity_;  // [m/s²]
  double thrust_max_;  // [N]: Se3Params::thrust_max, at most the vehicle's capacity
  ReferenceShaper shaper_;
  Se3VelocityEstimator estimator_;
  Eigen::Vector3d integral_ = Eigen::Vector3d::Zero();  // k_i∘∫e_x [m/s²]
  Eigen::Vector3d attitude_ = Eigen::Vector3d::Zero();  // last good measured attitude [rad]
  Command last_command_;
  bool have_command_ = false;
  bool have_time_ = false;
  double t_last_ = 0.0;
  int bad_ticks_ = 0;
};

}  // namespace slung::control
