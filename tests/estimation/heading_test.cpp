// World-aligned tilt: same thrust direction as the body attitude, identity at ψ = 0, invertible.
#include "slung/estimation/heading.hpp"
#include "slung/estimation/swing_estimator.hpp"
#include "slung/model/helpers.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace {

using namespace slung;

TEST(Heading, IdentityAtZeroYaw) {
  const Eigen::Vector2d t = estimation::worldTiltFromBody(0.2, -0.3, 0.0);
  EXPECT_NEAR(t(0), -0.3, 1e-15);
  EXPECT_NEAR(t(1), 0.2, 1e-15);
}

TEST(Heading, SameThrustDirection) {
  for (double yaw : {-2.5, -0.7, 0.4, 1.57, 3.0}) {
    const double roll = 0.15, pitch = -0.25;
    const Eigen::Vector2d t = estimation::worldTiltFromBody(roll, pitch, yaw);
    const Eigen::Vector3d n = model::thrustDirection(roll, pitch, yaw);
    const Eigen::Vector3d nw = model::thrustDirection(t(1), t(0), 0.0);
    EXPECT_LT((n - nw).norm(), 1e-14) << "yaw " << yaw;
  }
}

TEST(Heading, QuarterTurnSwapsAxes) {
  // Facing +y (ψ = 90°), pitching forward pushes +y: world roll φ_W < 0 (φ > 0 pushes −y).
  const Eigen::Vector2d t = estimation::worldTiltFromBody(0.0, 0.1, M_PI / 2);
  EXPECT_NEAR(t(0), 0.0, 1e-12);
  EXPECT_NEAR(t(1), -0.1, 1e-12);
}

TEST(Heading, RoundTrip) {
  for (double yaw : {-3.0, -1.0, 0.0, 0.5, 2.0}) {
    const Eigen::Vector2d w = estimation::worldTiltFromBody(-0.12, 0.33, yaw);
    const Eigen::Vector2d b = estimation::bodyFromWorldTilt(w(0), w(1), yaw);
    EXPECT_NEAR(b(0), 0.33, 1e-12);
    EXPECT_NEAR(b(1), -0.12, 1e-12);
  }
}

TEST(Heading, CommandBecomesWorldTiltAndThrust) {
  // Facing +y, a forward pitch command is a negative world roll; the thrust passes unchanged.
  const model::Input u = estimation::inputFromCommand(0.0, 0.1, M_PI / 2, 20.0);
  EXPECT_NEAR(u(model::iu::THETA_D), 0.0, 1e-12);
  EXPECT_NEAR(u(model::iu::PHI_D), -0.1, 1e-12);
  EXPECT_EQ(u(model::iu::F), 20.0);
  // At any heading: the input's tilt is the command's thrust direction at ψ = 0.
  for (double yaw : {-2.5, 0.0, 0.8, 3.0}) {
    const model::Input v = estimation::inputFromCommand(0.07, -0.11, yaw, 17.5);
    const Eigen::Vector3d n = model::thrustDirection(0.07, -0.11, yaw);
    EXPECT_LT((n - model::thrustDirection(v(model::iu::PHI_D), v(model::iu::THETA_D), 0.0)).norm(), 1e-14)
        << "yaw " << yaw;
    EXPECT_EQ(v(model::iu::F), 17.5);
  }
}

TEST(Heading, CommandIsConvertedAtTheMeasuredHeading) {
  estimation::SwingEstimator kf{model::VehicleParams{}};
  kf.updateAttitude(0.0, 0.0, 0.0, M_PI / 2);
  const model::Input u = kf.commandToInput(0.0, 0.1, 20.0);
  EXPECT_NEAR(u(model::iu::THETA_D), 0.0, 1e-12);
  EXPECT_NEAR(u(model::iu::PHI_D), -0.1, 1e-12);
  EXPECT_EQ(u(model::iu::F), 20.0);
}

}  // namespace
