// Noise scheduling (EstimatorSettings::hover_*): near hover, with the accelerometer fused, a
// position fix moves the estimate less than with one tuning everywhere; in flight (speed ≥
// 2·hover_speed) and without the accelerometer the hover tuning changes nothing.
#include "slung/estimation/swing_estimator.hpp"
#include "slung/model/helpers.hpp"

#include <gtest/gtest.h>

namespace {

using namespace slung;
namespace ix = model::ix;

estimation::EstimatorSettings tuning(bool hover_scales) {
  estimation::EstimatorSettings s;
  s.specific_force_start_delay = 0.0;
  if (!hover_scales) s.hover_velocity_scale = s.hover_position_scale = 1.0;
  return s;
}

/// Runs 1 s at 100 Hz (attitude and, if `accel`, the accelerometer every tick) from speed vx,
/// with a position fix 3 cm off the prediction at 0.5 s; returns the state at 1 s.
estimation::SwingEstimator::AugState run(bool hover_scales, bool accel, double vx) {
  const model::VehicleParams p;
  estimation::SwingEstimator kf(p, tuning(hover_scales));
  estimation::SwingEstimator::AugState z = estimation::SwingEstimator::AugState::Zero();
  z(ix::Z) = 2.0;
  z(ix::VX) = vx;
  estimation::SwingEstimator::Covariance P = estimation::SwingEstimator::Covariance::Identity() * 1e-4;
  kf.setEstimate(0.0, z, P, model::hoverInput(p));
  for (int k = 1; k <= 100; ++k) {
    const double t = 0.01 * k;
    kf.updateAttitude(t, 0.0, 0.0, 0.0);
    if (accel) kf.updateSpecificForce(t, Eigen::Vector3d(0.0, 0.0, p.gravity), 0.0, 0.0, 0.0);
    if (k == 50) kf.updatePosition(t, Eigen::Vector3d(vx * t + 0.03, 0.0, 2.0));
    kf.predict(t);
  }
  return kf.augmentedState();
}

TEST(HoverTuning, NearHoverAFixMovesTheEstimateLess) {
  const auto scheduled = run(true, true, 0.0), uniform = run(false, true, 0.0);
  EXPECT_GT(uniform(ix::X), 0.0);
  EXPECT_LT(std::abs(scheduled(ix::VX)), 0.5 * std::abs(uniform(ix::VX)))
      << "velocity after a 3 cm fix: " << scheduled(ix::VX) << " scheduled, " << uniform(ix::VX) << " uniform";
}

TEST(HoverTuning, InFlightAndWithoutAccelerometerItChangesNothing) {
  EXPECT_TRUE(run(true, true, 2.0) == run(false, true, 2.0));   // 2 m/s ≥ 2·hover_speed
  EXPECT_TRUE(run(true, false, 0.0) == run(false, false, 0.0));  // no accelerometer fused
}

}  // namespace
