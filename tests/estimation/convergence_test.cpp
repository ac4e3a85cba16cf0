// From a wrong initial swing (the filter starts at rest, the load is swinging) the estimate
// converges, on the linear model and on the nonlinear model.
#include "linear_truth.hpp"
#include "plant_loop.hpp"
#include "test_vehicles.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

namespace {

using namespace slung;

double swingError(const estimation::SwingEstimator& kf, double phi_l, double theta_l) {
  return std::hypot(kf.payloadAngles()(0) - phi_l, kf.payloadAngles()(1) - theta_l);
}

TEST(Convergence, LinearModelFromWrongInitialSwing) {
  const model::VehicleParams p;
  estimation::EstimatorSettings s;
  s.start_at_rest = false;  // a payload swinging at the start: nothing known (initial_std)
  s.force_std.setConstant(0.05);  // no force in the truth: the slow walk sets the late noise
  test::LinearTruth truth(p, s, 11);
  truth.noise = false;
  truth.z(model::ix::Z) = 2.0;
  truth.z(model::ix::PHI_L) = 0.2;
  truth.z(model::ix::THETA_L) = 0.3;
  estimation::SwingEstimator kf(p, s);
  test::Plant plant{[&](double dt, const model::Input& u) { truth.step(dt, u); },
                    [&] { return Eigen::Vector2d(truth.z(model::ix::THETA), truth.z(model::ix::PHI)); },
                    [&] { return Eigen::Vector3d(truth.z.head<3>()); }};
  const double T_l = model::pendulumPeriod(p);
  double err_after_one_period = 1e9, max_err_late = 0.0;
  test::LoopOptions o;
  o.duration = 3.0 * T_l;
  test::runLoop(kf, plant, o, [&](double t) {
    const double e = swingError(kf, truth.z(model::ix::PHI_L), truth.z(model::ix::THETA_L));
    if (std::abs(t - T_l) < 0.006) err_after_one_period = e;
    if (t > 2.0 * T_l) max_err_late = std::max(max_err_late, e);
  });
  // The initial error is 0.36 rad; after one period it is below 15 % of it, later ~noise.
  EXPECT_LT(err_after_one_period, 0.054);
  EXPECT_LT(max_err_late, 0.02);
}

// The truth is the nonlinear model of the vehicle the filter is told; on the thesis's vehicle
// and on the other one (test_vehicles.hpp), where a wrong factor of l in the filter's pendulum
// would put its swing out of phase with the load's within a period.
TEST(Convergence, NonlinearModelFromWrongInitialSwing) {
  for (const model::VehicleParams& p : {model::VehicleParams{}, test::otherVehicle()}) {
    SCOPED_TRACE(p.cable_length);
    const model::Dynamics dyn(p);
    model::State x = model::State::Zero();
    x(model::ix::Z) = 2.0;
    x(model::ix::PHI_L) = -0.25;
    x(model::ix::THETA_L) = 0.35;
    estimation::SwingEstimator kf(p);
    test::Plant plant{[&](double dt, const model::Input& u) {
                        for (int i = 0; i < 10; ++i) dyn.step(x, u, dt / 10);
                      },
                      [&] { return Eigen::Vector2d(x(model::ix::THETA), x(model::ix::PHI)); },
                      [&] { return Eigen::Vector3d(x.head<3>()); }};
    const double T_l = 2.0 * M_PI * std::sqrt(p.cable_length / p.gravity);
    double sum = 0.0, max_late = 0.0;
    int count = 0;
    test::LoopOptions o;
    o.duration = 4.0 * T_l;
    test::runLoop(kf, plant, o, [&](double t) {
      const double e = swingError(kf, x(model::ix::PHI_L), x(model::ix::THETA_L));
      if (t > 1.5 * T_l) {
        sum += e;
        ++count;
        max_late = std::max(max_late, e);
      }
    });
    std::printf("l = %.1f m: swing error after 1.5 T_l mean %.4f max %.4f rad\n", p.cable_length, sum / count,
                max_late);
    // The 0.43 rad initial swing error decays; what is left is the linear model's error on a
    // nonlinear swing, of the order of the neglected second-order terms (0.35² ≈ 0.1 times the
    // swing). Bounds: mean 0.02 rad, max 0.05 rad (measured mean 0.013 / 0.009, max 0.022 /
    // 0.020; a filter told l = 1 m on the other vehicle: mean 0.054, max 0.115).
    EXPECT_LT(sum / count, 0.02);
    EXPECT_LT(max_late, 0.05);
  }
}

}  // namespace
