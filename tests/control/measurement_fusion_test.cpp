// fuseMeasurement, the one place where a Measurement becomes filter updates: each sample goes to
// its own update with its own fields (roll, pitch, yaw in that order; the accelerometer rotated
// with the attitude reported beside it), only when its flag says it is new, the attitude first;
// the statuses name the refused sample. The oracle is a second filter fed by hand, sample by
// sample, from values the test names itself; the values differ in every component, so a swapped
// field, a dropped flag or a different order gives a different estimate.
#include "slung/control/measurement_fusion.hpp"
#include "slung/model/helpers.hpp"
#include "test_vehicles.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace {

using namespace slung;
using estimation::EstimatorStatus;
using estimation::SwingEstimator;

estimation::EstimatorSettings settings() {
  estimation::EstimatorSettings s;
  s.specific_force_start_delay = 0.0;  // all three accelerometer axes are fused from the start
  return s;
}

/// Bit-for-bit equal estimates (state, covariance, heading, time).
void expectSameFilter(const SwingEstimator& a, const SwingEstimator& b, const char* when) {
  SCOPED_TRACE(when);
  EXPECT_TRUE((a.augmentedState().array() == b.augmentedState().array()).all())
      << "fused:\n" << a.augmentedState().transpose() << "\nby hand:\n" << b.augmentedState().transpose();
  EXPECT_TRUE((a.covariance().array() == b.covariance().array()).all());
  EXPECT_EQ(a.yaw(), b.yaw());
  EXPECT_EQ(a.time(), b.time());
}

/// A hovering vehicle's samples at tick k (100 Hz): every component distinct and varying.
struct Samples {
  double t, roll, pitch, yaw;
  Eigen::Vector3d position, specific_force;
};
Samples samplesAt(int k) {
  const double t = 0.01 * k;
  return {t,
          0.021 + 0.002 * std::sin(3.0 * t),
          -0.034 + 0.003 * std::cos(2.0 * t),
          0.41 + 0.01 * t,
          Eigen::Vector3d(1.2 + 0.05 * t, -0.7 + 0.02 * t, 2.1 - 0.01 * t),
          Eigen::Vector3d(0.31 + 0.1 * t, -0.22, 9.93 - 0.05 * t)};
}

control::Measurement measurementOf(const Samples& s) {
  control::Measurement m;
  m.t = s.t;
  m.attitude = Eigen::Vector3d(s.roll, s.pitch, s.yaw);
  m.position = s.position;
  m.specific_force = s.specific_force;
  m.specific_force_valid = true;
  return m;
}

TEST(MeasurementFusion, EachSampleGoesToItsOwnUpdateWithItsOwnFields) {
  const model::VehicleParams p = test::otherVehicle();
  SwingEstimator fused(p, settings());
  SwingEstimator by_hand(p, settings());
  const model::Input u = model::hoverInput(p);
  for (int k = 0; k <= 60; ++k) {
    const Samples s = samplesAt(k);
    control::Measurement m = measurementOf(s);
    m.position_valid = k % 10 == 0;  // 10 Hz fixes beside 100 Hz attitude and accelerometer
    if (!m.position_valid) m.position = Eigen::Vector3d(40.0, -30.0, 20.0);  // stale, must not be used
    const control::FusionStatus status = control::fuseMeasurement(fused, m);

    const EstimatorStatus attitude = by_hand.updateAttitude(s.t, s.roll, s.pitch, s.yaw);
    EXPECT_EQ(status.attitude, attitude) << "tick " << k;
    if (k % 10 == 0) EXPECT_EQ(status.position, by_hand.updatePosition(s.t, s.position)) << "tick " << k;
    else EXPECT_EQ(status.position, EstimatorStatus::Ok) << "tick " << k;
    EXPECT_EQ(status.specific_force,
              by_hand.updateSpecificForce(s.t, s.specific_force, s.roll, s.pitch, s.yaw))
        << "tick " << k;
    EXPECT_FALSE(status.anyRejected()) << "tick " << k;
    expectSameFilter(fused, by_hand, "after a tick");
    // The same input for both, so that the estimates keep moving apart from their samples.
    fused.predict(s.t, u);
    by_hand.predict(s.t, u);
  }
  // The comparison means something: the filter used the samples (ready, fused every fix and
  // accelerometer sample, the estimate near the fixes).
  EXPECT_TRUE(fused.ready());
  EXPECT_GT(fused.counters().ok, 100);
  EXPECT_LT((fused.state().head<3>() - samplesAt(60).position).norm(), 0.1);
}

TEST(MeasurementFusion, TheFirstTicksAccelerometerSampleIsUsedOnceAttitudeAndPositionAreIn) {
  // The accelerometer is ignored until the filter is ready: fused after the attitude and the
  // position of the same tick, the first sample already counts.
  const model::VehicleParams p = test::otherVehicle();
  SwingEstimator with_accel(p, settings());
  SwingEstimator without_accel(p, settings());
  control::Measurement m = measurementOf(samplesAt(0));
  control::fuseMeasurement(with_accel, m);
  m.specific_force_valid = false;
  control::fuseMeasurement(without_accel, m);
  EXPECT_TRUE(with_accel.ready());
  EXPECT_FALSE((with_accel.augmentedState().array() == without_accel.augmentedState().array()).all())
      << "the first tick's accelerometer sample changed nothing";
}

