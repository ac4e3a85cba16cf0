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
//   slung::control::Se3Settings settings;            // documented defaults, agile flight
//   settings.reference.v_max = 4.0;                  // e.g. change a limit
//   slung::control::Se3Controller ctrl(vehicle, settings);  // throws ValidationError on bad
//                                                            // settings (field, value, range)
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
// whose body z is f/|f| and whose yaw is the reference heading (model::attitudeFromThrustVector). The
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

/// Settings of the SE(3) baseline. Defaults: agile flight of the thesis's vehicle (2 kg UAV,
/// 0.5 kg payload, inner attitude loop with T ≈ 0.15 s), tuned on the nonlinear model.
struct Se3Settings {
  /// k_x per world axis (x, y, z): position error → acceleration [1/s²], each ≥ 0; default (4, 4, 8).
  Eigen::Vector3d kx = Eigen::Vector3d(4.0, 4.0, 8.0);
  /// k_v per world axis: velocity error → acceleration [1/s], each ≥ 0; default (3.5, 3.5, 5).
  Eigen::Vector3d kv = Eigen::Vector3d(3.5, 3.5, 5.0);
  /// k_i per world axis [1/s³], each ≥ 0; default 0 (no integrator, Lee's original law).
  Eigen::Vector3d ki = Eigen::Vector3d::Zero();
  /// Clamp of |k_i∘∫e_x| per axis (anti-windup) [m/s²], ≥ 0; default 2.
  double integral_limit = 2.0;
  /// τ_j: jerk feed-forward lead [s], in [0, 1]; default 0.15 (≈ the inner loop's time
  /// constant; 0 = off).
  double jerk_lead = 0.15;
  /// Largest angle between the commanded body z axis and vertical [rad], in (0, 1.4]; default 0.6.
  double tilt_max = 0.6;
  double thrust_min = 1.0;   ///< [N], in [0, hover thrust); default 1
  /// [N], > hover thrust; default: the vehicle's capacity maxThrust(), which the command never
  /// exceeds whatever this is.
  double thrust_max = std::numeric_limits<double>::infinity();
  /// Consecutive unusable ticks (bad time stamp) that repeat the last command before it is
  /// replaced by a level hover command [-], ≥ 0; default 10.
  int bad_measurement_hold_ticks = 10;
  ReferenceShaperSettings reference;       ///< v/a/j limits of the shaped reference
  Se3VelocityEstimatorSettings estimator;  ///< velocity estimate from position fixes
};

/// Every setting outside its range (slung/common/validation.hpp); empty when valid. Checks the
/// vehicle's masses and gravity too ("vehicle.uav_mass") and the thrust limits against the
/// hover thrust M_t·g; the nested settings' fields under "reference." and "estimator.".
FieldErrors validate(const Se3Settings& s, const model::VehicleParams& vehicle);
/// Throws ValidationError when validate(s, vehicle) is not empty; returns s.
const Se3Settings& requireValid(const Se3Settings& s, const model::VehicleParams& vehicle);

class Se3Controller final : public Controller {
 public:
  /// Setup: validates and sizes everything. Throws ValidationError on bad settings.
  explicit Se3Controller(const model::VehicleParams& vehicle, const Se3Settings& settings = {});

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
  const Se3Settings& settings() const { return settings_; }

 private:
  Command control(const Eigen::Vector3d& p, const Eigen::Vector3d& v, double dt) noexcept;
  Command levelHover() const noexcept;

  Se3Settings settings_;
  double mass_;     // M_t [kg]: UAV + payload, the payload as extra mass only
  double gravity_;  // [m/s²]
  double thrust_max_;  // [N]: Se3Settings::thrust_max, at most the vehicle's capacity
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
