// The accelerometer measurement and the kick detector, on the filter's own linear model and on
// the nonlinear model: the accelerometer shows the swing sooner than the position does; a knock
// on the payload is detected and re-fitted; quiet hover raises no false kick; bad samples are
// rejected with their status.
#include "linear_truth.hpp"
#include "plant_loop.hpp"
#include "test_vehicles.hpp"

#include "slung/model/attitude.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>

namespace {

using namespace slung;
namespace ix = model::ix;

double swingError(const estimation::SwingEstimator& kf, const test::Vz& z) {
  return std::hypot(kf.payloadAngles()(0) - z(ix::PHI_L), kf.payloadAngles()(1) - z(ix::THETA_L));
}

/// Linear truth plant, the accelerometer reading the truth's acceleration rows.
test::Plant linearPlant(test::LinearTruth& truth, const model::VehicleParams& p,
                        const estimation::EstimatorSettings& s, model::Input& u_held) {
  const auto m = test::augmentedModel(p, s.estimate_force, s.estimate_attitude_offset);
  return test::Plant{
      [&truth, &u_held](double dt, const model::Input& u) { u_held = u; truth.step(dt, u); },
      [&truth] { return Eigen::Vector2d(truth.z(ix::THETA), truth.z(ix::PHI)); },
      [&truth] { return Eigen::Vector3d(truth.z.head<3>()); },
      [&truth, &u_held, m, g = p.gravity] {
        const test::Vz zdot = m.A * truth.z + m.B * u_held + m.c;
        return Eigen::Vector3d(zdot.segment<3>(ix::VX) + Eigen::Vector3d(0, 0, g));
      }};
}

/// Mean swing-estimate error over [from, to] of a run from a wrong initial swing.
double meanErrorFromWrongSwing(double accel_noise, double from, double to) {
  const model::VehicleParams p;
  estimation::EstimatorSettings s;
  s.specific_force_start_delay = 0.0;  // the measurement itself, from the first sample
  test::LinearTruth truth(p, s, 21);
  truth.noise = false;
  truth.z(ix::Z) = 2.0;
  truth.z(ix::THETA_L) = 0.3;
  model::Input u = model::hoverInput(p);
  test::Plant plant = linearPlant(truth, p, s, u);
  estimation::SwingEstimator kf(p, s);
  test::LoopOptions o;
  o.duration = to;
  o.accel_noise = accel_noise;
  double sum = 0.0;
  int n = 0;
  test::runLoop(kf, plant, o, [&](double t) {
    if (t >= from) { sum += swingError(kf, truth.z); ++n; }
  });
  return sum / n;
}

TEST(SpecificForce, ShowsTheSwingSoonerThanThePositionAlone) {
  const double T_l = model::pendulumPeriod(model::VehicleParams{});
  const double without = meanErrorFromWrongSwing(-1.0, 0.25 * T_l, 0.75 * T_l);
  const double with = meanErrorFromWrongSwing(0.2, 0.25 * T_l, 0.75 * T_l);
  std::printf("swing error over [T_l/4, 3T_l/4]: %.4f rad with the accelerometer, %.4f without\n", with, without);
  EXPECT_LT(with, 0.5 * without);
  EXPECT_LT(with, 0.05);
}

// The filter's measurement model is the hover linearisation: at a steady tilt (θ_d = θ/K held,
// so that θ does not decay over the 10 ms the filter predicts before it fuses) the nonlinear
// model's specific force and the filter's prediction agree to first order — at 0.05 rad the
// horizontal acceleration F·sin θ/m_uav differs from the linear M_t·g·θ/m_uav by
// F·θ³/(6·m_uav) ≈ 3e-4 m/s². The filter starts from its own covariance after its first fixes
// (not a tiny one that no innovation could move), so a sample moves the swing estimate by its
// gain times the innovation: a consistent sample must move it by less than a tenth of what a
// 0.01 m/s² error (1.6 % of the 0.61 m/s² the tilt gives) moves it (measured 1.8–2.3 %; a
// filter that predicts g·θ instead of M_t·g·θ/m_uav: 12 times as much). On both vehicles.
TEST(SpecificForce, MatchesTheNonlinearModelAtHoverAndInATiltedAcceleration) {
  estimation::EstimatorSettings s;
  s.specific_force_start_delay = 0.0;  // fused from the first sample
  s.start_at_rest = false;             // with initial_std's swing deviation: a useful gain
  for (const model::VehicleParams& p : {model::VehicleParams{}, test::otherVehicle()}) {
    for (const double tilt : {0.0, 0.05}) {
      SCOPED_TRACE(testing::Message() << "l = " << p.cable_length << ", tilt " << tilt);
      const model::Dynamics dyn(p);
      model::State x = model::State::Zero();
      x(ix::Z) = 2.0;
      x(ix::THETA) = tilt;
      model::Input u = model::hoverInput(p);
      u(model::iu::THETA_D) = tilt / p.pitch.gain;  // held: the tilt is steady over the step
      model::State xdot;
      ASSERT_EQ(dyn.derivative(x, u, xdot), model::ModelStatus::Ok);
      const Eigen::Vector3d f_w = xdot.segment<3>(ix::VX) + Eigen::Vector3d(0, 0, p.gravity);
      estimation::SwingEstimator kf(p, s);
      kf.updateAttitude(0.0, 0.0, tilt, 0.0);
      kf.updatePosition(0.0, x.head<3>());
      ASSERT_TRUE(kf.ready());
      estimation::SwingEstimator::AugState z = estimation::SwingEstimator::AugState::Zero();
      z.head<ix::N>() = x;
      kf.setEstimate(0.0, z, kf.covariance(), u);
      const Eigen::Matrix3d R = Eigen::AngleAxisd(tilt, Eigen::Vector3d::UnitY()).toRotationMatrix();
      auto swingMoveBy = [&](const Eigen::Vector3d& f) {
        estimation::SwingEstimator k = kf;
        EXPECT_EQ(k.updateSpecificForce(0.01, R.transpose() * f, 0.0, tilt, 0.0), estimation::EstimatorStatus::Ok);
        estimation::SwingEstimator predicted_only = kf;
        predicted_only.predict(0.01);
        return (k.payloadAngles() - predicted_only.payloadAngles()).norm();
      };
      const double consistent = swingMoveBy(f_w);
      const double off = swingMoveBy(f_w + Eigen::Vector3d(0.01, 0.0, 0.0));
      std::printf("l = %.1f m, tilt %.2f: the consistent sample moves the swing %.2e rad, 0.01 m/s² off %.2e rad\n",
                  p.cable_length, tilt, consistent, off);
      EXPECT_GT(off, 1e-4);  // the sample is fused with a useful gain
      EXPECT_LT(consistent, 0.1 * off);
    }
  }
}

TEST(SpecificForce, BadSamplesGetTheirStatusAndChangeNothing) {
  const model::VehicleParams p;
  estimation::EstimatorSettings s;
  s.specific_force_start_delay = 0.0;
  estimation::SwingEstimator kf(p, s);
  const Eigen::Vector3d hover(0, 0, p.gravity);
  // Before ready(): only the time moves.
  EXPECT_EQ(kf.updateSpecificForce(0.0, hover, 0, 0, 0), estimation::EstimatorStatus::Ok);
  EXPECT_FALSE(kf.ready());
  kf.updateAttitude(0.01, 0, 0, 0);
  kf.updatePosition(0.01, Eigen::Vector3d(0, 0, 2));
  ASSERT_TRUE(kf.ready());
  const auto z = kf.augmentedState();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(kf.updateSpecificForce(0.02, Eigen::Vector3d(nan, 0, 9.81), 0, 0, 0),
            estimation::EstimatorStatus::RejectedNonFinite);
  EXPECT_EQ(kf.updateSpecificForce(0.02, hover, 0, nan, 0), estimation::EstimatorStatus::RejectedNonFinite);
  EXPECT_EQ(kf.updateSpecificForce(0.005, hover, 0, 0, 0), estimation::EstimatorStatus::RejectedTimeBackwards);
  EXPECT_TRUE(kf.augmentedState() == z);
  EXPECT_EQ(kf.updateSpecificForce(0.02, hover, 0, 0, 0), estimation::EstimatorStatus::Ok);
  EXPECT_EQ(kf.updateSpecificForce(0.02, hover, 0, 0, 0), estimation::EstimatorStatus::RepeatedTimestamp);
  EXPECT_EQ(kf.counters().rejected_non_finite, 2);
}

/// A knock on the payload at t_kick: the swing rate jumps by 1 rad/s. Returns the mean error
/// over one pendulum period starting from_periods after it and the number of detected kicks.
/// force_std > 0 replaces the force's random walk [N/√s].
std::pair<double, long> knock(bool detect, double duration = 8.0, bool accelerometer = true,
                              bool estimate_force = true, double from_periods = 0.0, double force_std = -1.0) {
  const model::VehicleParams p;
  estimation::EstimatorSettings s;
  s.detect_kicks = detect;
  s.estimate_force = estimate_force;
  if (force_std > 0.0) s.force_std.setConstant(force_std);
  s.specific_force_start_delay = 0.0;
  test::LinearTruth truth(p, s, 5);
  truth.z(ix::Z) = 2.0;
  model::Input u = model::hoverInput(p);
  test::Plant plant = linearPlant(truth, p, s, u);
  const auto step = plant.step;
  const double t_kick = 3.0, T_l = model::pendulumPeriod(p);
  double t_now = 0.0;
  plant.step = [&](double dt, const model::Input& in) {
    step(dt, in);
    if (t_now < t_kick && t_now + dt >= t_kick) truth.z(ix::DTHETA_L) += 1.0;
    t_now += dt;
  };
  estimation::SwingEstimator kf(p, s);
  test::LoopOptions o;
  o.duration = duration;
  o.accel_noise = accelerometer ? 0.2 : -1.0;
  double sum = 0.0;
  int n = 0;
  test::runLoop(kf, plant, o, [&](double t) {
    const double t0 = t_kick + from_periods * T_l;
    if (t > t0 && t <= t0 + T_l) { sum += swingError(kf, truth.z); ++n; }
  });
  return {sum / n, kf.counters().kicks_detected};
}

TEST(KickDetector, RefitsTheSwingAfterAKnock) {
  const auto [err_off, kicks_off] = knock(false);
  const auto [err_on, kicks_on] = knock(true);
  std::printf("mean error over one period after the knock: %.4f rad with the detector (%ld kicks), %.4f without\n", err_on, kicks_on, err_off);
  EXPECT_EQ(kicks_off, 0);
  EXPECT_GE(kicks_on, 1);
  EXPECT_LT(err_on, 0.8 * err_off) << "mean error over one period after the knock: " << err_on
                                   << " rad with the detector, " << err_off << " without";
}

TEST(KickDetector, FromPositionFixesAloneOnlyWithTheForceStates) {
  // The fixes show the knock after about 1 s: compare over the second period after it. Without
  // the accelerometer the detector pays only on a slow force walk (docs/estimation.md): with the
  // default 0.15 N/√s the force takes the knock's first second (measured: 0.066 rad with the
  // detector against 0.064 without).
  const auto [err_off, kicks_off] = knock(false, 8.0, false, true, 1.0, 0.05);
  const auto [err_on, kicks_on] = knock(true, 8.0, false, true, 1.0, 0.05);
  std::printf("no accelerometer, mean error over the second period after the knock: %.4f rad with the detector (%ld kicks), %.4f without\n", err_on, kicks_on, err_off);
  EXPECT_GE(kicks_on, 1);
  EXPECT_LT(err_on, 0.95 * err_off);  // a small gain here (the fixes hold little of a swing)
  EXPECT_EQ(knock(true, 8.0, false, false).second, 0);  // no force states: the detector is idle
}

TEST(KickDetector, NoFalseKickInQuietHover) {
  const model::VehicleParams p;
  estimation::EstimatorSettings s;
  test::LinearTruth truth(p, s, 8);  // with the filter's own process noise: consistent data
  truth.z(ix::Z) = 2.0;
  model::Input u = model::hoverInput(p);
  test::Plant plant = linearPlant(truth, p, s, u);
  estimation::SwingEstimator kf(p, s);
  test::LoopOptions o;
  o.duration = 60.0;
  o.accel_noise = 0.2;
  test::runLoop(kf, plant, o, [](double) {});
  EXPECT_EQ(kf.counters().kicks_detected, 0);
}

}  // namespace