TEST(MeasurementFusion, SamplesNotFlaggedNewAreNotFused) {
  const model::VehicleParams p = test::otherVehicle();
  SwingEstimator fused(p, settings());
  SwingEstimator by_hand(p, settings());
  const Samples s0 = samplesAt(0);
  control::fuseMeasurement(fused, measurementOf(s0));
  by_hand.updateAttitude(s0.t, s0.roll, s0.pitch, s0.yaw);
  by_hand.updatePosition(s0.t, s0.position);
  by_hand.updateSpecificForce(s0.t, s0.specific_force, s0.roll, s0.pitch, s0.yaw);
  expectSameFilter(fused, by_hand, "first tick");

  // Each flag in turn: that field holds a far-off value that would move the estimate if fused.
  const Samples s = samplesAt(1);
  control::Measurement m = measurementOf(s);
  m.attitude_valid = false;
  m.specific_force_valid = false;
  m.attitude = Eigen::Vector3d(0.5, -0.4, 2.0);
  m.specific_force = Eigen::Vector3d(5.0, 5.0, 0.0);
  control::FusionStatus status = control::fuseMeasurement(fused, m);
  by_hand.updatePosition(s.t, s.position);
  expectSameFilter(fused, by_hand, "only the position new");
  EXPECT_EQ(status.attitude, EstimatorStatus::Ok);
  EXPECT_EQ(status.specific_force, EstimatorStatus::Ok);

  const Samples s2 = samplesAt(2);
  m = measurementOf(s2);
  m.position_valid = false;
  m.specific_force_valid = false;
  m.position = Eigen::Vector3d(40.0, -30.0, 20.0);
  m.specific_force = Eigen::Vector3d(5.0, 5.0, 0.0);
  status = control::fuseMeasurement(fused, m);
  by_hand.updateAttitude(s2.t, s2.roll, s2.pitch, s2.yaw);
  expectSameFilter(fused, by_hand, "only the attitude new");
  EXPECT_EQ(status.position, EstimatorStatus::Ok);

  control::Measurement none = measurementOf(samplesAt(3));
  none.attitude_valid = none.position_valid = none.specific_force_valid = false;
  none.position = Eigen::Vector3d(40.0, -30.0, 20.0);
  none.attitude = Eigen::Vector3d(0.5, -0.4, 2.0);
  status = control::fuseMeasurement(fused, none);
  expectSameFilter(fused, by_hand, "nothing new");
  EXPECT_FALSE(status.anyRejected());
}

TEST(MeasurementFusion, StatusesNameTheRefusedSample) {
  const model::VehicleParams p = test::otherVehicle();
  SwingEstimator kf(p, settings());
  control::Measurement m = measurementOf(samplesAt(0));
  control::FusionStatus s = control::fuseMeasurement(kf, m);
  EXPECT_EQ(s.attitude, EstimatorStatus::Initialised);
  EXPECT_EQ(s.position, EstimatorStatus::Initialised);
  EXPECT_FALSE(s.anyRejected());

  // The same tick again: duplicates, ignored, and not a bad measurement.
  s = control::fuseMeasurement(kf, m);
  EXPECT_EQ(s.attitude, EstimatorStatus::RepeatedTimestamp);
  EXPECT_EQ(s.position, EstimatorStatus::RepeatedTimestamp);
  EXPECT_EQ(s.specific_force, EstimatorStatus::RepeatedTimestamp);
  EXPECT_FALSE(s.anyRejected());

  m = measurementOf(samplesAt(1));
  m.position.y() = std::nan("");
  s = control::fuseMeasurement(kf, m);
  EXPECT_TRUE(estimation::accepted(s.attitude));
  EXPECT_EQ(s.position, EstimatorStatus::RejectedNonFinite);
  EXPECT_TRUE(estimation::accepted(s.specific_force));
  EXPECT_TRUE(s.anyRejected());

  m = measurementOf(samplesAt(2));
  m.specific_force.x() = std::numeric_limits<double>::infinity();
  s = control::fuseMeasurement(kf, m);
  EXPECT_EQ(s.specific_force, EstimatorStatus::RejectedNonFinite);
  EXPECT_TRUE(s.anyRejected());

  m = measurementOf(samplesAt(3));
  m.attitude.z() = std::nan("");  // the accelerometer is rotated with it: refused too
  m.position_valid = false;
  s = control::fuseMeasurement(kf, m);
  EXPECT_EQ(s.attitude, EstimatorStatus::RejectedNonFinite);
  EXPECT_EQ(s.specific_force, EstimatorStatus::RejectedNonFinite);
  EXPECT_EQ(s.position, EstimatorStatus::Ok);
  EXPECT_TRUE(s.anyRejected());

  m = measurementOf(samplesAt(1));  // stamped before the filter's time
  m.t = 0.005;
  s = control::fuseMeasurement(kf, m);
  EXPECT_EQ(s.attitude, EstimatorStatus::RejectedTimeBackwards);
  EXPECT_EQ(s.position, EstimatorStatus::RejectedTimeBackwards);
  EXPECT_TRUE(s.anyRejected());
}

}  // namespace
