// est_converge_time and the MPC stack's keys (tg_err_mean, pos_err_ref_*, mpc_solve_us_*,
// tg_solve_ms_max) on hand-made logs: the definitions in metrics.hpp, edge cases included.
#include "slung/sim/metrics.hpp"

#include "slung/model/helpers.hpp"
#include "slung/sim/runner.hpp"
#include "slung/sim/scenario_yaml.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <sstream>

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

/// Four ticks of an MPC-stack log: target (3, 0, 2); the first tick before any plan (hold
/// reference at the start, no plan time), a plan adopted at the second (12 ms) and the fourth
/// (30 ms). Reference x = 1, 2, 2.5 then 3; UAV x = 0, 1.5, 2.5, 2.0 (y, z on target).
std::vector<LogRow> mpcLog() {
  const double ref_x[] = {0.0, 2.0, 2.5, 3.0}, uav_x[] = {0.0, 1.5, 2.5, 2.0};
  const double solve[] = {0.0, 1500.0, 900.0, 2100.0}, plan[] = {0.0, 12.0, 0.0, 30.0};
  std::vector<LogRow> rows;
  for (int k = 0; k < 4; ++k) {
    LogRow r;
    r.t = 0.01 * k;
    r.x = uav_x[k]; r.z = 2.0;
    r.target_x = 3.0; r.target_z = 2.0;
    r.ref_x = ref_x[k]; r.ref_z = 2.0;
    r.solve_time_us = solve[k];
    r.plan_solve_time_ms = plan[k];
    rows.push_back(r);
  }
  return rows;
}

TEST(MpcMetrics, GeneratorAndTrackingErrorsFromTheFirstAdoptedPlanOn) {
  const Metrics m = computeMetrics(mpcLog(), kHover, context(std::nullopt), 1.0);
  ASSERT_TRUE(m.tg_err_mean && m.pos_err_ref_mean && m.pos_err_ref_std);
  // Ticks 1..3: |ref − target| = 1, 0.5, 0 → mean 0.5 (tick 0, the hold, is left out: 3 m there).
  EXPECT_DOUBLE_EQ(*m.tg_err_mean, 0.5);
  // |UAV − ref| = 0.5, 0, 1 → mean 0.5, population std sqrt(((0)² + 0.5² + 0.5²)/3).
  EXPECT_DOUBLE_EQ(*m.pos_err_ref_mean, 0.5);
  EXPECT_NEAR(*m.pos_err_ref_std, std::sqrt(0.5 / 3.0), 1e-12);
}

TEST(MpcMetrics, SolveTimesOverTicksWithASolve) {
  const Metrics m = computeMetrics(mpcLog(), kHover, context(std::nullopt), 1.0);
  ASSERT_TRUE(m.mpc_solve_us_median && m.mpc_solve_us_max && m.tg_solve_ms_max);
  EXPECT_DOUBLE_EQ(*m.mpc_solve_us_median, 1500.0);  // of {900, 1500, 2100}: the 0 is no solve
  EXPECT_DOUBLE_EQ(*m.mpc_solve_us_max, 2100.0);
  EXPECT_DOUBLE_EQ(*m.tg_solve_ms_max, 30.0);
}

TEST(MpcMetrics, NullForAControllerWithoutOptimiser) {
  auto rows = mpcLog();
  for (auto& r : rows) r.solve_time_us = r.plan_solve_time_ms = 0.0;  // what the se3 baseline logs
  const Metrics m = computeMetrics(rows, kHover, context(std::nullopt), 1.0);
  EXPECT_FALSE(m.tg_err_mean || m.pos_err_ref_mean || m.pos_err_ref_std || m.mpc_solve_us_median ||
               m.mpc_solve_us_max || m.tg_solve_ms_max);
  const std::string json = metricsJson(m);
  for (const char* key : {"\"tg_err_mean\": null", "\"pos_err_ref_mean\": null", "\"pos_err_ref_std\": null",
                          "\"mpc_solve_us_median\": null", "\"mpc_solve_us_max\": null",
                          "\"tg_solve_ms_max\": null"}) {
    EXPECT_NE(json.find(key), std::string::npos) << key << "\n" << json;
  }
  std::ostringstream table;
  printMetricsTable(table, m, "se3");
  EXPECT_EQ(table.str().find("generator"), std::string::npos) << table.str();
  EXPECT_EQ(table.str().find("MPC solve"), std::string::npos) << table.str();
}

