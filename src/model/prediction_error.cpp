#include "slung/model/prediction_error.hpp"

#include <algorithm>

namespace slung::model {
namespace {
PredictionError errorOf(const State& linear, const State& nonlinear) {
  const State e = linear - nonlinear;
  return {e.segment<3>(ix::X).norm(), e.segment<2>(ix::PHI_L).norm(), e.norm()};
}
}  // namespace

PredictionComparison comparePrediction(const Dynamics& nonlinear, const DiscreteModel& model,
                                       const State& x0, const Input& u, int steps) noexcept {
  constexpr int kSubsteps = 10;  // RK4 at dt/10: its error is far below either linear model's
  PredictionComparison out;
  State xl = x0, xn = x0;
  for (int k = 1; k <= steps; ++k) {
    xl = model.A * xl + model.B * u + model.c;
    for (int i = 0; i < kSubsteps; ++i) {
      out.status = worst(out.status, nonlinear.step(xn, u, model.dt / kSubsteps));
    }
    const PredictionError e = errorOf(xl, xn);
    if (k == 1) out.one_step = e;
    // The largest error over the horizon: a snapshot at step N can hide a grown swing behind
    // its phase.
    out.n_steps.position = std::max(out.n_steps.position, e.position);
    out.n_steps.angles = std::max(out.n_steps.angles, e.angles);
    out.n_steps.state = std::max(out.n_steps.state, e.state);
  }
  return out;
}

}  // namespace slung::model
