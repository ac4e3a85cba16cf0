// MpcController: DARE, LQR equivalence of the unconstrained problem, closed loops on the
// nonlinear model (step, payload impulse, heading, disturbance), fallbacks, runtime tuning and
// the allocation-free tick.
#include "slung/control/mpc_controller.hpp"
#include "slung/model/attitude.hpp"

#include "alloc_counter.hpp"
#include "mpc_test_support.hpp"
#include "test_vehicles.hpp"

#include <gtest/gtest.h>

#include <Eigen/LU>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <utility>
#include <vector>

namespace slung::control {
namespace {

namespace ix = model::ix;
namespace iu = model::iu;
using test::holdReference;
using test::runLoop;

auto noop = [](double, const model::StateYaw&) {};

/// Short horizon for fast closed loops (T_d from the rule: 2.5·T_l/40 ≈ 125 ms).
MpcSettings fastSettings() {
  MpcSettings s;
  s.horizon = 40;
  s.time_limit = std::numeric_limits<double>::infinity();  // max_iterations bounds the solve:
                                                           // no outcome depends on the machine
  return s;
}

TEST(MpcDare, SolvesRiccatiEquationAndMatchesValueIteration) {
  for (const model::VehicleParams& v : {model::VehicleParams{}, test::otherVehicle()}) {
    SCOPED_TRACE(v.cable_length);
    MpcController mpc(v, fastSettings());
    const DareResult& d = mpc.lqr();
    ASSERT_TRUE(d.ok);
    EXPECT_LT(d.residual, 1e-6 * d.P.cwiseAbs().maxCoeff());
    // Independent check: plain Riccati recursion from P = Q until it stops changing, on the model
    // module's hover model at T_d (not the MPC's own copy of it).
    const model::DiscreteModel m = model::discretize(model::hoverLinearization(v), mpc.step());
    const MatrixXX Q = mpc.tuning().weights.q.asDiagonal();
    const MatrixUU R = mpc.tuning().weights.r.asDiagonal();
    MatrixXX P = Q;
    for (int i = 0; i < 20000; ++i) {
      const MatrixUU S = R + m.B.transpose() * P * m.B;
      const MatrixUX K = -S.lu().solve(m.B.transpose() * P * m.A);
      P = Q + m.A.transpose() * P * (m.A + m.B * K);
      P = 0.5 * (P + P.transpose()).eval();
    }
    EXPECT_LT((P - d.P).cwiseAbs().maxCoeff(), 1e-6 * P.cwiseAbs().maxCoeff());
  }
}

// The prediction model against pieces built here from the model module: the hover
// linearisation of the vehicle discretised by ZOH at the tick (stage 0) and at T_d (stages ≥ 1),
// Γ = ∫e^{Aτ}dτ for d̂, and the stage costs scaled by the stage length — in the QP the MPC hands
// the solver, on the thesis's vehicle and on the other one (test_vehicles.hpp). T_d is the
// thesis rule clamp(2.5·T_l/N, 20 ms, 150 ms) with T_l = 2π·sqrt(l/g), worked out by hand.
TEST(MpcFormulation, PredictionIsTheZohHoverModelAtTheTickAndAtTheStep) {
  const std::pair<model::VehicleParams, double> cases[] = {{model::VehicleParams{}, 0.05015166701776619},
                                                           {test::otherVehicle(), 0.07605876886145385}};
  for (const auto& [v, td] : cases) {
    SCOPED_TRACE(v.cable_length);
    MpcSettings s;  // N = 100 at 100 Hz
    s.time_limit = std::numeric_limits<double>::infinity();
    MpcController mpc(v, s);
    EXPECT_NEAR(mpc.step(), td, 1e-12);
    const model::LinearModel lin = model::hoverLinearization(v);
    const model::DiscreteModel at_tick = model::discretize(lin, s.tick);
    const model::DiscreteModel at_td = model::discretize(lin, td);
    model::ContinuousLinear<ix::N, ix::N> dist;  // ẋ = A·x + d̂
    dist.A = lin.A;
    dist.B.setIdentity();
    const auto gamma_tick = model::discretize(dist, s.tick);
    const auto gamma_td = model::discretize(dist, td);
    const ReferenceTrajectory ref = holdReference(v, Eigen::Vector3d(1, 0, 2));
    MpcInput in;
    in.reference = &ref;
    in.x(ix::Z) = 2.0;
    in.disturbance(ix::VX) = 0.3;
    in.disturbance(ix::THETA) = -0.02;
    ASSERT_EQ(mpc.update(in).status, Status::Ok);
    const qp::OcpQp& qp = mpc.problem();
    auto maxAbs = [](const Eigen::MatrixXd& a) { return a.cwiseAbs().maxCoeff(); };
    for (int k : {0, 1, 57, s.horizon - 1}) {
      SCOPED_TRACE(k);
      const auto& m = k == 0 ? at_tick : at_td;
      const auto& g = k == 0 ? gamma_tick : gamma_td;
      EXPECT_LT(maxAbs(qp.stage[k].A - m.A), 1e-12);
      EXPECT_LT(maxAbs(qp.stage[k].B - m.B), 1e-12);
      EXPECT_LT(maxAbs(qp.stage[k].b - (m.c + g.B * in.disturbance)), 1e-12);
      const double scale = k == 0 ? s.tick / td : 1.0;
      EXPECT_LT(maxAbs(qp.stage[k].Q - Eigen::MatrixXd(scale * s.tuning.weights.q.asDiagonal())), 1e-9);
      EXPECT_LT(maxAbs(qp.stage[k].R - Eigen::MatrixXd(scale * s.tuning.weights.r.asDiagonal())), 1e-9);
    }
    EXPECT_LT(maxAbs(mpc.stageModel(0).A - at_tick.A), 1e-12);
    EXPECT_LT(maxAbs(mpc.stageModel(1).A - at_td.A), 1e-12);
  }
}

/// Rotors strong enough that the thrust bound never binds either.
model::VehicleParams strongRotors() {
  model::VehicleParams v;
  v.rotor_max_thrust = 1e3;
  return v;
}

/// Limits that never bind, so the MPC is the unconstrained LQ problem (with strongRotors()).
MpcSettings unconstrained(MpcSettings s) {
  s.tuning.limits.tilt_max = 1.2;
  s.tuning.limits.speed_max = 1e3;
  s.tuning.limits.thrust_min_ratio = 0.0;
  s.tuning.limits.thrust_max_ratio = 100.0;
  s.tolerance = 1e-9;
  s.max_iterations = 100;
  return s;
}

/// The model input a command flies: its tilts, and the vertical component of its collective
/// thrust (the hover model's F).
model::Input modelInputOf(const Command& c) {
  return {c.pitch, c.roll, c.thrust * std::cos(c.pitch) * std::cos(c.roll)};
}

model::State smallOffset() {
  model::State e = model::State::Zero();
  e << 0.3, -0.2, 0.1, 0.05, -0.04, 0.1, 0.2, -0.1, 0.02, 0.03, 0.01, -0.02;
  return e;
}

TEST(MpcFormulation, UniformGridFirstInputIsLqrFeedback) {
  const model::VehicleParams v = strongRotors();
  MpcSettings s = unconstrained(fastSettings());
  s.step = 0.05;
  s.tick = 0.05;  // every stage T_d: the MPC with the DARE terminal cost is the LQR
  MpcController mpc(v, s);
  const Eigen::Vector3d p(1, 2, 3);
  const ReferenceTrajectory ref = holdReference(v, p);
  MpcInput in;
  in.reference = &ref;
  in.x.setZero();
  in.x.head<3>() = p;
  const model::State e = smallOffset();
  in.x += e;
  const MpcOutput out = mpc.update(in);
  ASSERT_EQ(out.status, Status::Ok);
  const model::Input u = modelInputOf(out.command);
  const model::Input expected = model::hoverInput(v) + mpc.lqr().K * e;
  EXPECT_LT((u - expected).cwiseAbs().maxCoeff(), 1e-5) << u.transpose() << " vs " << expected.transpose();
  // And the solver's first-stage Riccati gain is the LQR gain.
  EXPECT_LT((mpc.firstStageGain() - mpc.lqr().K).cwiseAbs().maxCoeff(),
            1e-5 * mpc.lqr().K.cwiseAbs().maxCoeff());
}

TEST(MpcFormulation, ShortFirstStageIsOneStepLqrOnThatGrid) {
  const model::VehicleParams v = strongRotors();
  MpcController mpc(v, unconstrained(fastSettings()));
  ASSERT_GT(mpc.step(), mpc.settings().tick);
  const ReferenceTrajectory ref = holdReference(v, Eigen::Vector3d::Zero());
  MpcInput in;
  in.reference = &ref;
  const model::State e = 0.1 * smallOffset();  // small: the thrust bound must stay inactive
  in.x = e;
  const MpcOutput out = mpc.update(in);
  ASSERT_EQ(out.status, Status::Ok);
  // u0 = argmin ½vᵀR0v + ½(A0e + B0v)ᵀP(A0e + B0v), R0 = R·tick/T_d.
  const auto& m0 = mpc.stageModel(0);
  const MatrixXX& P = mpc.lqr().P;
  const MatrixUU R0 = mpc.tuning().weights.r.asDiagonal() * (mpc.settings().tick / mpc.step());
  const MatrixUU S = R0 + m0.B.transpose() * P * m0.B;
  const MatrixUX K = -S.lu().solve(m0.B.transpose() * P * m0.A);
  const model::Input expected = model::hoverInput(v) + K * e;
  const model::Input u = modelInputOf(out.command);
  EXPECT_LT((u - expected).cwiseAbs().maxCoeff(), 1e-5) << u.transpose() << " vs " << expected.transpose();
}

TEST(MpcCommand, TheCollectiveThrustLiftsWhatThePlanHolds) {
  // 3 m to the side: the MPC tilts, and the collective thrust is the plan's vertical thrust F
  // over cos θ·cos φ, so the rotors lift F whatever the tilt.
  const model::VehicleParams v;
  MpcController mpc(v, fastSettings());
  const ReferenceTrajectory ref = holdReference(v, Eigen::Vector3d(3, -2, 0));
  MpcInput in;
  in.reference = &ref;
  const MpcOutput out = mpc.update(in);
  ASSERT_EQ(out.status, Status::Ok);
  const model::Input& u0 = mpc.solution().u[0];
  const double tilt = std::acos(std::cos(out.command.pitch) * std::cos(out.command.roll));
  ASSERT_GT(tilt, 0.2);  // a real lean, or the test tests nothing
  EXPECT_LT(out.command.thrust, v.maxThrust());
  EXPECT_NEAR(out.command.pitch, u0(0), 1e-12);
  EXPECT_NEAR(out.command.roll, u0(1), 1e-12);
  EXPECT_NEAR(modelInputOf(out.command)(2), u0(2), 1e-9);
  EXPECT_GT(out.command.thrust, u0(2) * 1.02);
}

TEST(MpcCommand, AtTheLimitTheThrustAxisTurnsTowardsVerticalInItsOwnAzimuth) {
  // Over tilts up to the largest tilt_max, lifts from the lower bound to the limit and both
  // reserves: the command lifts F where the limit allows it at the plan's tilt; elsewhere it
  // tilts by exactly max(acos(F/F_max), min(tilt, reserve)) in the plan's azimuth and lifts what
  // the limit gives there.
  const double hover = 24.525, f_max = 36.0;
  int limited = 0, reserve_kept = 0, free = 0;
  for (const double tilt_max : {0.5, 1.2}) {
    for (const double reserve : {0.0, 0.3}) {
      MpcLimits l;
      l.tilt_max = tilt_max;
      l.tilt_reserve = reserve;
      for (double th = -1.2; th <= 1.2 + 1e-9; th += 0.2) {
        for (double ph = -1.2; ph <= 1.2 + 1e-9; ph += 0.3) {
          if (std::abs(th) > tilt_max || std::abs(ph) > tilt_max) continue;
          for (const double F : {0.3 * hover, hover, 30.0, 34.0, f_max}) {
            const Command c = commandForInput(model::Input(th, ph, F), l, hover, f_max, 0.7);
            const double tilt = std::acos(std::cos(th) * std::cos(ph));
            const double n_z = std::cos(c.pitch) * std::cos(c.roll);
            const double lift = c.thrust * n_z;
            ASSERT_TRUE(std::isfinite(c.thrust) && std::isfinite(c.pitch) && std::isfinite(c.roll));
            EXPECT_LE(c.thrust, f_max * (1.0 + 1e-12));
            EXPECT_DOUBLE_EQ(c.yaw, 0.7);
            if (F <= f_max * std::cos(tilt)) {
              ++free;
              EXPECT_DOUBLE_EQ(c.pitch, th);
              EXPECT_DOUBLE_EQ(c.roll, ph);
              EXPECT_NEAR(lift, F, 1e-9);
              continue;
            }
            const double allowed = std::max(std::acos(std::min(F / f_max, 1.0)), std::min(tilt, reserve));
            allowed > std::acos(std::min(F / f_max, 1.0)) ? ++reserve_kept : ++limited;
            EXPECT_NEAR(std::acos(n_z), allowed, 1e-9) << th << " " << ph << " " << F;
            EXPECT_NEAR(lift, std::min(F, f_max * std::cos(allowed)), 1e-9);
            const Eigen::Vector3d b0 = model::thrustDirection(ph, th, 0.0), b1 = model::thrustDirection(c.roll, c.pitch, 0.0);
            EXPECT_NEAR(b0.x() * b1.y() - b0.y() * b1.x(), 0.0, 1e-12);  // the same azimuth ...
            EXPECT_GE(b0.x() * b1.x() + b0.y() * b1.y(), 0.0);           // ... not the opposite one
          }
        }
      }
    }
  }
  // Every branch was taken, or the grid tests less than it says.
  EXPECT_GT(free, 50);
  EXPECT_GT(limited, 50);
  EXPECT_GT(reserve_kept, 20);
}

TEST(MpcCommand, NonFiniteInputsGiveALevelHoverOrTheirOwnFiniteParts) {
  const double hover = 24.525, f_max = 36.0, nan = std::numeric_limits<double>::quiet_NaN();
  const MpcLimits l;
  for (const model::Input& u : {model::Input(nan, 0.2, 30.0), model::Input(0.2, nan, 30.0),
                                model::Input(0.2, 0.1, nan), model::Input(INFINITY, -INFINITY, INFINITY)}) {
    const Command c = commandForInput(u, l, hover, f_max, nan);
    EXPECT_TRUE(std::isfinite(c.pitch) && std::isfinite(c.roll) && std::isfinite(c.thrust) && std::isfinite(c.yaw));
    EXPECT_LE(c.thrust, f_max);
    EXPECT_GT(c.thrust, 0.0);
  }
  const Command c = commandForInput(model::Input(0.2, 0.1, nan), l, hover, f_max, 0.0);
  EXPECT_NEAR(c.thrust * std::cos(c.pitch) * std::cos(c.roll), hover, 1e-9);  // NaN lift: hover's
}

TEST(MpcCommand, AtTheRotorsLimitInTheLoopTheTiltGivesWayToLift) {
  // 1 kg on the 2 kg vehicle (29.4 N to hover, 38 N from the rotors), 4 m below and 6 m beside
  // the reference: the plan asks for more lift than the rotors give at its tilt.
  model::VehicleParams v;
  v.payload_mass = 1.0;
  MpcController mpc(v, fastSettings());
  const ReferenceTrajectory ref = holdReference(v, Eigen::Vector3d(6, 3, 4));
  MpcInput in;
  in.reference = &ref;
  const MpcOutput out = mpc.update(in);
  ASSERT_EQ(out.status, Status::Ok);
  const model::Input& u0 = mpc.solution().u[0];
  const double planned_tilt = std::acos(std::cos(u0(0)) * std::cos(u0(1)));
  ASSERT_GT(u0(2), mpc.thrustMax() * std::cos(planned_tilt));  // out of reach at the plan's tilt
  const Command expected = commandForInput(u0, mpc.tuning().limits, v.hoverThrust(), mpc.thrustMax(), out.frame_yaw);
  EXPECT_DOUBLE_EQ(out.command.pitch, expected.pitch);
  EXPECT_DOUBLE_EQ(out.command.roll, expected.roll);
  EXPECT_DOUBLE_EQ(out.command.thrust, expected.thrust);
  EXPECT_LT(std::acos(std::cos(out.command.pitch) * std::cos(out.command.roll)), planned_tilt - 0.05);
  EXPECT_LE(out.command.thrust, v.maxThrust());
}

TEST(MpcLimits, ThrustNeverAboveTheRotorsCapacity) {
  // 1 kg on the 2 kg vehicle: 1.5·M_t·g = 44.1 N, but the four rotors give 38 N.
  model::VehicleParams v;
  v.payload_mass = 1.0;
  MpcController mpc(v, fastSettings());
  for (int k = 0; k < mpc.settings().horizon; ++k) EXPECT_DOUBLE_EQ(mpc.problem().stage[k].bu.upper(0), 38.0);
  // 3 m below the reference the MPC wants all the thrust there is, and no more.
  const ReferenceTrajectory ref = holdReference(v, Eigen::Vector3d(0, 0, 3));
  MpcInput in;
  in.reference = &ref;
  double peak = 0.0;
  for (int i = 0; i < 5; ++i) {
    in.t = 0.01 * i;
    const MpcOutput out = mpc.update(in);
    ASSERT_EQ(out.status, Status::Ok);
    peak = std::max(peak, out.command.thrust);
  }
  EXPECT_NEAR(peak, 38.0, 1e-6);
}

/// Plain pendulum period 2π·sqrt(l/g) [s], written out (not helpers.hpp's pendulumPeriod).
double periodOf(const model::VehicleParams& v) { return 2.0 * M_PI * std::sqrt(v.cable_length / v.gravity); }

// On the thesis's vehicle and on the other one (test_vehicles.hpp): the plant is the nonlinear
// model of that vehicle, the MPC is told the same vehicle; times scale with T_l (2.0 s, 3.0 s).
// A step from rest to a held target 3.7 m away (no plan: the MPC alone) swings the load hard;
// "damped" is the thesis's result for the swing (6.4.2, 6.5.1: damped within two natural
// periods), read as in docs/mpc.md: below 10 % of its peak from 2·T_l after the peak on
// (measured 1.2 % on the thesis's vehicle, 7.2 % on the other one; an MPC told l = 1 m on the
// other vehicle leaves 15.6 %).
TEST(MpcClosedLoop, StepReachesTargetAndDampsSwing) {
  for (const model::VehicleParams& v : {model::VehicleParams{}, test::otherVehicle()}) {
    SCOPED_TRACE(v.cable_length);
    MpcController mpc(v, fastSettings());
    const model::Dynamics plant(v);
    const Eigen::Vector3d target(3.0, -2.0, 1.0);
    const ReferenceTrajectory ref = holdReference(v, target);
    const double tl = periodOf(v);
    model::StateYaw x = model::StateYaw::Zero();
    std::vector<std::pair<double, double>> swing;  // (t, swing)
    const auto s = runLoop(mpc, plant, ref, x, 6.0 * tl, model::StateYaw::Zero(), model::State::Zero(),
                           [&](double t, const model::StateYaw& xs) {
                             swing.emplace_back(t, model::swing(xs(ix::PHI_L), xs(ix::THETA_L)));
                           });
    const auto peak = *std::max_element(swing.begin(), swing.end(),
                                        [](const auto& a, const auto& b) { return a.second < b.second; });
    double late = 0.0;
    for (const auto& [t, sw] : swing)
      if (t >= peak.first + 2.0 * tl) late = std::max(late, sw);
    std::printf("l = %.1f m: swing peak %.3f rad at %.2f s, from 2 T_l later %.4f rad (%.1f %%), final error %.4f m\n",
                v.cable_length, peak.second, peak.first, late, 100.0 * late / peak.second,
                (s.x_end.head<3>() - target).norm());
    EXPECT_EQ(s.nonfinite, 0);
    EXPECT_EQ(s.ok, s.ticks);
    EXPECT_LT((s.x_end.head<3>() - target).norm(), 0.03);
    EXPECT_GT(peak.second, 0.02);        // the step does swing the load ...
    EXPECT_LT(late, 0.1 * peak.second);  // ... and the swing is damped
    EXPECT_LE(s.max_tilt_cmd, 0.5 + 1e-12);
  }
}

// The thesis's result (6.4.2, 6.5.1: a knock on the load damped within two natural periods),
// read as in docs/mpc.md: after an impulse on the load the swing is below 10 % of its peak from
// 2·T_l on (measured 1.9 % on the thesis's vehicle, 7.1 % on the other one; an MPC told
// l = 1 m on the other vehicle leaves 20 %).
TEST(MpcClosedLoop, PayloadImpulseDampedWithinTwoPeriods) {
  for (const model::VehicleParams& v : {model::VehicleParams{}, test::otherVehicle()}) {
    SCOPED_TRACE(v.cable_length);
    MpcController mpc(v, fastSettings());
    const model::Dynamics plant(v);
    const ReferenceTrajectory ref = holdReference(v, Eigen::Vector3d::Zero());
    model::StateYaw x = model::StateYaw::Zero();
    // An impulse on the load: 1.5 m/s and 0.8 m/s at the payload, whatever the cable length.
    x(ix::DTHETA_L) = 1.5 / v.cable_length;
    x(ix::DPHI_L) = -0.8 / v.cable_length;
    const double tl = periodOf(v);
    double after = 0.0;
    const auto s = runLoop(mpc, plant, ref, x, 2.5 * tl, model::StateYaw::Zero(),
                           model::State::Zero(), [&](double t, const model::StateYaw& xs) {
                             if (t >= 2.0 * tl)
                               after = std::max(after, model::swing(xs(ix::PHI_L), xs(ix::THETA_L)));
                           });
    EXPECT_EQ(s.nonfinite, 0);
    // The kick does swing the load: at least half the amplitude |θ̇₀|/ω it would reach with the
    // UAV free, ω = sqrt(M_t·g/(m_uav·l)) (0.49 and 0.30 rad; measured peaks 0.46 and 0.34).
    const double omega = std::sqrt(v.totalMass() * v.gravity / (v.uav_mass * v.cable_length));
    EXPECT_GT(s.swing_peak, 0.5 * std::hypot(x(ix::DTHETA_L), x(ix::DPHI_L)) / omega);
    EXPECT_LT(after, 0.1 * s.swing_peak) << "peak " << s.swing_peak;
    std::printf("l = %.1f m: impulse swing peak %.3f rad, after 2 T_l %.4f rad (%.1f %%)\n", v.cable_length,
                s.swing_peak, after, 100.0 * after / s.swing_peak);
  }
}

TEST(MpcClosedLoop, FreeHeadingTracksInWorldFrame) {
  const model::VehicleParams v;
  MpcController mpc(v, fastSettings());
  const model::Dynamics plant(v);
  const Eigen::Vector3d target(2.0, 1.0, 0.5);
  const double yaw = 2.2;
  const ReferenceTrajectory ref = holdReference(v, target, yaw);
  model::StateYaw x = model::StateYaw::Zero();
  x(ix::PSI) = yaw;  // already at the heading: tilt commands must be read in that frame
  const auto s = runLoop(mpc, plant, ref, x, 10.0, model::StateYaw::Zero(), model::State::Zero(), noop);
  EXPECT_EQ(s.nonfinite, 0);
  EXPECT_LT((s.x_end.head<3>() - target).norm(), 0.03);
  EXPECT_NEAR(s.x_end(ix::PSI), yaw, 1e-3);
  EXPECT_LT(model::swing(s.x_end(ix::PHI_L), s.x_end(ix::THETA_L)), 0.01);
}

TEST(MpcClosedLoop, HeadingChangeWhileHolding) {
  const model::VehicleParams v;
  MpcController mpc(v, fastSettings());
  const model::Dynamics plant(v);
  const Eigen::Vector3d target(0.0, 0.0, 0.0);
  const ReferenceTrajectory ref = holdReference(v, target, -1.3);
  model::StateYaw x = model::StateYaw::Zero();
  x(ix::X) = 1.0;
  const auto s = runLoop(mpc, plant, ref, x, 10.0, model::StateYaw::Zero(), model::State::Zero(), noop);
  EXPECT_EQ(s.nonfinite, 0);
  EXPECT_LT(s.x_end.head<3>().norm(), 0.03);
  EXPECT_NEAR(s.x_end(ix::PSI), -1.3, 1e-3);
}

/// Wind-like force on the UAV: a constant acceleration in x and y (and a pitch-offset-like rate).
model::StateYaw windRate() {
  model::StateYaw d = model::StateYaw::Zero();
  d(ix::VX) = 0.8;   // [m/s²] ≈ 2 N on the 2.5 kg vehicle
  d(ix::VY) = -0.5;
  d(ix::VZ) = -0.3;
  return d;
}

TEST(MpcOffsetFree, DisturbanceInPredictionRemovesSteadyStateError) {
  const model::VehicleParams v;
  const model::Dynamics plant(v);
  const Eigen::Vector3d target(1.0, 1.0, 1.0);
  const ReferenceTrajectory ref = holdReference(v, target, 0.7);
  const model::StateYaw d = windRate();
  model::State d_hat = model::State::Zero();
  // The MPC reads d̂ in its own world-frame convention (same rows).
  d_hat(ix::VX) = d(ix::VX);
  d_hat(ix::VY) = d(ix::VY);
  d_hat(ix::VZ) = d(ix::VZ);
  model::StateYaw x0 = model::StateYaw::Zero();
  x0.head<3>() = target;
  x0(ix::PSI) = 0.7;

  MpcController with(v, fastSettings());
  const auto a = runLoop(with, plant, ref, x0, 10.0, d, d_hat, noop);
  MpcSettings off = fastSettings();
  off.use_disturbance = false;
  MpcController without(v, off);
  const auto b = runLoop(without, plant, ref, x0, 10.0, d, d_hat, noop);
  const double err_with = (a.x_end.head<3>() - target).norm();
  const double err_without = (b.x_end.head<3>() - target).norm();
  EXPECT_LT(err_with, 0.01);
  EXPECT_GT(err_without, 0.05);  // the plain MPC keeps an offset
}

TEST(MpcFallback, NoReferenceOrBadStateGivesFiniteHoverCommand) {
  const model::VehicleParams v;
  MpcController mpc(v, fastSettings());
  MpcInput in;
  MpcOutput out = mpc.update(in);
  EXPECT_EQ(out.status, Status::NotInitialised);
  EXPECT_DOUBLE_EQ(out.command.thrust, v.hoverThrust());
  EXPECT_DOUBLE_EQ(out.command.pitch, 0.0);
  const ReferenceTrajectory ref = holdReference(v, Eigen::Vector3d::Zero());
  in.reference = &ref;
  in.x(ix::VX) = std::numeric_limits<double>::quiet_NaN();
  out = mpc.update(in);
  EXPECT_EQ(out.status, Status::HoverFallback);
  EXPECT_DOUBLE_EQ(out.command.thrust, v.hoverThrust());
  EXPECT_DOUBLE_EQ(out.command.roll, 0.0);
  in.x.setZero();
  in.yaw = std::numeric_limits<double>::infinity();
  out = mpc.update(in);
  EXPECT_EQ(out.status, Status::HoverFallback);
  EXPECT_TRUE(std::isfinite(out.command.yaw));
}

// A swing estimate beyond range on a vehicle heavier than told (f̂_z = −4 N): the fallback holds
// the UAV where it is with the thrust that carries it, and climbs back when it has sunk. At the
// told hover thrust, level, it sank for as long as the fallback lasted (the F450 with 0.87 kg
// told and 1.3 kg true: at 1.3 m/s²).
TEST(MpcFallback, ASwingOutOfRangeHoldsTheHeightOfAHeavierVehicle) {
  const model::VehicleParams v;
  MpcController mpc(v, fastSettings());
  const ReferenceTrajectory ref = holdReference(v, Eigen::Vector3d(0, 0, 5));
  MpcInput in;
  in.reference = &ref;
  in.x(ix::Z) = 5.0;
  in.x(ix::THETA_L) = 1.5;  // beyond the 1.4 rad the MPC trusts
  const double f_z = -4.0;  // [N]
  in.disturbance(ix::VZ) = f_z / v.totalMass();
  MpcOutput out = mpc.update(in);
  EXPECT_EQ(out.status, Status::HoverFallback);
  EXPECT_NEAR(out.command.thrust, v.hoverThrust() - f_z, 1e-9);  // at rest where the hold began
  EXPECT_NEAR(out.command.pitch, 0.0, 1e-9);
  in.t = 0.01;
  in.x(ix::Z) = 4.8;  // sunk 0.2 m: more thrust
  out = mpc.update(in);
  EXPECT_EQ(out.status, Status::HoverFallback);
  EXPECT_GT(out.command.thrust, v.hoverThrust() - f_z + 0.1);
  in.x(ix::Z) = 5.0;
  in.x(ix::VX) = std::numeric_limits<double>::quiet_NaN();  // no usable UAV state: level
  out = mpc.update(in);
  EXPECT_NEAR(out.command.thrust, v.hoverThrust() - f_z, 1e-9);
  EXPECT_DOUBLE_EQ(out.command.pitch, 0.0);
}

TEST(MpcFallback, SolverFailureUsesPreviousPlanThenHover) {
  const model::VehicleParams v;
  MpcSettings s = fastSettings();
  s.fallback_max_age = 0.1;
  MpcController mpc(v, s);
  const ReferenceTrajectory ref = holdReference(v, Eigen::Vector3d(2, 0, 0));
  MpcInput in;
  in.reference = &ref;
  MpcOutput out = mpc.update(in);
  ASSERT_EQ(out.status, Status::Ok);
  const double pitch_ok = out.command.pitch;
  EXPECT_GT(pitch_ok, 0.0);  // pushes toward +x

  qp::OcpQpSettings bad = mpc.solverSettings();
  bad.max_iterations = 1;  // the solve cannot converge any more
  ASSERT_TRUE(mpc.setSolverSettings(bad).empty());
  for (int i = 1; i <= 10; ++i) {
    in.t = 0.01 * i;
    out = mpc.update(in);
    EXPECT_EQ(out.status, Status::SolverFallback) << i;
    EXPECT_EQ(out.solver_status, qp::SolveStatus::MaxIterations);
    EXPECT_TRUE(std::isfinite(out.command.pitch) && std::isfinite(out.command.thrust));
    EXPECT_GT(out.command.pitch, 0.0);  // still the plan's direction
  }
  in.t = 0.2;  // plan older than fallback_max_age
  out = mpc.update(in);
  EXPECT_EQ(out.status, Status::HoverFallback);
  EXPECT_TRUE(std::isfinite(out.command.pitch));
  EXPECT_NEAR(out.command.pitch, 0.0, 1e-9);  // holds where it is (at rest): level
  EXPECT_NEAR(out.command.thrust, v.hoverThrust(), 1e-9);

  // A budget that runs out is a failure as well: on a clock that moves 1 s per reading, 0.5 s
  // are gone after the first iteration, however fast the machine.
  bad.max_iterations = 30;
  bad.time_limit = 0.5;
  bad.clock = [] () noexcept { static double now = 0.0; return now += 1.0; };
  ASSERT_TRUE(mpc.setSolverSettings(bad).empty());
  in.t = 0.21;
  out = mpc.update(in);
  EXPECT_EQ(out.solver_status, qp::SolveStatus::TimeLimit);
  EXPECT_EQ(out.status, Status::HoverFallback);
  // Recovery.
  bad.time_limit = std::numeric_limits<double>::infinity();
  bad.clock = nullptr;
  ASSERT_TRUE(mpc.setSolverSettings(bad).empty());
  in.t = 0.22;
  EXPECT_EQ(mpc.update(in).status, Status::Ok);
}

TEST(MpcTuning, InvalidTuningRejectedWithFieldName) {
  const model::VehicleParams v;
  MpcController mpc(v, fastSettings());
  MpcTuning t = mpc.tuning();
  t.weights.r(iu::PHI_D) = 0.0;
  std::string why;
  EXPECT_FALSE(mpc.setTuning(t, &why));
  EXPECT_NE(why.find("weights.r.phi_d"), std::string::npos) << why;
  t = mpc.tuning();
  t.limits.tilt_max = std::nan("");
  EXPECT_FALSE(mpc.setTuning(t, &why));
  EXPECT_NE(why.find("limits.tilt_max"), std::string::npos) << why;
  t = mpc.tuning();
  t.limits.tilt_reserve = -0.1;
  EXPECT_FALSE(mpc.setTuning(t, &why));
  EXPECT_NE(why.find("limits.tilt_reserve = -0.1 is out of range: must be in [0, 1.2] rad"), std::string::npos) << why;
  MpcSettings s = fastSettings();
  s.horizon = 1;
  try {
    MpcController bad(v, s);
    FAIL() << "horizon 1 accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("horizon = 1 is out of range"), std::string::npos) << e.what();
  }
}

TEST(MpcTuning, RuntimeChangeTakesEffectAtNextTick) {
  const model::VehicleParams v;
  MpcController mpc(v, fastSettings());
  const ReferenceTrajectory ref = holdReference(v, Eigen::Vector3d(10, 0, 0));
  MpcInput in;
  in.reference = &ref;
  const MpcOutput a = mpc.update(in);
  ASSERT_EQ(a.status, Status::Ok);
  EXPECT_GT(a.command.pitch, 0.2);
  MpcTuning t = mpc.tuning();
  t.limits.tilt_max = 0.1;
  t.weights.q(ix::X) = 10.0;
  ASSERT_TRUE(mpc.setTuning(t));
  EXPECT_DOUBLE_EQ(mpc.tuning().limits.tilt_max, 0.5);  // not before the next tick
  in.t = 0.01;
  const MpcOutput b = mpc.update(in);
  ASSERT_EQ(b.status, Status::Ok);
  EXPECT_DOUBLE_EQ(mpc.tuning().limits.tilt_max, 0.1);
  EXPECT_LE(std::abs(b.command.pitch), 0.1 + 1e-12);
  EXPECT_GT(b.command.pitch, 0.05);
}

TEST(MpcTuning, NewWeightsAreWhatTheNextTickSolvesWith) {
  // Only a weight changes (the bounds stay): the next tick must solve with the new Q, as a
  // controller built with that tuning does, not with the matrices its solver loaded before.
  const model::VehicleParams v;
  MpcController mpc(v, fastSettings());
  const ReferenceTrajectory ref = holdReference(v, Eigen::Vector3d(1, 0, 0));
  MpcInput in;
  in.reference = &ref;
  const MpcOutput a = mpc.update(in);
  ASSERT_EQ(a.status, Status::Ok);
  MpcTuning t = mpc.tuning();
  t.weights.q(ix::X) *= 0.01;
  ASSERT_TRUE(mpc.setTuning(t));
  in.t = 0.01;
  const MpcOutput b = mpc.update(in);
  MpcSettings s = fastSettings();
  s.tuning = t;
  MpcController built(v, s);
  const MpcOutput c = built.update(in);
  ASSERT_EQ(b.status, Status::Ok);
  ASSERT_EQ(c.status, Status::Ok);
  EXPECT_NEAR(b.command.pitch, c.command.pitch, 5e-4);  // the KKT tolerance's spread
  EXPECT_GT(std::abs(a.command.pitch - c.command.pitch), 1e-2);
}

/// A 2 m, 1.2 rad move and turn over 6 s (the heading frame turns every tick).
ReferenceTrajectory movingTurningReference(const model::VehicleParams& v) {
  ReferenceTrajectory r = holdReference(v, Eigen::Vector3d::Zero(), 0.0);
  r.dt = 6.0;
  r.x[1].head<3>() = Eigen::Vector3d(2.0, 1.0, 0.5);
  r.yaw[1] = 1.2;
  return r;
}

TEST(MpcWarmStart, SameCommandsAsColdSolvesInFewerIterations) {
  const model::VehicleParams v;
  MpcSettings cold_s = fastSettings(), warm_s = fastSettings();
  cold_s.warm_start = false;
  warm_s.warm_start = true;
  const ReferenceTrajectory ref = movingTurningReference(v);
  // The states of a closed loop flown by the cold-started controller, then both controllers on
  // the same states: every tick's warm start is the last tick's solution moved in time and turned.
  MpcController flown(v, cold_s);
  std::vector<std::pair<double, model::StateYaw>> states = {{0.0, model::StateYaw::Zero()}};
  runLoop(flown, model::Dynamics(v), ref, model::StateYaw::Zero(), 8.0, model::StateYaw::Zero(),
          model::State::Zero(), [&](double t, const model::StateYaw& x) { states.emplace_back(t, x); });
  MpcController cold(v, cold_s), warm(v, warm_s);
  int cold_iterations = 0, warm_iterations = 0;
  double dtilt = 0.0, dthrust = 0.0;
  for (const auto& [t, x] : states) {
    const MpcInput in = test::toMpcInput(x, t, ref);
    const MpcOutput c = cold.update(in), w = warm.update(in);
    ASSERT_EQ(c.status, Status::Ok) << t;
    ASSERT_EQ(w.status, Status::Ok) << t;
    cold_iterations += c.iterations;
    warm_iterations += w.iterations;
    dtilt = std::max({dtilt, std::abs(c.command.pitch - w.command.pitch),
                      std::abs(c.command.roll - w.command.roll)});
    dthrust = std::max(dthrust, std::abs(c.command.thrust - w.command.thrust));
    EXPECT_EQ(c.command.yaw, w.command.yaw);
  }
  std::printf("warm start: %d iterations (cold %d) over %zu ticks; max |d tilt| %.2e rad, "
              "|d thrust| %.2e N\n", warm_iterations, cold_iterations, states.size(), dtilt, dthrust);
  // Both solve the same QP to the 1e-6 KKT tolerance: what is left is that tolerance's spread
  // (measured 4e-5 rad and 9e-4 N, the thrust's weight being 5000x smaller than the tilt's).
  EXPECT_LT(dtilt, 5e-4);
  EXPECT_LT(dthrust, 5e-3);
  EXPECT_LT(2 * warm_iterations, cold_iterations);
}

TEST(MpcAllocation, TickAndTuningAllocateNothing) {
  const model::VehicleParams v;
  MpcSettings s;  // full N = 100 problem
  s.time_limit = std::numeric_limits<double>::infinity();  // a loaded machine must not turn this
                                                           // into a fallback test
  MpcController mpc(v, s);
  const ReferenceTrajectory ref = movingTurningReference(v);  // warm starts moved and turned
  MpcInput in;
  in.reference = &ref;
  in.disturbance(ix::VX) = 0.1;
  MpcTuning t = mpc.tuning();
  t.weights.q(ix::X) = 200.0;
  test::AllocationScope scope;  // from the first tick on: the constructor prepared the solver
  mpc.update(in);
  for (int i = 1; i < 5; ++i) {
    in.t = 0.01 * i;
    if (i == 2) mpc.setTuning(t);
    const MpcOutput out = mpc.update(in);
    EXPECT_EQ(out.status, Status::Ok);
  }
  in.x(0) = std::nan("");
  mpc.update(in);
  EXPECT_EQ(scope.count(), 0u);
}

}  // namespace
}  // namespace slung::control
