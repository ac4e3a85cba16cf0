#pragma once
// How well a discrete linear model predicts the nonlinear model: open-loop prediction from x₀
// with a constant input, compared with RK4 of the nonlinear model (substeps of dt/10).
// Used by the tests and `slung info` to pick the default discretisation (docs/model.md).
#include "slung/model/discretization.hpp"
#include "slung/model/dynamics.hpp"

namespace slung::model {

/// Errors of the linear prediction against the nonlinear one.
struct PredictionError {
  double position = 0.0;  ///< ‖Δ(x, y, z)‖ [m]
  double angles = 0.0;    ///< ‖Δ(φ_l, θ_l)‖ [rad]
  double state = 0.0;     ///< ‖Δx‖ over all 12 states (mixed units, for a single figure)
};

struct PredictionComparison {
  PredictionError one_step;   ///< after 1 step
  PredictionError n_steps;    ///< largest error over steps 1..`steps` (each figure on its own)
  ModelStatus status = ModelStatus::Ok;  ///< worst status of the nonlinear reference
};

/// Predicts `steps` steps of model.dt from x0 with input u held constant. Allocation-free.
PredictionComparison comparePrediction(const Dynamics& nonlinear, const DiscreteModel& model,
                                       const State& x0, const Input& u, int steps) noexcept;

}  // namespace slung::model
