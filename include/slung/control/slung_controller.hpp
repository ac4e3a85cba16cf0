#pragma once
// The full slung-load controller (thesis Fig. 5.1): swing estimator (Kalman filter with force
// disturbance) → trajectory generator (run beside the loop by a Planner) → tracking MPC, behind
// the Controller interface, at 100 Hz.
//
// Every tick (update):
//  1. fuse the tick's attitude, position and accelerometer samples into the filter
//     (fuseMeasurement, measurement_fusion.hpp; rejected samples → BadMeasurement, the filter's
//     prediction is used);
//  2. x̂ = filter state (or, in ground-truth mode, the simulator's true state; see
//     mpc_ground_truth.hpp), d̂ = filter's disturbanceTerm() (the force estimate as ẋ term);
//  3. the planner is given (t, x_start) and returns the plan to track — x_start is x̂, or the
//     tracked plan's own state at t while the vehicle follows it (replan_from_plan_radius, so
//     receding re-plans stay consistent instead of restarting from the filter's noise; from x̂,
//     less the tilt that holds d̂, planStartFromEstimate); before the first plan the MPC
//     holds the position where the filter became ready (heading: the measured one);
//  4. the MPC solves (fallbacks inside it) and the command goes to the flight controller and,
//     converted to world-aligned tilt, back into the filter as the input held from now on.
// Output::status is the MPC's when it fell back, else BadMeasurement when a sample was
// rejected, else Ok; NotInitialised (level hover thrust) until the filter has a position and an
// attitude.
//
// Setup (constructor, setWaypoints) allocates; update() allocates nothing in synchronous planner
// mode and in threaded mode (the worker allocates nothing either), and never throws.
#include "slung/control/controller.hpp"
#include "slung/control/mpc_controller.hpp"
#include "slung/control/mpc_ground_truth.hpp"
#include "slung/control/mpc_settings.hpp"
#include "slung/control/reference_trajectory.hpp"
#include "slung/control/trajectory_generator.hpp"
#include "slung/control/trajectory_planner.hpp"
#include "slung/estimation/estimator_settings.hpp"
#include "slung/estimation/swing_estimator.hpp"

#include <span>
#include <string>
#include <string_view>

namespace slung::control {

struct SlungControllerSettings {
  MpcSettings mpc;                          ///< the tracking MPC
  TrajectoryGeneratorSettings generator;    ///< the sway-free trajectory generator
  /// Where the generator runs; default Threaded (a deployment); the simulator uses Synchronous
  /// (same seed → same log).
  PlannerSettings planner;
  estimation::EstimatorSettings estimator;  ///< the swing estimator
  /// Fly on the true state handed over through GroundTruthInput (thesis 6.4) instead of x̂;
  /// default false.
  bool use_ground_truth = false;
  /// Receding re-plans start from the tracked plan's own state at t while the vehicle is within
  /// this distance of it [m] and its swing within replan_from_plan_swing [rad] of the plan's,
  /// else from x̂ (the first plan always from x̂); defaults 0.3 m and 0.2 rad; any value not
  /// > 0: always from x̂. Planning from the plan keeps consecutive plans consistent: from x̂
  /// every plan re-started from the filter's noise (swing estimate ±0.02 rad) and the plan
  /// wandered by ~9 cm around a reached target (2.5 m cable); the MPC corrects the deviation
  /// from the plan. The swing gate sits above the estimate's error in gusts (up to about
  /// 0.1 rad): with 0.1 a gust's error restarted the plan from a swing that was not there, whose
  /// damping moved a reached target's reference by 0.4 m and swung the payload 0.2–0.4 rad.
  double replan_from_plan_radius = 0.3;
  double replan_from_plan_swing = 0.2;  ///< [rad], see replan_from_plan_radius; default 0.2
  /// Trust in the filter while it converges (from its covariance): the swing estimate (angles
  /// and rates) is used in full once its standard deviation is below swing_std_trusted [rad],
  /// not at all above swing_std_untrusted [rad] (the payload assumed hanging at rest), linearly
  /// in between; likewise the velocity estimate with velocity_std_* [m/s] (assumed at rest).
  /// The defaults sit between the filter's initial deviations (0.3 rad, 1 m/s) and where it
  /// settles with RTK fixes (about 0.01 rad and 0.03 m/s within 2 s). Untrusted ≤ trusted: a
  /// hard switch.
  double swing_std_trusted = 0.03;
  double swing_std_untrusted = 0.1;
  double velocity_std_trusted = 0.06;
  double velocity_std_untrusted = 0.3;
};

/// Every setting outside its range (slung/common/validation.hpp), the parts' fields under
/// "mpc.", "generator.", "planner." and "estimator."; empty when valid.
FieldErrors validate(const SlungControllerSettings& s);
/// Throws ValidationError when validate(s) is not empty; returns s.
const SlungControllerSettings& requireValid(const SlungControllerSettings& s);

/// Diagnostics of the last tick (for logs, metrics and tests).
struct SlungTickInfo {
  MpcOutput mpc;
  model::State x_used = model::State::Zero();  ///< state the MPC was given (model coordinates)
  model::State disturbance = model::State::Zero();
  bool has_plan = false;  ///< the generator's plan was tracked (else the hold reference)
  bool measurement_rejected = false;
  double trust_swing = 1.0;  ///< weight on the filter's swing estimate this tick [0, 1]
};

class SlungController final : public Controller, public GroundTruthInput {
 public:
  /// Throws ValidationError naming every bad field of the vehicle or the settings.
  SlungController(const model::VehicleParams& vehicle, const SlungControllerSettings& settings = {});

