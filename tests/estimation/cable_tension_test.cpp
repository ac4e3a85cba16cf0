// The cable pulls with its tension, which the filter learns from the accelerometer's vertical
// reading: on the nonlinear model of a vehicle whose payload is 50 % heavier or lighter than
// told, the swing is estimated on the pull the cable really has.
#include "plant_loop.hpp"

#include "slung/model/dynamics.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

namespace {

using namespace slung;
namespace ix = model::ix;

struct Outcome {
  double mean_error = 0.0;  ///< swing-estimate error after 3 periods [rad]
  double ratio = 0.0;       ///< cableTensionRatio() at the end
};

/// A swinging start (0.35 rad) on the nonlinear model of `truth`, the filter told `told`, with
/// the accelerometer; the PD hold of plant_loop.hpp flies on the estimate.
Outcome fly(const model::VehicleParams& told, const model::VehicleParams& truth, bool learn,
            double thrust_scale = 1.0) {
  estimation::EstimatorSettings s;
  s.start_at_rest = false;
  s.cable_tension_from_accelerometer = learn;
  const model::Dynamics dyn(truth);
  model::State x = model::State::Zero();
  x(ix::Z) = 2.0;
  x(ix::PHI_L) = -0.2;
  x(ix::THETA_L) = 0.3;
  model::Input u_held = model::hoverInput(told);
  test::Plant plant{[&](double dt, const model::Input& u) {
                      u_held = u;
                      u_held(model::iu::F) *= thrust_scale;
                      for (int i = 0; i < 10; ++i) dyn.step(x, u_held, dt / 10);
                    },
                    [&] { return Eigen::Vector2d(x(ix::THETA), x(ix::PHI)); },
                    [&] { return Eigen::Vector3d(x.head<3>()); },
                    [&] {
                      model::State xdot;
                      dyn.derivative(x, u_held, xdot);
                      return Eigen::Vector3d(xdot.segment<3>(ix::VX) + Eigen::Vector3d(0, 0, truth.gravity));
                    }};
  estimation::SwingEstimator kf(told, s);
  const double T_l = 2.0 * M_PI * std::sqrt(truth.cable_length / truth.gravity);
  test::LoopOptions o;
  o.duration = 6.0 * T_l;
  o.accel_noise = 0.1;
  double sum = 0.0;
  int n = 0;
  test::runLoop(kf, plant, o, [&](double t) {
    if (t < 3.0 * T_l) return;
    sum += std::hypot(kf.payloadAngles()(0) - x(ix::PHI_L), kf.payloadAngles()(1) - x(ix::THETA_L));
    ++n;
  });
  return {sum / n, kf.cableTensionRatio()};
}

TEST(CableTension, APayloadHeavierOrLighterThanToldIsEstimatedOnItsOwnPull) {
  const model::VehicleParams told;  // 0.5 kg on 1 m
  for (const double scale : {1.5, 0.5}) {
    SCOPED_TRACE(scale);
    model::VehicleParams truth = told;
    truth.payload_mass *= scale;
    const Outcome learned = fly(told, truth, true);
    const Outcome fixed = fly(told, truth, false);
    std::printf("payload %.2f x told: swing error %.4f rad learning the tension (ratio %.3f), %.4f on the told weight\n",
                scale, learned.mean_error, learned.ratio, fixed.mean_error);
    // What the cable carries is the payload's weight and the swing's mean pull (a few per cent).
    EXPECT_NEAR(learned.ratio, scale, 0.1 * scale);
    EXPECT_LT(learned.mean_error, 0.6 * fixed.mean_error);  // measured: 0.45 (1.5×), 0.53 (0.5×)
  }
}

TEST(CableTension, OnTheToldVehicleItLearnsTheToldWeightAndChangesLittle) {
  const model::VehicleParams p;
  const Outcome learned = fly(p, p, true);
  const Outcome fixed = fly(p, p, false);
  std::printf("told vehicle: swing error %.4f rad learning the tension (ratio %.3f), %.4f without\n",
              learned.mean_error, learned.ratio, fixed.mean_error);
  EXPECT_NEAR(learned.ratio, 1.0, 0.05);
  EXPECT_DOUBLE_EQ(fixed.ratio, 1.0);  // off: never learned
  EXPECT_LT(learned.mean_error, 1.2 * fixed.mean_error + 0.002);
}

// The limit (docs/estimation.md): the tension is taught by the commanded thrust, so a thrust
// curve that is off reads as a payload weight that is off. The hold flies s·F = M_t·g, and the
// missing (1 − s)·F is taken for the cable's: T/(m_l·g) = 1 + (1 − s)/s·M_t/m_l.
TEST(CableTension, AThrustCurveOffIsReadAsAPayloadWeightOff) {
  const model::VehicleParams p;
  for (const double s : {0.95, 1.05}) {
    SCOPED_TRACE(s);
    const Outcome learned = fly(p, p, true, s);
    const Outcome fixed = fly(p, p, false, s);
    std::printf("thrust %.2f x commanded: swing error %.4f rad learning the tension (ratio %.3f), %.4f without\n",
                s, learned.mean_error, learned.ratio, fixed.mean_error);
    EXPECT_NEAR(learned.ratio, 1.0 + (1.0 - s) / s * p.totalMass() / p.payload_mass, 0.02);
    // The swing is then read on a pull 25 % off, as with a payload told 25 % off: measured
    // 1.2–1.5× the error on the told weight.
    EXPECT_LT(learned.mean_error, 2.0 * fixed.mean_error);
  }
}

}  // namespace
