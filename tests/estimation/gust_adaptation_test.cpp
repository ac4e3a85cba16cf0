// The force walk's gust scale (EstimatorSettings::force_adapt_max_scale) on the filter's own
// linear model: where the truth's force walks as the filter is told, the scale stays near 1;
// where it walks four times faster (gusts), the scale rises and the swing and force estimates
// are better for it; a knock on the payload moves it little.
#include "linear_truth.hpp"
#include "plant_loop.hpp"

#include <gtest/gtest.h>

#include <cstdio>

namespace {

using namespace slung;
namespace ix = model::ix;
namespace iz = estimation::iz;

struct GustRun {
  double scale_end = 0.0;   ///< forceNoiseScale() at the end
  double scale_max = 0.0;   ///< ... its largest value
  double swing_err = 0.0;   ///< mean |swing estimate − truth| over the last half [rad]
  double force_err = 0.0;   ///< mean |f̂ − f| horizontally over the last half [N]
};

/// 60 s of hover on the linear truth whose force walks at truth_force_std [N/√s], the
/// accelerometer fused; the filter is told the default walk (0.15 N/√s) and adapts up to
/// max_scale. knock: the swing rate jumps by 1 rad/s at 3 s.
GustRun hover(double truth_force_std, double max_scale, bool knock = false, unsigned seed = 11) {
  const model::VehicleParams p;
  estimation::EstimatorSettings s;
  s.force_adapt_max_scale = max_scale;
  estimation::EstimatorSettings world = s;
  world.force_std.head<2>().setConstant(truth_force_std);
  test::LinearTruth truth(p, world, seed);
  truth.z(ix::Z) = 2.0;
  model::Input u_held = model::hoverInput(p);
  const auto m = test::augmentedModel(p, s.estimate_force, s.estimate_attitude_offset);
  double t_now = 0.0;
  test::Plant plant{[&](double dt, const model::Input& u) {
                      u_held = u;
                      truth.step(dt, u);
                      if (knock && t_now < 3.0 && t_now + dt >= 3.0) truth.z(ix::DTHETA_L) += 1.0;
                      t_now += dt;
                    },
                    [&] { return Eigen::Vector2d(truth.z(ix::THETA), truth.z(ix::PHI)); },
                    [&] { return Eigen::Vector3d(truth.z.head<3>()); },
                    [&] {
                      const test::Vz zdot = m.A * truth.z + m.B * u_held + m.c;
                      return Eigen::Vector3d(zdot.segment<3>(ix::VX) + Eigen::Vector3d(0, 0, p.gravity));
                    }};
  estimation::SwingEstimator kf(p, s);
  test::LoopOptions o;
  o.duration = 60.0;
  o.accel_noise = 0.2;
  o.seed = seed;
  GustRun r;
  int n = 0;
  test::runLoop(kf, plant, o, [&](double t) {
    r.scale_max = std::max(r.scale_max, kf.forceNoiseScale());
    if (t < 30.0) return;
    r.swing_err += std::hypot(kf.payloadAngles()(0) - truth.z(ix::PHI_L), kf.payloadAngles()(1) - truth.z(ix::THETA_L));
    r.force_err += (kf.totalForce().head<2>() - truth.z.segment<2>(iz::FX)).norm();
    ++n;
  });
  r.scale_end = kf.forceNoiseScale();
  r.swing_err /= n;
  r.force_err /= n;
  return r;
}

TEST(GustScale, StaysNearOneWhereTheForceWalksAsTold) {
  for (unsigned seed : {11u, 12u, 13u}) {
    const GustRun r = hover(0.15, 4.0, false, seed);
    std::printf("seed %u, force walk as told: scale %.3f at the end, %.3f at most\n", seed, r.scale_end, r.scale_max);
    EXPECT_LT(r.scale_max, 1.1);
  }
}

// Three seeds' means: on one seed the filter told the truth's own walk was worse on the swing
// than the slow one (0.062 against 0.057 rad), so a single run proves little either way.
TEST(GustScale, RisesWhereTheForceWalksFasterAndTheEstimatesGain) {
  double swing_fixed = 0, swing_adapted = 0, force_fixed = 0, force_adapted = 0;
  for (unsigned seed : {11u, 12u, 13u}) {
    const GustRun fixed = hover(0.6, 1.0, false, seed), adapted = hover(0.6, 4.0, false, seed);
    std::printf("seed %u, force walk 4x the told: scale %.2f; swing error %.4f rad adapted, %.4f fixed; force error %.3f N, %.3f N\n",
                seed, adapted.scale_end, adapted.swing_err, fixed.swing_err, adapted.force_err, fixed.force_err);
    EXPECT_DOUBLE_EQ(fixed.scale_max, 1.0);
    EXPECT_GT(adapted.scale_end, 1.6);
    EXPECT_LE(adapted.scale_max, 4.0);
    swing_fixed += fixed.swing_err; swing_adapted += adapted.swing_err;
    force_fixed += fixed.force_err; force_adapted += adapted.force_err;
  }
  EXPECT_LT(swing_adapted, 0.92 * swing_fixed);
  EXPECT_LT(force_adapted, 0.92 * force_fixed);
}

TEST(GustScale, AKnockMovesItLittle) {
  for (unsigned seed : {11u, 12u, 13u}) {
    const GustRun r = hover(0.15, 4.0, true, seed);
    std::printf("seed %u, a knock of 1 rad/s: scale %.3f at most\n", seed, r.scale_max);
    EXPECT_LT(r.scale_max, 1.1);
  }
}

}  // namespace