  /// Checked at once (TrajectoryGenerator::checkWaypoints: finite, increasing, not in the past);
  /// false with lastError() when rejected, the old waypoints kept.
  bool setWaypoints(std::span<const Waypoint> waypoints) override;
  const std::string& lastError() const { return planner_.lastError(); }
  Output update(const Measurement& m) noexcept override;
  std::string_view name() const override { return "mpc"; }

  bool wantsGroundTruth() const noexcept override { return settings_.use_ground_truth; }
  void setGroundTruth(double t, const model::StateYaw& x) noexcept override;

  /// Weights and limits while running (thesis 6.6): validated now, applied at the next tick.
  bool setMpcTuning(const MpcTuning& t, std::string* why = nullptr) noexcept {
    return mpc_.setTuning(t, why);
  }

  const SlungTickInfo& lastTick() const noexcept { return info_; }
  const MpcController& mpc() const noexcept { return mpc_; }
  MpcController& mpc() noexcept { return mpc_; }
  const estimation::SwingEstimator& estimator() const noexcept { return estimator_; }
  const Planner& planner() const noexcept { return planner_; }
  const SlungControllerSettings& settings() const noexcept { return settings_; }

 private:
  // The steps of update(), in order.
  /// Fuses m into the filter and brings it to the tick's time; returns that time t [s]: m.t, or
  /// the last tick's when m.t is not finite or earlier.
  double fuse(const Measurement& m) noexcept;
  /// NotInitialised: level, hover thrust [N], the measured heading [rad] (0 without one).
  Output levelHover(const Measurement& m) const noexcept;
  /// The MPC's state at t [s]: the truth in ground-truth mode, else x̂ weighed by trustEstimate;
  /// with the filter's disturbance term d̂ (zero before it is ready).
  MpcInput mpcInput(double t, bool truth) noexcept;
  static double trust(double std, double trusted, double untrusted) noexcept;
  void trustEstimate(MpcInput& in) noexcept;
  /// Where a re-plan starts (replan_from_plan_radius): the current plan's own state at t [s]
  /// while x is within the radius and swing of it, else x.
  model::State replanStart(double t, const model::State& x) const noexcept;
  /// x as the generator's start: its tilt less the tilt that holds the filter's force estimate
  /// (the generator's model has no disturbance; the MPC adds it back).
  model::State planStartFromEstimate(const model::State& x) const noexcept;
  /// The reference the MPC tracks at t [s]: the planner's plan once it has one (its plan time
  /// [ms] into out on the tick it is adopted), else the hold reference.
  const ReferenceTrajectory& trackedReference(double t, const MpcInput& in, Output& out) noexcept;
  /// The position hold before the first plan: set once, at the first finite x (position [m], W)
  /// and yaw [rad], hover input, two knots.
  const ReferenceTrajectory& holdReference(double t, const model::State& x, double yaw) noexcept;
  /// The MPC's answer as the tick's output: command, status (BadMeasurement when the MPC was Ok
  /// but a sample was refused), reference position, solve time and the payload-angle estimate.
  void fillOutput(const MpcOutput& r, Output& out) const noexcept;
  /// The command as the filter's input held from t [s] on: its world-aligned tilt [rad] at the
  /// command's heading, and thrust [N].
  void feedCommandToFilter(double t, const Command& c) noexcept;

  model::VehicleParams vehicle_;
  SlungControllerSettings settings_;
  estimation::SwingEstimator estimator_;
  Planner planner_;
  MpcController mpc_;
  ReferenceTrajectory hold_;  ///< 2-knot position hold until the first plan
  bool hold_set_ = false;
  double t_last_ = 0.0;
  bool truth_fresh_ = false;
  model::State truth_ = model::State::Zero();
  double truth_yaw_ = 0.0;
  SlungTickInfo info_;
  const ReferenceTrajectory* adopted_ = nullptr;  ///< plan tracked last tick (a swap changes it)
};

}  // namespace slung::control
