// The observer wrapper passes the wrapped controller's command through, feeds the filter and
// fills the payload estimate; its tick allocates nothing.
#include "alloc_counter.hpp"
#include "slung/control/observed_controller.hpp"
#include "slung/model/helpers.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace {

using namespace slung;

/// A fixed hover command; counts ticks.
class Hover final : public control::Controller {
 public:
  explicit Hover(double thrust) : thrust_(thrust) {}
  bool setWaypoints(std::span<const control::Waypoint>) override { return true; }
  control::Output update(const control::Measurement&) noexcept override {
    ++ticks;
    control::Output o;
    o.command.thrust = thrust_;
    o.command.pitch = 0.01;
    o.status = control::Status::Ok;
    return o;
  }
  std::string_view name() const override { return "hover"; }
  int ticks = 0;

 private:
  double thrust_;
};

TEST(ObservedController, PassesCommandThroughAndFillsEstimate) {
  const model::VehicleParams p;
  control::ObservedController c(std::make_unique<Hover>(p.hoverThrust()), p);
  EXPECT_EQ(c.name(), "hover");
  control::Measurement m;
  m.position = Eigen::Vector3d(0, 0, 2);
  control::Output first = c.update(m);
  EXPECT_TRUE(c.estimator().ready());
  EXPECT_DOUBLE_EQ(first.command.thrust, p.hoverThrust());
  EXPECT_DOUBLE_EQ(first.command.pitch, 0.01);
  EXPECT_TRUE(first.payload_angles_estimate.allFinite());
  test::AllocationScope scope;
  for (int k = 1; k <= 100; ++k) {
    m.t = 0.01 * k;
    m.position_valid = (k % 10 == 0);
    const control::Output o = c.update(m);
    EXPECT_TRUE(o.payload_angles_estimate.allFinite());
  }
  EXPECT_EQ(scope.count(), 0u);
  EXPECT_EQ(static_cast<const Hover&>(c.inner()).ticks, 101);
  EXPECT_EQ(c.lastPredictStatus(), estimation::EstimatorStatus::Ok);
  // The filter saw the command: held pitch 0.01 drives the modelled attitude towards K·0.01.
  EXPECT_GT(c.estimator().state()(model::ix::THETA), 0.0);
}

TEST(ObservedController, BadMeasurementIsReportedNotFatal) {
  const model::VehicleParams p;
  control::ObservedController c(std::make_unique<Hover>(p.hoverThrust()), p);
  control::Measurement m;
  c.update(m);
  m.t = 0.01;
  m.position(0) = std::nan("");
  const control::Output o = c.update(m);
  EXPECT_EQ(c.lastPositionStatus(), estimation::EstimatorStatus::RejectedNonFinite);
  EXPECT_TRUE(o.payload_angles_estimate.allFinite());
  EXPECT_THROW(control::ObservedController(nullptr, p), std::invalid_argument);
}

}  // namespace
