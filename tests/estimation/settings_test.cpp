// Bad tuning is rejected at setup with messages naming the field, the value and the range.
#include "slung/estimation/estimator_status.hpp"
#include "slung/estimation/swing_estimator.hpp"
#include "slung/model/validation.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace {

using namespace slung::estimation;
using ::testing::HasSubstr;

TEST(Settings, DefaultsAreValid) { EXPECT_TRUE(validate(EstimatorSettings{}).empty()); }

TEST(Settings, EachBadFieldIsNamedWithValueAndRange) {
  EstimatorSettings s;
  s.position_std(2) = -1.0;
  s.attitude_std(0) = std::numeric_limits<double>::quiet_NaN();
  s.max_gap = 0.0;
  s.position_latency = 2.0;
  const auto errors = validate(s);
  ASSERT_EQ(errors.size(), 4u);
  EXPECT_EQ(errors[0].field, "position_std[2]");
  EXPECT_THAT(errors[0].message, HasSubstr("position_std[2] = -1 is out of range: must be > 0 m"));
  EXPECT_EQ(errors[1].field, "attitude_std[0]");
  EXPECT_EQ(errors[2].field, "position_latency");
  EXPECT_EQ(errors[3].field, "max_gap");
}

TEST(Settings, HoverScalesAreRangeChecked) {
  EstimatorSettings s;
  s.hover_velocity_scale = 1.5;
  s.hover_position_scale = 0.5;
  const auto errors = validate(s);
  ASSERT_EQ(errors.size(), 2u);
  EXPECT_THAT(errors[0].message, HasSubstr("hover_velocity_scale = 1.5 is out of range: must be > 0 and <= 1"));
  EXPECT_THAT(errors[1].message, HasSubstr("hover_position_scale = 0.5 is out of range: must be >= 1"));
}

TEST(Settings, TheTensionsTimeConstantIsRangeChecked) {
  EstimatorSettings s;
  s.cable_tension_time_constant = 0.0;
  const auto errors = validate(s);
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_EQ(errors[0].field, "cable_tension_time_constant");
  EXPECT_THAT(errors[0].message, HasSubstr("cable_tension_time_constant = 0 is out of range: must be > 0 s"));
}

TEST(Settings, TheGustScaleIsRangeChecked) {
  EstimatorSettings s;
  s.force_adapt_max_scale = 0.5;
  s.force_adapt_time = 0.0;
  auto errors = validate(s);
  ASSERT_EQ(errors.size(), 2u);
  EXPECT_THAT(errors[0].message, HasSubstr("force_adapt_max_scale = 0.5 is out of range: must be >= 1"));
  EXPECT_THAT(errors[1].message, HasSubstr("force_adapt_time = 0 is out of range: must be > 0 s"));
  s.force_adapt_max_scale = s.force_adapt_time = std::numeric_limits<double>::infinity();
  errors = validate(s);  // every check wants a finite value
  ASSERT_EQ(errors.size(), 2u);
  EXPECT_THAT(errors[0].message, HasSubstr("force_adapt_max_scale = inf is out of range: must be a finite number >= 1"));
  EXPECT_EQ(errors[1].field, "force_adapt_time");
}

TEST(Settings, DisabledDisturbanceNoiseIsNotChecked) {
  EstimatorSettings s;
  s.estimate_force = false;
  s.force_std.setZero();
  EXPECT_TRUE(validate(s).empty());
  s.estimate_force = true;
  EXPECT_EQ(validate(s).size(), 3u);
}

TEST(Settings, ConstructorThrowsListingEveryError) {
  EstimatorSettings s;
  s.initial_swing_std = -0.1;
  s.process_std(9) = -2.0;
  try {
    SwingEstimator kf({}, s);
    FAIL() << "expected ValidationError";
  } catch (const slung::ValidationError& e) {
    EXPECT_EQ(e.errors().size(), 2u);
    EXPECT_THAT(e.what(), HasSubstr("process_std[9] = -2"));
    EXPECT_THAT(e.what(), HasSubstr("initial_swing_std = -0.1"));
  }
}

TEST(Settings, InvalidVehicleIsRejected) {
  slung::model::VehicleParams p;
  p.cable_length = 0.0;
  EXPECT_THROW(SwingEstimator kf(p), slung::ValidationError);
}

TEST(Status, EveryStatusHasItsName) {
  EXPECT_EQ(toString(EstimatorStatus::Ok), "ok");
  EXPECT_EQ(toString(EstimatorStatus::Initialised), "initialised");
  EXPECT_EQ(toString(EstimatorStatus::RejectedNonFinite), "rejected_non_finite");
  EXPECT_EQ(toString(EstimatorStatus::RejectedTimeBackwards), "rejected_time_backwards");
  EXPECT_EQ(toString(EstimatorStatus::RepeatedTimestamp), "repeated_timestamp");
  EXPECT_EQ(toString(EstimatorStatus::GapReset), "gap_reset");
  EXPECT_EQ(toString(EstimatorStatus::CovarianceReset), "covariance_reset");
  EXPECT_TRUE(accepted(EstimatorStatus::GapReset));
  EXPECT_FALSE(accepted(EstimatorStatus::RepeatedTimestamp));
}

}  // namespace
