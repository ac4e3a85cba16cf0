#include "slung/model/helpers.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace slung::model {
namespace {

TEST(Helpers, PendulumPeriodAndStepRule) {
  VehicleParams p;  // 1 m cable
  EXPECT_NEAR(pendulumPeriod(p), 2.006, 5e-4);
  EXPECT_NEAR(mpcStep(p, 100), 2.5 * 2.0060 / 100.0, 1e-4);  // 50.2 ms, inside the clamp
  EXPECT_DOUBLE_EQ(mpcStep(p, 10), 0.150);                    // clamped high
  EXPECT_DOUBLE_EQ(mpcStep(p, 1000), 0.020);                  // clamped low
  EXPECT_NEAR(swingFrequency(p), 3.50, 0.005);                // docs/conventions.md: ω ≈ 3.50 rad/s
}

TEST(Helpers, PayloadPositionFollowsDesignConvention) {
  VehicleParams p;
  p.cable_length = 2.0;
  State x = State::Zero();
  x.head<3>() << 1.0, 2.0, 3.0;
  x(ix::PHI_L) = 0.3;
  x(ix::THETA_L) = -0.4;
  const Eigen::Vector3d expected(1.0 + 2.0 * std::sin(0.4), 2.0 + 2.0 * std::sin(0.3) * std::cos(0.4),
                                 3.0 - 2.0 * std::cos(0.3) * std::cos(0.4));
  EXPECT_LT((payloadPosition(p, x) - expected).norm(), 1e-12);
  // θ_l > 0 puts the load behind in x.
  x(ix::THETA_L) = 0.2;
  EXPECT_LT(payloadPosition(p, x).x(), 1.0);
}

TEST(Helpers, PayloadVelocityIsTheDerivativeOfPosition) {
  VehicleParams p;
  State x = State::Zero();
  x << 0.1, -0.2, 1.0, 0.3, -0.5, 0.7, -0.4, 0.2, 1.1, -0.9, 0.0, 0.0;
  const double h = 1e-6;
  State xp = x, xm = x;
  xp.head<5>() += h * x.segment<5>(ix::VX);
  xm.head<5>() -= h * x.segment<5>(ix::VX);
  const Eigen::Vector3d fd = (payloadPosition(p, xp) - payloadPosition(p, xm)) / (2 * h);
  EXPECT_LT((payloadVelocity(p, x) - fd).norm(), 1e-8);  // central difference: O(h²) + O(ε/h)
}

TEST(Helpers, SwingThrustDirectionHover) {
  EXPECT_DOUBLE_EQ(swing(0.3, 0.4), 0.5);
  // At ψ = 0 positive θ pushes +x, positive φ pushes −y (docs/conventions.md).
  EXPECT_GT(thrustDirection(0.0, 0.1, 0.0).x(), 0.0);
  EXPECT_LT(thrustDirection(0.1, 0.0, 0.0).y(), 0.0);
  // At ψ = 90° positive θ pushes +y.
  EXPECT_NEAR(thrustDirection(0.0, 0.1, M_PI / 2).y(), std::sin(0.1), 1e-12);
  VehicleParams p;
  EXPECT_DOUBLE_EQ(hoverInput(p)(iu::F), 2.5 * 9.81);
  EXPECT_DOUBLE_EQ(hoverInputYaw(p, 0.3)(iu::PSI_D), 0.3);
}

}  // namespace
}  // namespace slung::model
