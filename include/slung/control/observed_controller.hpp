#pragma once
// A Controller that runs the swing estimator beside another Controller: every tick it fuses the
// tick's fresh measurements, lets the wrapped controller answer, feeds that command to the filter
// as the input held from now on, and fills Output::payload_angles_estimate. The wrapped
// controller's command and status pass through unchanged (the estimate is only observed), so a
// baseline flight (SE(3)) gets the filter's estimate in its log for comparison with the truth.
//
// Setup (constructor) may allocate and throw; update() is noexcept and allocation-free when the
// wrapped controller's is.
#include "slung/control/controller.hpp"
#include "slung/estimation/swing_estimator.hpp"

#include <memory>

namespace slung::control {

class ObservedController final : public Controller {
 public:
  /// Takes ownership of `inner` (not null). Throws std::invalid_argument for a null controller,
  /// ValidationError for bad parameters or settings.
  ObservedController(std::unique_ptr<Controller> inner, const model::VehicleParams& vehicle,
                     const estimation::EstimatorSettings& settings = {});

  bool setWaypoints(std::span<const Waypoint> waypoints) override;
  Output update(const Measurement& m) noexcept override;
  /// The wrapped controller's name (the estimate does not change what flies).
  std::string_view name() const override { return inner_->name(); }

  const estimation::SwingEstimator& estimator() const noexcept { return estimator_; }
  const Controller& inner() const noexcept { return *inner_; }
  /// Statuses of the last tick's position update, attitude update and predict (Ok when absent).
  estimation::EstimatorStatus lastPositionStatus() const noexcept { return position_status_; }
  estimation::EstimatorStatus lastAttitudeStatus() const noexcept { return attitude_status_; }
  estimation::EstimatorStatus lastPredictStatus() const noexcept { return predict_status_; }

 private:
  std::unique_ptr<Controller> inner_;
  estimation::SwingEstimator estimator_;
  estimation::EstimatorStatus position_status_ = estimation::EstimatorStatus::Ok;
  estimation::EstimatorStatus attitude_status_ = estimation::EstimatorStatus::Ok;
  estimation::EstimatorStatus predict_status_ = estimation::EstimatorStatus::Ok;
};

}  // namespace slung::control
