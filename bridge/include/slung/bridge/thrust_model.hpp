#pragma once
// Newtons → the normalised collective thrust an autopilot reads (SET_ATTITUDE_TARGET.thrust),
// and an online estimate of the hover throttle.
//
// Model: the autopilot turns a normalised thrust u ∈ [0, 1] into a force F(u) ∝ g(u) with
// g(u) = (1 − k)·u + k·u², k the curvature left after the autopilot's own thrust linearisation
// (PX4 THR_MDL_FAC, ArduPilot MOT_THST_EXPO: k = 0 when they match the propulsion). Scaled so
// that the hover throttle h holds the whole suspended mass: F(u) = M_t·g₀·g(u)/g(h). h is
// PX4's MPC_THR_HOVER / ArduPilot's MOT_THST_HOVER as a seed; HoverThrottleEstimator refines it
// from the measured vertical acceleration. Everything here is allocation-free and noexcept.
#include "slung/common/validation.hpp"

#include <string>

namespace slung::bridge {

struct ThrustModelSettings {
  double hover_throttle = 0.5;  ///< h: normalised thrust at hover of M_t [-], in (0, 1); default 0.5
  double curve = 0.0;           ///< k [-], in [0, 1]; default 0
  double min = 0.05;            ///< lowest normalised thrust sent [-], in [0, 1]; default 0.05
  double max = 0.95;            ///< highest normalised thrust sent [-], in (min, 1]; default 0.95
  bool estimate_hover = true;   ///< refine h online from the vertical acceleration; default true
  double hover_min = 0.15;      ///< lower clamp of the estimate [-], in (0, 1); default 0.15
  double hover_max = 0.85;      ///< upper clamp of the estimate [-], in (hover_min, 1); default 0.85
  double hover_time_constant = 2.0;  ///< time constant of the estimate's low-pass [s], > 0; default 2
};

/// Every setting outside its range (slung/common/validation.hpp); empty when valid.
FieldErrors validate(const ThrustModelSettings& s);
/// Throws ValidationError when validate(s) is not empty; returns s.
const ThrustModelSettings& requireValid(const ThrustModelSettings& s);

class ThrustModel {
 public:
  /// `hover_force` = M_t·g₀ [N]. Throws ValidationError on bad settings, std::invalid_argument
  /// on a hover force that is not > 0.
  ThrustModel(const ThrustModelSettings& settings, double hover_force);

  /// Normalised thrust for `force` [N], clamped to [min, max]; a non-finite force gives the
  /// hover throttle.
  double normalised(double force) const noexcept;
  /// Force [N] the autopilot makes of `u` (the model's inverse, unclamped).
  double force(double u) const noexcept;

  double hoverThrottle() const noexcept { return hover_; }
  /// Replaces h (clamped to [hover_min, hover_max]).
  void setHoverThrottle(double h) noexcept;
  const ThrustModelSettings& settings() const noexcept { return settings_; }

 private:
  double curve(double u) const noexcept { return (1.0 - settings_.curve) * u + settings_.curve * u * u; }
  ThrustModelSettings settings_;
  double hover_force_;
  double hover_;
};

/// The throttle to send ArduCopter for `u` when its angle boost (ATC_ANGLE_BOOST) is on: it
/// divides the throttle by cos(roll)·cos(pitch) itself, and slung's thrust already holds the
/// tilt, so u·cos(roll)·cos(pitch), clamped to [u_min, u_max]. Angles in rad (the commanded
/// attitude, ENU/FLU Euler).
double angleBoostCompensated(double u, double roll, double pitch, double u_min, double u_max) noexcept;

/// Hover throttle from the vertical acceleration, after the autopilot's own estimators: at a
/// steady climb rate a_z = 0 the thrust's vertical part holds the weight, so
/// g(h) = g(u)·cos φ·cos θ / (1 + a_z/g₀), low-passed over hover_time_constant. With a slung
/// payload the UAV's acceleration stands for the whole system's only on average, which the
/// low-pass and the gates (|a_z| < 3 m/s², tilt < 0.5 rad) take care of.
class HoverThrottleEstimator {
 public:
  explicit HoverThrottleEstimator(ThrustModel& model) noexcept : model_(model) {}

  /// One sample: the normalised thrust u applied over it, the attitude's tilt cosine
  /// cos φ·cos θ, the vertical acceleration a_z [m/s²] (world up), g₀ [m/s²], dt [s]. Returns
  /// true when the sample was used.
  bool update(double u, double cos_tilt, double a_z, double gravity, double dt) noexcept;
  int samplesUsed() const noexcept { return used_; }

 private:
  ThrustModel& model_;
  int used_ = 0;
};

}  // namespace slung::bridge
