// The attitude geometry every module shares: Tait-Bryan angles, thrust direction, the
// thrust-vector → attitude conversion and the cable angles, against independent constructions.
#include "slung/model/attitude.hpp"
#include "slung/model/helpers.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

namespace slung::model {
namespace {

Eigen::Matrix3d referenceRotation(double roll, double pitch, double yaw) {
  // Independent construction with Eigen's angle-axis products: Rz(ψ)·Ry(θ)·Rx(φ).
  return (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

TEST(Attitude, RotationMatchesAnIndependentConstructionAndRoundTrips) {
  const double cases[][3] = {{0.1, -0.2, 0.3}, {-0.5, 0.4, 2.9}, {0.0, 0.0, -3.0}, {1.0, -1.2, 0.7}};
  for (const auto& c : cases) {
    const Eigen::Vector3d rpy(c[0], c[1], c[2]);
    const Eigen::Matrix3d R = rotationFromEuler(rpy);
    EXPECT_LT((R - referenceRotation(c[0], c[1], c[2])).norm(), 1e-12);
    EXPECT_LT((thrustDirection(rpy) - R.col(2)).norm(), 1e-12);
    EXPECT_LT((eulerFromRotation(R) - rpy).norm(), 1e-12);
  }
}

TEST(Attitude, SignConventionsOfDesign) {
  // docs/conventions.md: at ψ = 0 positive pitch pushes +x, positive roll pushes −y.
  EXPECT_GT(thrustDirection({0.0, 0.2, 0.0}).x(), 0.0);
  EXPECT_LT(thrustDirection({0.2, 0.0, 0.0}).y(), 0.0);
  const Eigen::Vector3d fwd = attitudeFromThrustVector({1.0, 0.0, 9.81}, 0.0);
  EXPECT_GT(fwd.y(), 0.0);
  EXPECT_NEAR(fwd.x(), 0.0, 1e-15);
  const Eigen::Vector3d left = attitudeFromThrustVector({0.0, 1.0, 9.81}, 0.0);
  EXPECT_LT(left.x(), 0.0);
  // Facing +y (ψ = π/2), accelerating along +y is pitching forward.
  const Eigen::Vector3d fwd_y = attitudeFromThrustVector({0.0, 1.0, 9.81}, M_PI / 2);
  EXPECT_NEAR(fwd_y.y(), std::atan2(1.0, 9.81), 1e-12);
  EXPECT_NEAR(fwd_y.x(), 0.0, 1e-12);
}

TEST(Attitude, CommandedBodyZIsAlongTheThrustVectorAndYawIsExact) {
  const double cases[][4] = {{3.0, -2.0, 20.0, 0.4}, {-8.0, 5.0, 12.0, -2.5},
                             {0.0, 0.0, 5.0, 1.0}, {10.0, 10.0, 3.0, 3.1}};
  for (const auto& c : cases) {
    const Eigen::Vector3d f(c[0], c[1], c[2]);
    const Eigen::Vector3d att = attitudeFromThrustVector(f, c[3]);
    EXPECT_LT((thrustDirection(att) - f.normalized()).norm(), 1e-12);
    EXPECT_NEAR(eulerFromRotation(rotationFromEuler(att)).z(), c[3], 1e-12);
  }
}

}  // namespace
}  // namespace slung::control