TEST(MpcMetrics, WrittenToMetricsJsonAndTable) {
  const Metrics m = computeMetrics(mpcLog(), kHover, context(std::nullopt), 1.0);
  const std::string json = metricsJson(m);
  EXPECT_NE(json.find("\"tg_err_mean\": 0.5"), std::string::npos) << json;
  EXPECT_NE(json.find("\"mpc_solve_us_median\": 1500.0"), std::string::npos) << json;
  EXPECT_NE(json.find("\"tg_solve_ms_max\": 30.0"), std::string::npos) << json;
  std::ostringstream table;
  printMetricsTable(table, m, "mpc");
  EXPECT_NE(table.str().find("generator vs target [m]     0.500"), std::string::npos) << table.str();
  EXPECT_NE(table.str().find("MPC solve [us]               1500 (median)  2100 (max)"), std::string::npos)
      << table.str();
}

// The thrust's chatter: mean |ΔF|/Δt over consecutive finite commands; a NaN tick is skipped,
// not counted as a change.
TEST(ThrustRate, MeanAbsoluteChangePerSecondOverFiniteCommands) {
  std::vector<LogRow> rows;
  for (int k = 0; k <= 100; ++k) {
    LogRow r;
    r.t = 0.01 * k;
    r.z = 2.0;
    r.cmd_roll = r.cmd_pitch = r.cmd_yaw = 0.0;
    r.cmd_thrust = 24.0 + (k % 2 ? 0.5 : -0.5);  // ±0.5 N every tick: 1 N per 10 ms
    if (k == 50) r.cmd_thrust = std::numeric_limits<double>::quiet_NaN();
    rows.push_back(r);
  }
  const Metrics m = computeMetrics(rows, kHover, context(std::nullopt), 1.0);
  // 98 steps of 1 N over 0.98 s plus the 0.02 s across the NaN, where the command is the same.
  EXPECT_NEAR(m.thrust_rate_mean, 98.0 / 1.0, 1e-9);
  EXPECT_EQ(m.nan_commands, 1);
  EXPECT_NE(metricsJson(m).find("\"thrust_rate_mean\": 98."), std::string::npos) << metricsJson(m);
}

/// 0.01 s rows hovering on kHover's target (0, 0, 2), the payload on a cable of `l` at
/// (φ_l, θ_l) = lean + (0, a(t)·sin(2πt)): a steady lean with a swing of amplitude a(t) about it.
template <class Amplitude>
std::vector<LogRow> leaningLog(Eigen::Vector2d lean, double l, Amplitude a) {
  std::vector<LogRow> rows;
  for (int k = 0; k <= 1500; ++k) {
    LogRow r;
    r.t = 0.01 * k;
    r.z = 2.0;
    r.target_z = 2.0;
    r.phi_l = lean.x();
    r.theta_l = lean.y() + a(r.t) * std::sin(2.0 * M_PI * r.t);
    const Eigen::Vector3d payload = Eigen::Vector3d(r.x, r.y, r.z) + l * model::cableDirection(r.phi_l, r.theta_l);
    r.payload_x = payload.x(); r.payload_y = payload.y(); r.payload_z = payload.z();
    r.cmd_roll = r.cmd_pitch = r.cmd_yaw = 0.0;
    r.cmd_thrust = 24.0;
    rows.push_back(r);
  }
  return rows;
}

