#include "slung/control/observed_controller.hpp"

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
  using estimation::EstimatorStatus;
  // Attitude first: it sets the heading the command is converted with.
  attitude_status_ = m.attitude_valid
                         ? estimator_.updateAttitude(m.t, m.attitude(0), m.attitude(1), m.attitude(2))
                         : EstimatorStatus::Ok;
  position_status_ = m.position_valid ? estimator_.updatePosition(m.t, m.position) : EstimatorStatus::Ok;
  if (m.specific_force_valid) {
    estimator_.updateSpecificForce(m.t, m.specific_force, m.attitude(0), m.attitude(1), m.attitude(2));
  }
  Output out = inner_->update(m);
  // The command just computed is what the flight controller holds from m.t on.
  predict_status_ = estimator_.predict(
      m.t, estimator_.commandToInput(out.command.roll, out.command.pitch, out.command.thrust));
  if (estimator_.ready()) out.payload_angles_estimate = estimator_.payloadAngles();
  return out;
}

}  // namespace slung::control
