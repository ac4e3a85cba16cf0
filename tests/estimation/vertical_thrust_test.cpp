// The rotors lift by the collective thrust's vertical component F·cos θ·cos φ; the hover model's
// F lifts straight up. The filter predicts with the vertical component at its estimated tilt, so
// a vehicle banked at a steady tilt, its collective raised to hold altitude as the MPC's command
// does, is not read as pushed down by a force.
#include "slung/estimation/swing_estimator.hpp"
#include "slung/model/dynamics.hpp"
#include "slung/model/helpers.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <cmath>
#include <cstdio>
#include <random>

namespace {

using namespace slung;
namespace ix = model::ix;
namespace iu = model::iu;

struct Outcome {
  double force_z = 0.0;     ///< f̂_z at the end [N]
  double vz_error = 0.0;    ///< largest |ż̂ − ż| over the last second [m/s]
  double z_error = 0.0;     ///< largest |ẑ − z| over the last second [m]
};

/// Level hover for 1 s, then a lean of (pitch, roll) with the collective at M_t·g/(cos θ·cos φ)
/// held for 2 s on the nonlinear model (the UAV accelerates sideways, its height held); the
/// filter is fed the held command, the attitude, the fixes and (when `accel`) the accelerometer.
Outcome bank(double pitch, double roll, bool accel) {
  const model::VehicleParams p;
  const model::Dynamics dyn(p);
  estimation::EstimatorSettings s;
  estimation::SwingEstimator kf(p, s);
  model::State x = model::State::Zero();
  x(ix::Z) = 5.0;
  std::mt19937 rng(7);
  std::normal_distribution<double> n(0.0, 1.0);
  model::Input u = model::hoverInput(p);
  Outcome out;
  const double dt = 0.01;
  for (int k = 0; k < 300; ++k) {
    const double t = k * dt;
    if (t >= 1.0) {
      u(iu::THETA_D) = pitch / p.pitch.gain;
      u(iu::PHI_D) = roll / p.roll.gain;
      // The collective holds the total weight at the tilt flown (the payload, a pendulum in the
      // accelerating frame, hangs along the thrust once the lean has settled).
      u(iu::F) = p.hoverThrust() / (std::cos(x(ix::THETA)) * std::cos(x(ix::PHI)));
    }
    kf.updateAttitude(t, x(ix::PHI) + 0.005 * n(rng), x(ix::THETA) + 0.005 * n(rng), 0.0);
    model::State xdot;
    dyn.derivative(x, u, xdot);
    const Eigen::Vector3d f_w = xdot.segment<3>(ix::VX) + Eigen::Vector3d(0, 0, p.gravity);
    const Eigen::Matrix3d R = (Eigen::AngleAxisd(x(ix::THETA), Eigen::Vector3d::UnitY()) *
                               Eigen::AngleAxisd(x(ix::PHI), Eigen::Vector3d::UnitX()))
                                  .toRotationMatrix();
    Eigen::Vector3d f_b = R.transpose() * f_w;
    for (int i = 0; i < 3; ++i) f_b(i) += 0.1 * n(rng);
    if (accel) kf.updateSpecificForce(t, f_b, x(ix::PHI), x(ix::THETA), 0.0);
    if (k % 10 == 0) {
      Eigen::Vector3d pos = x.head<3>();
      for (int i = 0; i < 3; ++i) pos(i) += 0.01 * n(rng);
      kf.updatePosition(t, pos);
    }
    kf.predict(t, u);
    for (int i = 0; i < 10; ++i) dyn.step(x, u, dt / 10);
    if (t >= 2.0 && kf.ready()) {
      out.vz_error = std::max(out.vz_error, std::abs(kf.state()(ix::VZ) - x(ix::VZ)));
      out.z_error = std::max(out.z_error, std::abs(kf.state()(ix::Z) - x(ix::Z)));
    }
  }
  out.force_z = kf.force().z();
  return out;
}

TEST(VerticalThrust, ABankedCollectiveIsNotReadAsAForce) {
  struct Case {
    double pitch, roll;
    bool accel;
  };
  for (const Case& k : {Case{0.0, 0.0, true}, Case{0.3, 0.0, true}, Case{0.2, -0.25, true}, Case{0.2, -0.25, false}}) {
    SCOPED_TRACE(::testing::Message() << k.pitch << " " << k.roll << " " << k.accel);
    const Outcome o = bank(k.pitch, k.roll, k.accel);
    std::printf("banked (%.2f, %.2f) rad%s: f_z estimate %.3f N, |vz error| <= %.3f m/s, |z error| <= %.3f m\n",
                k.pitch, k.roll, k.accel ? "" : " without the accelerometer", o.force_z, o.vz_error, o.z_error);
    // Lifting with F itself, f̂_z takes the collective's excess over the vertical thrust,
    // M_t·g·(1/(cos θ·cos φ) − 1) = 1.1–1.3 N here (measured: −0.84 to −1.18 N); the height and its rate stay within the same
    // bounds either way (the accelerometer and the fixes see to them).
    EXPECT_LT(std::abs(o.force_z), 0.3);
    EXPECT_LT(o.vz_error, 0.2);
    EXPECT_LT(o.z_error, 0.04);
  }
}

}  // namespace