// A steady wind's lean is where the payload comes to rest: settling measures the swing about it
// and the hanging point along it. Judged against straight down, a 0.08 rad lean on a 2 m cable is
// 0.08 rad of "swing" and a hanging point 0.16 m off, and never settles.
TEST(SettleTime, MeasuresTheSwingAboutTheRestingLean) {
  const Eigen::Vector2d lean(0.0, -0.08);
  const auto rows = leaningLog(lean, 2.0, [](double t) { return t < 5.0 ? 0.04 : 0.01; });
  MetricsContext c = context(std::nullopt);
  c.cable_length = 2.0;
  EXPECT_FALSE(computeMetrics(rows, kHover, c, 1.0).settle_time) << "still air: the lean is swing";
  c.rest_payload_angles = lean;
  const Metrics m = computeMetrics(rows, kHover, c, 1.0);
  ASSERT_TRUE(m.settle_time.has_value());
  // 0.04 rad about the lean is inside the 0.05 rad band and keeps the hanging point within
  // 2 m · 0.04 = 0.08 m of the target: settled from the first tick.
  EXPECT_NEAR(*m.settle_time, 0.0, 1e-12);
  EXPECT_NEAR(m.swing_max, 0.12, 1e-3) << "the swing figures stay absolute";
}

TEST(SettleTime, ASwingAboutTheLeanAboveTheBandIsNotSettled) {
  const Eigen::Vector2d lean(0.0, -0.08);
  const auto rows = leaningLog(lean, 2.0, [](double t) { return t < 5.0 ? 0.08 : 0.02; });
  MetricsContext c = context(std::nullopt);
  c.cable_length = 2.0;
  c.rest_payload_angles = lean;
  const Metrics m = computeMetrics(rows, kHover, c, 1.0);
  ASSERT_TRUE(m.settle_time.has_value());
  // The last tick with |0.08·sin(2πt)| ≥ 0.05 or its hanging point ≥ 0.1 m off is just before 5 s.
  EXPECT_GT(*m.settle_time, 4.8);
  EXPECT_LT(*m.settle_time, 5.0 + 1e-9);
  // A lean the other way is 0.16 rad from this one: never settled.
  c.rest_payload_angles = -lean;
  EXPECT_FALSE(computeMetrics(rows, kHover, c, 1.0).settle_time);
  // Sideways (φ_l) instead: 0.11 rad from it.
  c.rest_payload_angles = Eigen::Vector2d(0.08, 0.0);
  EXPECT_FALSE(computeMetrics(rows, kHover, c, 1.0).settle_time);
}

// The runner's context: a wind along +x leans the payload downwind, θ_l < 0 (θ_l > 0 leaves it
// behind in x), by the drag over the weight; still air hangs it straight down.
TEST(SettleTime, TheRunnersContextHoldsTheRestingLeanOfTheMeanWind) {
  ScenarioFile f = loadScenario(std::string(SLUNG_SOURCE_DIR) + "/scenarios/mpc_wind.yaml");
  Scenario& s = f.scenario;
  ASSERT_GT(s.wind.mean.x(), 1.0);
  const MetricsContext windy = metricsContext(s, Eigen::Vector3d::Zero());
  EXPECT_LT(windy.rest_payload_angles.y(), -0.005);
  EXPECT_NEAR(windy.rest_payload_angles.x(), 0.0, 1e-12);
  // ½·ρ·C_d·π·r²·w² against m_l·g.
  const double r = s.plant.payload_radius, w = s.wind.mean.x();
  const double drag = 0.5 * s.plant.air_density * s.plant.payload_drag_coeff * M_PI * r * r * w * w;
  EXPECT_NEAR(std::tan(-windy.rest_payload_angles.y()), drag / (s.plant.payload_mass * s.plant.gravity), 1e-12);
  s.wind.mean.setZero();
  EXPECT_EQ(metricsContext(s, Eigen::Vector3d::Zero()).rest_payload_angles, Eigen::Vector2d::Zero());
}

}  // namespace
}  // namespace slung::sim
