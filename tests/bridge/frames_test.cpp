// ENU/FLU ↔ NED/FRD: every conversion both ways, against hand-worked cases and against the
// geometric meaning (a body vector rotated to the world is the same physical vector in both).
#include "slung/bridge/frames.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace slung::bridge {
namespace {

constexpr double kTol = 1e-12;

Eigen::Vector3d randomVector(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-10, 10);
  return {u(rng), u(rng), u(rng)};
}

/// Aerospace ZYX Euler angles of an NED ← FRD attitude.
Eigen::Vector3d nedEuler(const Eigen::Quaterniond& q) {
  const Eigen::Matrix3d R = q.toRotationMatrix();
  return {std::atan2(R(2, 1), R(2, 2)), -std::asin(R(2, 0)), std::atan2(R(1, 0), R(0, 0))};
}

TEST(Frames, WorldVectors) {
  EXPECT_TRUE(nedFromEnu({1, 2, 3}).isApprox(Eigen::Vector3d(2, 1, -3), kTol));  // east 1, north 2, up 3
  EXPECT_TRUE(enuFromNed({2, 1, -3}).isApprox(Eigen::Vector3d(1, 2, 3), kTol));
  std::mt19937_64 rng(1);
  for (int i = 0; i < 100; ++i) {
    const Eigen::Vector3d v = randomVector(rng);
    EXPECT_TRUE(enuFromNed(nedFromEnu(v)).isApprox(v, kTol));
    EXPECT_TRUE(nedFromEnu(enuFromNed(v)).isApprox(v, kTol));
  }
}

TEST(Frames, BodyVectors) {
  EXPECT_TRUE(frdFromFlu({1, 2, 3}).isApprox(Eigen::Vector3d(1, -2, -3), kTol));
  EXPECT_TRUE(fluFromFrd({1, -2, -3}).isApprox(Eigen::Vector3d(1, 2, 3), kTol));
  // The accelerometer at rest reads +g along FLU z (up) and −g along FRD z (down).
  EXPECT_TRUE(fluFromFrd({0, 0, -9.81}).isApprox(Eigen::Vector3d(0, 0, 9.81), kTol));
}

TEST(Frames, Headings) {
  EXPECT_NEAR(yawNedFromEnu(0.0), M_PI / 2, kTol);       // facing east
  EXPECT_NEAR(yawNedFromEnu(M_PI / 2), 0.0, kTol);       // facing north
  EXPECT_NEAR(yawNedFromEnu(M_PI), -M_PI / 2, kTol);     // facing west
  EXPECT_NEAR(std::abs(yawNedFromEnu(-M_PI / 2)), M_PI, kTol);  // facing south: ±π
  for (double psi = -3.1; psi < 3.1; psi += 0.1) {
    EXPECT_NEAR(yawEnuFromNed(yawNedFromEnu(psi)), psi, 1e-12);
    const double w = yawNedFromEnu(psi);
    EXPECT_GT(w, -M_PI);
    EXPECT_LE(w, M_PI);
  }
}

TEST(Frames, LevelAttitudes) {
  // Level, facing east in ENU (identity) = level, facing east in NED: yaw π/2 about down.
  const Eigen::Quaterniond q = nedFrdFromEnuFlu(Eigen::Quaterniond::Identity());
  const Eigen::Quaterniond east(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()));
  EXPECT_NEAR(std::abs(q.dot(east)), 1.0, kTol);
  // Level facing north in NED (identity) = level, yaw π/2 in ENU.
  const Eigen::Vector3d rpy = eulerFromQuaternion(enuFluFromNedFrd(Eigen::Quaterniond::Identity()));
  EXPECT_TRUE(rpy.isApprox(Eigen::Vector3d(0, 0, M_PI / 2), kTol));
}

TEST(Frames, QuaternionsBothWaysAndGeometrically) {
  std::mt19937_64 rng(2);
  for (int i = 0; i < 200; ++i) {
    const Eigen::Quaterniond q = Eigen::Quaterniond::UnitRandom();
    const Eigen::Quaterniond ned = nedFrdFromEnuFlu(q);
    EXPECT_NEAR(std::abs(enuFluFromNedFrd(ned).dot(q)), 1.0, kTol);
    EXPECT_GE(ned.w(), 0.0);
    // A body vector rotated into the world is the same physical vector in either convention.
    const Eigen::Vector3d b = randomVector(rng);
    EXPECT_TRUE((ned * frdFromFlu(b)).isApprox(nedFromEnu(q * b), 1e-10));
  }
}

TEST(Frames, EulerAnglesMapToRollMinusPitchAndYaw) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> tilt(-1.2, 1.2), yaw(-M_PI, M_PI);
  for (int i = 0; i < 200; ++i) {
    const Eigen::Vector3d rpy(tilt(rng), tilt(rng), yaw(rng));
    const Eigen::Quaterniond q = quaternionFromEuler(rpy);
    EXPECT_TRUE(eulerFromQuaternion(q).isApprox(rpy, 1e-10));
    const Eigen::Vector3d ned = nedEuler(nedFrdFromEnuFlu(q));
    EXPECT_NEAR(ned.x(), rpy.x(), 1e-10);
    EXPECT_NEAR(ned.y(), -rpy.y(), 1e-10);
    EXPECT_NEAR(wrapAngle(ned.z() - yawNedFromEnu(rpy.z())), 0.0, 1e-10);
  }
}

}  // namespace
}  // namespace slung::bridge
