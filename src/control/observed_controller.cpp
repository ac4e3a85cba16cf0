#include "slung/control/observed_controller.hpp"

#include "slung/control/measurement_fusion.hpp"

#include <stdexcept>

namespace slung::control {

ObservedController::ObservedController(std::unique_ptr<Controller> inner,
                                       const model::VehicleParams& vehicle,
                                       const estimation::EstimatorSettings& settings)
    : inner_(std::move(inner)), estimator_(vehicle, settings) {
  if (!inner_) throw std::invalid_argument("ObservedController: the wrapped controller is null");
}

bool ObservedController::setWaypoints(std::span<const Waypoint> waypoints) {
  return inner_->setWaypoints(waypoints);
}

Output ObservedController::update(const Measurement& m) noexcept {
  const FusionStatus fused = fuseMeasurement(estimator_, m);
  attitude_status_ = fused.attitude;
  position_status_ = fused.position;
  Output out = inner_->update(m);
  // The command just computed is what the flight controller holds from m.t on.
  predict_status_ = estimator_.predict(
      m.t, estimator_.commandToInput(out.command.roll, out.command.pitch, out.command.thrust));
  if (estimator_.ready()) out.payload_angles_estimate = estimator_.payloadAngles();
  return out;
}

}  // namespace slung::control
