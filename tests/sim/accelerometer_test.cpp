// The simulated accelerometer: specific force averaged over each sample interval, in the flight
// controller's frame, at its rate, with its noise; off when disabled; from the scenario YAML.
#include "slung/sim/scenario_yaml.hpp"
#include "slung/sim/sensors.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <cmath>

namespace slung::sim {
namespace {

constexpr double kG = 9.81;

/// Runs the sensors at 500 Hz for `duration` with constant acceleration `a` in W and frame R;
/// returns the last accelerometer sample and how many arrived.
std::pair<Eigen::Vector3d, int> run(const SensorParams& p, const Eigen::Vector3d& a, const Eigen::Matrix3d& R,
                                    double duration = 1.0) {
  Sensors s(p, 7);
  Eigen::Vector3d last = Eigen::Vector3d::Constant(NAN);
  int n = 0;
  for (int k = 0; k * 0.002 <= duration + 1e-12; ++k) {
    const double t = k * 0.002;
    s.sample(t, 0.5 * a * t * t, a * t, Eigen::Vector3d::Zero(), R, kG);
    const control::Measurement m = s.measure(t);
    if (m.specific_force_valid) { last = m.specific_force; ++n; }
  }
  return {last, n};
}

TEST(Accelerometer, ReadsTheSpecificForceInTheFlightControllersFrame) {
  SensorParams p;
  p.accelerometer.noise_std = 0.0;
  const auto [hover, n] = run(p, Eigen::Vector3d::Zero(), Eigen::Matrix3d::Identity());
  EXPECT_EQ(n, 101);  // 100 Hz over [0, 1] s
  EXPECT_TRUE(hover.isApprox(Eigen::Vector3d(0, 0, kG), 1e-9)) << hover.transpose();
  const Eigen::Matrix3d R = Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitY()).toRotationMatrix();
  const Eigen::Vector3d a(1.5, -0.5, 0.3);
  const auto [f, m] = run(p, a, R);
  EXPECT_TRUE(f.isApprox(R.transpose() * (a + Eigen::Vector3d(0, 0, kG)), 1e-9)) << f.transpose();
}

TEST(Accelerometer, NoiseHasItsStandardDeviationAndDisabledDeliversNothing) {
  SensorParams p;
  p.accelerometer.noise_std = 0.2;
  Sensors s(p, 3);
  double sum2 = 0.0;
  int n = 0;
  for (int k = 0; k < 50000; ++k) {
    const double t = k * 0.002;
    s.sample(t, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(),
             Eigen::Matrix3d::Identity(), kG);
    const control::Measurement m = s.measure(t);
    if (m.specific_force_valid && k > 0) { sum2 += m.specific_force.x() * m.specific_force.x(); ++n; }
  }
  EXPECT_NEAR(std::sqrt(sum2 / n), 0.2, 0.01);
  p.accelerometer.enabled = false;
  EXPECT_EQ(run(p, Eigen::Vector3d::Zero(), Eigen::Matrix3d::Identity()).second, 0);
}

TEST(Accelerometer, ScenarioYamlSetsAndValidatesIt) {
  const std::string head = "name: t\ncontroller: se3\nreference: {type: waypoints, points: [{t: 0, position: [0, 0, 2]}]}\n";
  const ScenarioFile f = parseScenario(head + "sensors:\n  accelerometer: {rate: 200, noise_std: 0.1, enabled: false}\n", "t.yaml", ".");
  EXPECT_DOUBLE_EQ(f.scenario.sensors.accelerometer.rate_hz, 200.0);
  EXPECT_DOUBLE_EQ(f.scenario.sensors.accelerometer.noise_std, 0.1);
  EXPECT_FALSE(f.scenario.sensors.accelerometer.enabled);
  try {
    parseScenario(head + "sensors:\n  accelerometer: {noise_std: -1}\n", "t.yaml", ".");
    FAIL();
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("t.yaml:5: sensors.accelerometer.noise_std: -1 is out of range: must be in [0, 10] m/s^2"),
              std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace slung::sim
