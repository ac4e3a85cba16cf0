#pragma once
// The one place where a Measurement's fields become swing-estimator updates, for every
// controller that runs the filter (SlungController, ObservedController).
#include "slung/control/controller.hpp"
#include "slung/estimation/swing_estimator.hpp"

namespace slung::control {

/// What the filter answered to each sample of one Measurement; Ok for a sample the tick did not
/// carry.
struct FusionStatus {
  estimation::EstimatorStatus attitude = estimation::EstimatorStatus::Ok;
  estimation::EstimatorStatus position = estimation::EstimatorStatus::Ok;
  estimation::EstimatorStatus specific_force = estimation::EstimatorStatus::Ok;

  /// True when a sample the tick carried was refused (non-finite, stamped before the filter's
  /// time). A repeated time stamp is a duplicate, not a bad sample, and does not count.
  bool anyRejected() const noexcept;
};

/// Fuses the samples `m` carries (its *_valid flags), each stamped m.t, into `estimator`:
/// the attitude (roll, pitch, yaw) [rad] first, since it sets the heading the filter converts
/// tilt and commands with; then the position fix [m, W]; then the accelerometer's specific force
/// [m/s², body], rotated with m.attitude, the attitude reported beside it. No time update
/// beyond m.t and no input: the caller predicts and feeds its command. Allocation-free.
FusionStatus fuseMeasurement(estimation::SwingEstimator& estimator, const Measurement& m) noexcept;

}  // namespace slung::control