namespace {

TEST(SpecificForce, WaitsAfterTheStartAndSkipsHardTilt) {
  const model::VehicleParams p;
  estimation::EstimatorSettings s;
  s.specific_force_start_delay = 1.0;  // the default tilt gate: 0.6 rad
  estimation::SwingEstimator kf(p, s);
  kf.updateAttitude(0.0, 0, 0, 0);
  kf.updatePosition(0.0, Eigen::Vector3d(0, 0, 2));
  ASSERT_TRUE(kf.ready());
  const Eigen::Vector3d pull(1.0, 0.0, p.gravity);  // a swing's pull: would move θ_l at once
  kf.updateSpecificForce(0.5, pull, 0, 0, 0);
  EXPECT_DOUBLE_EQ(kf.payloadAngles()(1), 0.0);  // ignored: within the start delay
  kf.updateSpecificForce(1.5, pull, 0, 0, 0);
  EXPECT_GT(std::abs(kf.payloadAngles()(1)), 1e-3);  // fused now
  auto z = kf.augmentedState();
  z(model::ix::THETA) = 0.7;  // past the tilt gate
  kf.setEstimate(1.5, z, kf.covariance(), model::hoverInput(p));
  estimation::SwingEstimator predicted_only = kf;
  predicted_only.predict(1.51);
  kf.updateSpecificForce(1.51, pull, 0, 0.7, 0);
  EXPECT_TRUE(kf.augmentedState() == predicted_only.augmentedState());  // only the time update
}

// The accelerometer's prediction tilts the thrust actually held; at rest that is the weight the
// vehicle holds, W = M_t·g − f̂_z, not the told M_t·g. Near hover the time update must tilt W too,
// or with a payload mass error the two disagree by (W − M_t·g)·θ at a tilt held against wind or
// an attitude offset, and the filter settles the disagreement by drifting its position.
TEST(SpecificForce, NearHoverTheTimeUpdateTiltsTheWeightHeldAsTheAccelerometerModelDoes) {
  const model::VehicleParams p;
  namespace iz = estimation::iz;
  const double theta = 0.05;
  double dv[2] = {0.0, 0.0};
  for (int i = 0; i < 2; ++i) {
    const double weight = i == 0 ? 1.0 : 1.2;  // the true weight over the told M_t·g
    estimation::EstimatorSettings s;
    s.specific_force_start_delay = 1.0;  // the sample below is fused vertically only
    estimation::SwingEstimator kf(p, s);
    estimation::SwingEstimator::AugState z = estimation::SwingEstimator::AugState::Zero();
    z(ix::THETA) = theta;
    z(iz::FZ) = -(weight - 1.0) * p.hoverThrust();  // f̂_z has read the heavier vehicle
    model::Input u = model::hoverInput(p);
    u(model::iu::THETA_D) = theta / p.pitch.gain;  // the tilt is held over the step
    u(model::iu::F) *= weight;                      // and the thrust holds the weight
    kf.setEstimate(0.0, z, estimation::SwingEstimator::Covariance::Identity() * 1e-4, u);
    // An accelerometer sample that agrees with the vertical model puts the filter in its hover
    // tuning (the term is near hover only, where the accelerometer is in use).
    const Eigen::Vector3d f_body =
        model::rotationFromEuler({0.0, theta, 0.0}).transpose() * Eigen::Vector3d(0, 0, p.gravity);
    ASSERT_TRUE(estimation::accepted(kf.updateSpecificForce(0.0, f_body, 0.0, theta, 0.0)));
    ASSERT_TRUE(estimation::accepted(kf.predict(0.01)));
    dv[i] = kf.state()(ix::VX);
  }
  std::printf("dv_x over 10 ms at 0.05 rad: %.5f m/s holding M_t*g, %.5f holding 1.2*M_t*g\n", dv[0], dv[1]);
  EXPECT_GT(dv[0], 0.0);
  EXPECT_NEAR(dv[1] / dv[0], 1.2, 0.01);
}

}  // namespace
