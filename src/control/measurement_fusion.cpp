#include "slung/control/measurement_fusion.hpp"

namespace slung::control {

bool FusionStatus::anyRejected() const noexcept {
  const auto rejected = [](estimation::EstimatorStatus s) {
    return !estimation::accepted(s) && s != estimation::EstimatorStatus::RepeatedTimestamp;
  };
  return rejected(attitude) || rejected(position) || rejected(specific_force);
}

FusionStatus fuseMeasurement(estimation::SwingEstimator& estimator, const Measurement& m) noexcept {
  FusionStatus s;
  if (m.attitude_valid) s.attitude = estimator.updateAttitude(m.t, m.attitude(0), m.attitude(1), m.attitude(2));
  if (m.position_valid) s.position = estimator.updatePosition(m.t, m.position);
  if (m.specific_force_valid) {
    s.specific_force =
        estimator.updateSpecificForce(m.t, m.specific_force, m.attitude(0), m.attitude(1), m.attitude(2));
  }
  return s;
}

}  // namespace slung::control
