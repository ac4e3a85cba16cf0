// After construction nothing allocates: predict (new step each time), every update (with kicks
// detected), resets.
#include "alloc_counter.hpp"
#include "slung/estimation/swing_estimator.hpp"
#include "slung/model/helpers.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <limits>

namespace {

using namespace slung;

TEST(Allocation, FilterLoopAllocatesNothing) {
  const model::VehicleParams p;
  estimation::EstimatorSettings s;
  s.estimate_attitude_bias = true;
  estimation::SwingEstimator kf(p, s);
  const model::Input u = model::hoverInput(p);
  test::AllocationScope scope;
  double t = 0.0;
  for (int k = 0; k < 500; ++k) {
    t += 0.009 + 0.002 * (k % 3);  // a new step (new discretisation) on most ticks
    kf.updateAttitude(t, 0.01, -0.01, 0.3);
    if (k % 10 == 0) kf.updatePosition(t, Eigen::Vector3d(0, 0, 1));
    // Alternating pulls: one-signed innovations, so the kick detector fires now and then (the
    // strong ones fit implausible jumps, which are rejected).
    const double pull = k < 250 ? 0.5 : 3.0;
    kf.updateSpecificForce(t, Eigen::Vector3d((k / 50) % 2 ? pull : -pull, 0.0, 9.81), 0.01, -0.01, 0.3);
    kf.predict(t, kf.commandToInput(0.0, 0.01, u(model::iu::F)));
    (void)kf.disturbanceTerm();
  }
  kf.updatePosition(t - 1.0, Eigen::Vector3d(0, 0, 1));  // rejected
  kf.updateAttitude(t + 0.01, std::numeric_limits<double>::quiet_NaN(), 0, 0);
  kf.predict(t + 5.0, u);  // gap
  const long kicks = kf.counters().kicks_detected, rejected = kf.counters().kicks_rejected;
  kf.reset();
  EXPECT_EQ(scope.count(), 0u);
  std::printf("kicks applied %ld, rejected %ld\n", kicks, rejected);
  EXPECT_GT(kicks, 0);  // the detector's paths ran too
  EXPECT_GT(rejected, 0);
}

}  // namespace
