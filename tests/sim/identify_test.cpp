// Inner-loop identification: recovers a known first-order system exactly, and fits the plant's
// real inner loop (PX4-like cascade, motors) close to first order.
#include "slung/sim/identify.hpp"
#include "slung/sim/runner.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace slung::sim {
namespace {

TEST(Identify, RecoversAKnownFirstOrderSystem) {
  const double K = 0.9, T = 0.2, h = 0.01;
  std::vector<double> t, u, y;
  double theta = 0.05;  // non-zero start: the fit must handle the free response
  for (int k = 0; k < 800; ++k) {
    t.push_back(k * h);
    const double cmd = 0.1 * std::sin(0.8 * k * h) + ((k / 70) % 2 ? 0.05 : -0.05);
    u.push_back(cmd);
    y.push_back(theta);
    const double a = std::exp(-h / T);
    theta = a * theta + K * (1 - a) * cmd;
  }
  const AxisFit f = fitFirstOrder(t, u, y);
  EXPECT_NEAR(f.gain, K, 1e-6);
  EXPECT_NEAR(f.time_constant, T, 1e-6);
  EXPECT_GT(f.r_squared, 0.999999);
}

TEST(Identify, RejectsALogWithoutExcitation) {
  std::vector<double> t, u(100, 0.0), y(100, 0.0);
  for (int k = 0; k < 100; ++k) t.push_back(0.01 * k);
  EXPECT_THROW(fitFirstOrder(t, u, y), std::invalid_argument);
}

/// Multi-sines on pitch and roll at hover thrust (smooth, like flight manoeuvres): the plant's
/// own inner-loop response. (Square waves would weight the loop's small dead time heavily.)
class MultiSine final : public control::Controller {
 public:
  explicit MultiSine(double thrust) : thrust_(thrust) {}
  bool setWaypoints(std::span<const control::Waypoint>) override { return true; }
  control::Output update(const control::Measurement& m) noexcept override {
    control::Output o;
    o.status = control::Status::Ok;
    o.command.thrust = thrust_;
    const double w = 2.0 * M_PI;
    o.command.pitch = 0.05 * std::sin(w * 0.3 * m.t) + 0.03 * std::sin(w * 0.7 * m.t + 1) + 0.02 * std::sin(w * 1.3 * m.t + 2);
    o.command.roll = 0.05 * std::sin(w * 0.4 * m.t + 0.5) + 0.03 * std::sin(w * 0.9 * m.t) + 0.02 * std::sin(w * 1.1 * m.t + 1);
    return o;
  }
  std::string_view name() const override { return "multi_sine"; }

 private:
  double thrust_;
};

TEST(Identify, PlantsInnerLoopIsCloseToFirstOrder) {
  // A light payload: open-loop square waves would swing a heavy one, and its torque on the hook
  // is an input the first-order model does not have.
  Scenario s;
  s.vehicle.payload_mass = 0.01;
  s.syncPlantWithVehicle();
  s.duration = 8.0;
  s.reference = Reference::fromWaypoints({{0.0, Eigen::Vector3d(0, 0, 20), 0.0}});
  MultiSine ctrl(s.vehicle.hoverThrust());
  const Result r = runScenario(s, ctrl);
  std::vector<double> t, cp, p, cr, ro;
  for (const auto& row : r.log) {
    t.push_back(row.t); cp.push_back(row.cmd_pitch); p.push_back(row.pitch);
    cr.push_back(row.cmd_roll); ro.push_back(row.roll);
  }
  const AxisFit pitch = fitFirstOrder(t, cp, p), roll = fitFirstOrder(t, cr, ro);
  // Attitude P = 6.5/s alone would give T = 0.154 s; the rate loop and motors add a little lag.
  for (const AxisFit& f : {pitch, roll}) {
    EXPECT_NEAR(f.gain, 1.0, 0.1);
    EXPECT_GT(f.time_constant, 0.12);
    EXPECT_LT(f.time_constant, 0.25);
    EXPECT_GT(f.r_squared, 0.97);
  }
}

}  // namespace
}  // namespace slung::sim
