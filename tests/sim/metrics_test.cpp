// est_converge_time on hand-made logs: the definition in metrics.hpp, edge cases included.
#include "slung/sim/metrics.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace slung::sim {
namespace {

constexpr double kPeriod = 2.0 * M_PI;  // T_l for l = g

/// 0.01 s rows: true swing θ_l = 0.3·e^{-0.1 (t−1)} after t = 1, estimate error `err(t)`.
template <class Err>
std::vector<LogRow> log(Err err, double t_end = 20.0) {
  std::vector<LogRow> rows;
  for (int k = 0; k * 0.01 <= t_end + 1e-12; ++k) {
    LogRow r;
    r.t = k * 0.01;
    r.theta_l = r.t < 1.0 ? 0.0 : 0.3 * std::exp(-0.1 * (r.t - 1.0));
    r.est_theta_l = r.theta_l + err(r.t);
    r.est_phi_l = 0.0;
    rows.push_back(r);
  }
  return rows;
}

MetricsContext context(std::optional<double> impulse) {
  MetricsContext c;
  c.cable_length = 9.81;
  c.gravity = 9.81;
  c.payload_impulse_time = impulse;
  return c;
}

const Reference kHover = Reference::fromWaypoints({control::Waypoint{0.0, {0, 0, 2}, 0.0}});

TEST(EstConvergeTime, LastExitFromTheTenPercentBandInPendulumPeriods) {
  // Error 0.1 until t = 4.2 (then 0.02 < 0.03 = 10 % of the 0.3 peak), one late spike at 7.
  const auto rows = log([](double t) { return (t < 4.2 || std::abs(t - 7.0) < 0.005) ? 0.1 : 0.02; });
  const Metrics m = computeMetrics(rows, kHover, context(1.0), 1.0);
  ASSERT_TRUE(m.est_converge_time.has_value());
  EXPECT_NEAR(*m.est_converge_time, (7.0 - 1.0) / kPeriod, 0.011 / kPeriod);
}

TEST(EstConvergeTime, ZeroWhenNeverOutsideTheBand) {
  const Metrics m = computeMetrics(log([](double) { return 0.01; }), kHover, context(1.0), 1.0);
  ASSERT_TRUE(m.est_converge_time.has_value());
  EXPECT_DOUBLE_EQ(*m.est_converge_time, 0.0);
}

TEST(EstConvergeTime, EmptyWithoutImpulseOrWhenStillOutsideAtTheEnd) {
  EXPECT_FALSE(computeMetrics(log([](double) { return 0.0; }), kHover, context(std::nullopt), 1.0)
                   .est_converge_time);
  EXPECT_FALSE(computeMetrics(log([](double t) { return t > 19.0 ? 0.2 : 0.0; }), kHover, context(1.0), 1.0)
                   .est_converge_time);
  // No estimate at all (NaN, as a controller without a filter logs).
  auto rows = log([](double) { return 0.0; });
  for (auto& r : rows) r.est_theta_l = r.est_phi_l = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(computeMetrics(rows, kHover, context(1.0), 1.0).est_converge_time);
}

TEST(EstConvergeTime, WrittenToMetricsJson) {
  const Metrics m = computeMetrics(log([](double) { return 0.01; }), kHover, context(1.0), 1.0);
  EXPECT_NE(metricsJson(m).find("\"est_converge_time\": 0.0"), std::string::npos) << metricsJson(m);
}

}  // namespace
}  // namespace slung::sim
