#pragma once
// Optional interface of a controller that can run on the simulator's true state instead of its
// own estimate (the thesis's experiments 6.4 ran the MPC on ground truth). A simulator checks for
// it with dynamic_cast and, when wantsGroundTruth(), calls setGroundTruth() right before every
// Controller::update(). A deployment never calls it; a controller that is not told the truth
// keeps using its estimator.
//
//   if (auto* g = dynamic_cast<slung::control::GroundTruthInput*>(&controller);
//       g != nullptr && g->wantsGroundTruth())
//     g->setGroundTruth(t, x_true);
#include "slung/model/state.hpp"

namespace slung::control {

class GroundTruthInput {
 public:
  virtual ~GroundTruthInput() = default;
  /// True when the controller is configured to fly on the true state.
  virtual bool wantsGroundTruth() const noexcept = 0;
  /// The true state at time t [s]: 13-state yaw variant (state.hpp order + ψ), UAV tilt as body
  /// Euler angles (θ, φ) at heading ψ. Only the next update() uses it. noexcept, no allocation.
  virtual void setGroundTruth(double t, const model::StateYaw& x) noexcept = 0;
};

}  // namespace slung::control
