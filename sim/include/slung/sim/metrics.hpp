#pragma once
// Figures of merit of a run, computed from the log (ground truth vs the requested target).
#include "slung/sim/log.hpp"
#include "slung/sim/reference.hpp"

#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

namespace slung::sim {

/// Thresholds of the settling criterion.
struct SettleCriterion {
  double position_tolerance = 0.1;  ///< UAV and payload within this of the target [m]
  double swing_tolerance = 0.05;    ///< swing below this [rad]
};

struct Metrics {
  double pos_err_mean = 0, pos_err_std = 0, pos_err_max = 0;  ///< |p_uav − target| [m]
  double swing_mean = 0, swing_std = 0, swing_max = 0;        ///< sqrt(φ_l² + θ_l²) [rad]
  /// Time after the last target change until, for good, the UAV is within the tolerance of the
  /// target, the payload's hanging point likewise, and the swing about the resting lean is below
  /// its tolerance [s]; empty if never (or not before the end). Hanging point: payload − l·n_rest,
  /// n_rest the cable's direction at rest (MetricsContext::rest_payload_angles; straight down,
  /// payload + l·e_z, in still air). A steady wind's lean is where the payload comes to rest, not
  /// swing: judged as swing, 0.05 rad of lean (a 0.08 kg payload in 4 m/s) would never settle.
  std::optional<double> settle_time;
  /// Largest distance past the final target along the last move, UAV and payload hanging point
  /// [m] (≥ 0; 0 when there was no move).
  double overshoot_uav = 0, overshoot_payload = 0;
  /// Payload-angle estimation error |(φ̂_l, θ̂_l) − (φ_l, θ_l)| [rad] over the ticks with a finite
  /// estimate (the controller's or the observer wrapper's); empty when nothing was estimated.
  std::optional<double> est_err_mean, est_err_std, est_err_max;
  /// After the first impulse on the payload: time from the impulse until the estimation error
  /// stays below 10 % of the peak true swing (peak after the impulse), in units of the
  /// pendulum period T_l = 2π·sqrt(l/g); 0 if it never exceeds that band, empty when there is no
  /// impulse, no estimate, or the error is still above the band when the log ends.
  std::optional<double> est_converge_time;
  /// MPC stack figures (empty when the controller produces none, e.g. the se3 baseline).
  /// Over the ticks from the first adopted generator plan on (LogRow::plan_solve_time_ms > 0;
  /// before it the MPC holds a position, not a plan), with ref = LogRow::ref_x/y/z, the
  /// generator's reference the controller tracks: tg_err_mean = mean |ref − target| [m] (thesis
  /// Table 6.1 "generated vs target"), pos_err_ref_mean/std = |p_uav − ref| [m] ("MPC vs
  /// generated"). Empty when no plan was adopted.
  std::optional<double> tg_err_mean, pos_err_ref_mean, pos_err_ref_std;
  /// Median and max of LogRow::solve_time_us over the ticks where it is > 0 [µs]; empty if none.
  std::optional<double> mpc_solve_us_median, mpc_solve_us_max;
  /// Largest wall time of one generator plan() (LogRow::plan_solve_time_ms > 0) [ms]; empty if none.
  std::optional<double> tg_solve_ms_max;
  /// Mean |ΔF|/Δt of the commanded collective thrust between consecutive finite ticks [N/s]:
  /// the thrust's chatter, which the rotors, the battery and the payload's bounce feel and the
  /// position figures do not show (a filter's fix noise flown by a stiff vertical loop).
  double thrust_rate_mean = 0;
  int nan_commands = 0;      ///< ticks with a non-finite command
  double min_altitude = 0;   ///< lowest true UAV height [m]
  double sim_time = 0;       ///< [s] simulated
  double wall_time = 0;      ///< [s] spent
  double real_time_factor = 0;  ///< sim_time / wall_time
};

/// What the metrics need to know of the scenario beside the log.
struct MetricsContext {
  Eigen::Vector3d start = Eigen::Vector3d::Zero();  ///< where the vehicle started [m]
  double cable_length = 1.0;                        ///< true cable length l [m]
  double gravity = 9.81;                            ///< [m/s²]
  /// Time of the first impulse on the payload [s] (est_converge_time), if any.
  std::optional<double> payload_impulse_time;
  /// (φ_l, θ_l) of the payload at rest in the mean wind [rad] (sim::restingState; zero in still
  /// air): settle_time measures the swing about it and the hanging point along it.
  Eigen::Vector2d rest_payload_angles = Eigen::Vector2d::Zero();
};

/// Computes the metrics of a log; context.cable_length gives the payload's hanging point;
/// context.start is where the vehicle started (the move's origin when the reference has one
/// waypoint).
Metrics computeMetrics(const std::vector<LogRow>& log, const Reference& reference,
                       const MetricsContext& context, double wall_time,
                       const SettleCriterion& c = {});

/// metrics.json: exactly the keys of Metrics, each empty optional as null.
std::string metricsJson(const Metrics& m);
/// A short human table.
void printMetricsTable(std::ostream& out, const Metrics& m, const std::string& title);

}  // namespace slung::sim
