#pragma once
// The interface every position controller implements (the SE(3) baseline, the MPC): it reads
// what the vehicle measures and answers every tick with a command for the flight controller.
#include <Eigen/Core>

#include <limits>
#include <span>
#include <string_view>

namespace slung::control {

/// What the controller sees of the vehicle at time t. Payload quantities are never measured.
struct Measurement {
  double t = 0.0;                                 ///< [s], monotonic
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  ///< UAV position in W [m] (RTK GPS / mocap)
  Eigen::Vector3d attitude = Eigen::Vector3d::Zero();  ///< (roll φ, pitch θ, yaw ψ) [rad], R = Rz(ψ)Ry(θ)Rx(φ)
  bool position_valid = true;  ///< false when this tick carries no new position fix
  bool attitude_valid = true;  ///< false when this tick carries no new attitude estimate
  /// Specific force from the flight controller's accelerometer [m/s²], in the body frame of
  /// `attitude`: f = Rᵀ(a − g_W) with a the UAV's acceleration in W, ≈ (0, 0, 9.81) at hover.
  /// It shows the cable's pull at once (the swing), where the position shows it only twice
  /// integrated. Optional: a controller works without it.
  Eigen::Vector3d specific_force = Eigen::Vector3d::Zero();
  bool specific_force_valid = false;  ///< true when this tick carries a new accelerometer sample
};

/// A point the UAV should reach at time t (thesis 5.3.8, preview).
struct Waypoint {
  double t = 0.0;                                      ///< [s], arrival time
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  ///< [m] in W
  double yaw = 0.0;                                    ///< [rad] desired heading
};

/// The set-point for the flight controller's attitude loop.
struct Command {
  double roll = 0.0;    ///< φ_d [rad]
  double pitch = 0.0;   ///< θ_d [rad]
  double yaw = 0.0;     ///< ψ_d [rad]
  double thrust = 0.0;  ///< collective thrust F [N], along body z
};

/// How the tick went. Every status still comes with a safe, finite command.
enum class Status {
  Ok,                 ///< nominal
  SolverFallback,     ///< solver failed/overran: shifted previous solution used
  HoverFallback,      ///< no usable solution: hover-safe command
  BadMeasurement,     ///< measurement rejected (NaN, time went backwards); previous estimate used
  NotInitialised,     ///< no reference or no measurement yet: hover-safe command
};

/// Readable name of a status, e.g. "solver_fallback".
std::string_view toString(Status s);

/// What a tick returns: the command, its status, and what the controller believes (for logs).
struct Output {
  Command command;
  Status status = Status::NotInitialised;
  Eigen::Vector3d reference_position = Eigen::Vector3d::Constant(0.0);  ///< [m] tracked now
  /// Estimated payload angles (φ_l, θ_l) [rad]; NaN when the controller does not estimate them.
  Eigen::Vector2d payload_angles_estimate = Eigen::Vector2d::Constant(
      std::numeric_limits<double>::quiet_NaN());
  double solve_time_us = 0.0;  ///< time spent in the optimiser this tick [µs], 0 if none
  /// Wall time of the trajectory generator's plan() whose plan was adopted this tick [ms]
  /// (set-up + QP solve + output; TrajectoryGenerator's PlanInfo::plan_time); 0 on every other
  /// tick and for controllers without a generator.
  double plan_solve_time_ms = 0.0;
};

class Controller {
 public:
  virtual ~Controller() = default;
  /// Replaces the reference (setup path: may allocate). Waypoints must be finite and strictly
  /// increasing in time; returns false and leaves the old reference in place otherwise.
  virtual bool setWaypoints(std::span<const Waypoint> waypoints) = 0;
  /// One control tick. Never throws, never returns a non-finite command, allocates nothing.
  virtual Output update(const Measurement& m) noexcept = 0;
  /// Short name for tables and logs, e.g. "se3" or "mpc".
  virtual std::string_view name() const = 0;
};

}  // namespace slung::control
