// Disturbance estimation: a constant force on the UAV (linear model), an attitude offset the
// flight controller flies on (nonlinear model), a thrust error (nonlinear model) and a reported
// attitude bias (linear model, bias states on) are recovered.
#include "linear_truth.hpp"
#include "plant_loop.hpp"

#include <gtest/gtest.h>

#include <cstdio>

namespace {

using namespace slung;
namespace ix = model::ix;
namespace iz = estimation::iz;

TEST(Disturbance, ConstantForceOnLinearModel) {
  const model::VehicleParams p;
  estimation::EstimatorSettings s;
  // A constant force, so the slow walk its truth has: the default's faster one (gusts) follows
  // it too, at the price of noise, checked at the end.
  s.force_std.setConstant(0.05);
  test::LinearTruth truth(p, s, 5);
  truth.noise = false;
  truth.z(ix::Z) = 2.0;
  const Eigen::Vector3d f(0.6, -0.4, 0.8);  // [N]
  truth.z.segment<3>(iz::FX) = f;           // constant: no process noise in the truth
  estimation::SwingEstimator kf(p, s);
  test::Plant plant{[&](double dt, const model::Input& u) { truth.step(dt, u); },
                    [&] { return Eigen::Vector2d(truth.z(ix::THETA), truth.z(ix::PHI)); },
                    [&] { return Eigen::Vector3d(truth.z.head<3>()); }};
  test::LoopOptions o;
  o.duration = 15.0;
  test::runLoop(kf, plant, o, [](double) {});
  // At one heading f and the attitude offset's force are one force: their sum is observed.
  EXPECT_LT((kf.totalForce() - f).norm(), 0.05) << kf.totalForce().transpose();
  // The swing estimate is not pulled away by the force: the load hangs straight in truth too.
  EXPECT_LT(std::hypot(kf.payloadAngles()(0) - truth.z(ix::PHI_L), kf.payloadAngles()(1) - truth.z(ix::THETA_L)), 0.01);
  // Offset-free: the hold cancels f̂, so the UAV ends near its target.
  EXPECT_LT((truth.z.head<3>() - Eigen::Vector3d(0, 0, 2)).norm(), 0.1);

  // The default walk: the same force within 0.15 N (measured 0.09).
  const estimation::EstimatorSettings d;
  test::LinearTruth truth_d(p, d, 5);
  truth_d.noise = false;
  truth_d.z(ix::Z) = 2.0;
  truth_d.z.segment<3>(iz::FX) = f;
  estimation::SwingEstimator kf_d(p, d);
  test::Plant plant_d{[&](double dt, const model::Input& u) { truth_d.step(dt, u); },
                      [&] { return Eigen::Vector2d(truth_d.z(ix::THETA), truth_d.z(ix::PHI)); },
                      [&] { return Eigen::Vector3d(truth_d.z.head<3>()); }};
  test::runLoop(kf_d, plant_d, o, [](double) {});
  std::printf("constant force: %.3f N off on the slow walk, %.3f N on the default\n", (kf.totalForce() - f).norm(),
              (kf_d.totalForce() - f).norm());
  EXPECT_LT((kf_d.totalForce() - f).norm(), 0.15) << kf_d.totalForce().transpose();
}

TEST(Disturbance, AttitudeOffsetTheFlightControllerFliesOnNonlinear) {
  // The reported attitude is true + b and the inner loop drives the REPORTED attitude to K·θ_d,
  // so the true tilt is off by −b: the filter sees it as the force M_t·g·(−b_θ, b_φ).
  const model::VehicleParams p;
  const model::Dynamics dyn(p);
  const Eigen::Vector2d b(0.03, -0.02);  // (θ, φ) [rad]
  model::State x = model::State::Zero();
  x(ix::Z) = 2.0;
  estimation::EstimatorSettings s;
  s.force_std.setConstant(0.05);  // a constant offset: the slow walk sets only the noise
  estimation::SwingEstimator kf(p, s);
  test::Plant plant{[&](double dt, const model::Input& u) {
                      model::Input ut = u;
                      ut(model::iu::THETA_D) -= b(0) / p.pitch.gain;
                      ut(model::iu::PHI_D) -= b(1) / p.roll.gain;
                      for (int i = 0; i < 10; ++i) dyn.step(x, ut, dt / 10);
                    },
                    [&] { return Eigen::Vector2d(x(ix::THETA) + b(0), x(ix::PHI) + b(1)); },
                    [&] { return Eigen::Vector3d(x.head<3>()); }};
  test::LoopOptions o;
  o.duration = 15.0;
  test::runLoop(kf, plant, o, [](double) {});
  EXPECT_NEAR(kf.equivalentAttitudeOffset()(0), b(0), 0.002);
  EXPECT_NEAR(kf.equivalentAttitudeOffset()(1), b(1), 0.002);
  EXPECT_LT(std::hypot(x(ix::PHI_L) - kf.payloadAngles()(0), x(ix::THETA_L) - kf.payloadAngles()(1)), 0.01);
  EXPECT_LT((x.head<3>() - Eigen::Vector3d(0, 0, 2)).norm(), 0.1);  // offset-free hold
}

TEST(Disturbance, ThrustErrorOnNonlinearModel) {
  // Thrust 3 % weaker than commanded: a downward force of 3 % of the weight.
  const model::VehicleParams p;
  const model::Dynamics dyn(p);
  model::State x = model::State::Zero();
  x(ix::Z) = 2.0;
  estimation::SwingEstimator kf(p);
  test::Plant plant{[&](double dt, const model::Input& u) {
                      model::Input ut = u;
                      ut(model::iu::F) *= 0.97;
                      for (int i = 0; i < 10; ++i) dyn.step(x, ut, dt / 10);
                    },
                    [&] { return Eigen::Vector2d(x(ix::THETA), x(ix::PHI)); },
                    [&] { return Eigen::Vector3d(x.head<3>()); }};
  test::LoopOptions o;
  o.duration = 15.0;
  test::runLoop(kf, plant, o, [](double) {});
  // The hold commands F = w − f̂_z, so the missing thrust is 0.03·F: f = −0.03·w/0.97.
  EXPECT_NEAR(kf.force().z(), -0.03 * p.hoverThrust() / 0.97, 0.01);
  EXPECT_NEAR(x(ix::Z), 2.0, 0.05);
}

TEST(Disturbance, ReportedAttitudeBiasWithBiasStates) {
  const model::VehicleParams p;
  estimation::EstimatorSettings s;
  s.estimate_attitude_bias = true;
  s.force_std.setConstant(0.05);  // constant bias, no force: the slow walk sets only the noise
  test::LinearTruth truth(p, s, 9);
  truth.noise = false;
  truth.z(ix::Z) = 2.0;
  const Eigen::Vector2d b(-0.02, 0.015);
  truth.z.segment<2>(iz::B_THETA) = b;
  estimation::SwingEstimator kf(p, s);
  test::Plant plant{[&](double dt, const model::Input& u) { truth.step(dt, u); },
                    [&] { return Eigen::Vector2d(truth.z(ix::THETA) + b(0), truth.z(ix::PHI) + b(1)); },
                    [&] { return Eigen::Vector3d(truth.z.head<3>()); }};
  test::LoopOptions o;
  o.duration = 20.0;
  test::runLoop(kf, plant, o, [](double) {});
  EXPECT_NEAR(kf.attitudeBias()(0), b(0), 0.002);
  EXPECT_NEAR(kf.attitudeBias()(1), b(1), 0.002);
  EXPECT_LT(kf.totalForce().head<2>().norm(), 0.05);  // not mistaken for a force (nor an offset flown on)
}

}  // namespace
