// The per-tick model functions allocate nothing (counting global operator new).
#include "alloc_counter.hpp"
#include "slung/model/discretization.hpp"
#include "slung/model/helpers.hpp"
#include "slung/model/linearization.hpp"

#include <gtest/gtest.h>

namespace slung::model {
namespace {

TEST(Allocation, ModelEvaluationLinearizationAndRediscretization) {
  const VehicleParams p;
  const Dynamics model(p);
  ModelDiscretizer disc(hoverLinearization(p));
  ModelDiscretizerYaw disc_yaw(hoverLinearizationYaw(p));
  State x = State::Zero();
  x(ix::THETA_L) = 0.3;
  State xdot;
  StateYaw xy = StateYaw::Zero();
  StateYaw xydot;
  LinearModel lin;
  LinearModelYaw lin_yaw;
  DiscreteModel d;
  DiscreteModelYaw dy;
  double sum = 0.0;
  test::AllocationScope scope;
  for (int k = 0; k < 250; ++k) {
    const double T = 0.02 + 0.13 * k / 249.0;  // every step of the thesis's range
    disc.setMethod(k % 2 ? Discretization::Euler : Discretization::ZeroOrderHold);
    ASSERT_TRUE(disc.discretize(T, d));
    ASSERT_TRUE(disc_yaw.discretize(T, dy));
    model.derivative(x, hoverInput(p), xdot);
    model.derivative(xy, hoverInputYaw(p), xydot);
    model.step(x, hoverInput(p), 0.01);
    linearize(model, x, hoverInput(p), lin);
    linearize(model, xy, hoverInputYaw(p), lin_yaw);
    disc.setModel(lin);
    sum += d.A(0, 0) + dy.A(0, 0) + payloadPosition(p, x).z() + mechanicalEnergy(p, x);
  }
  EXPECT_EQ(scope.count(), 0u);
  EXPECT_TRUE(std::isfinite(sum));
}

}  // namespace
}  // namespace slung::model
