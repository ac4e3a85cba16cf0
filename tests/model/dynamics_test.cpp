// The nonlinear model: equilibrium, energy, swing frequency, Newton's law on both bodies,
// yaw variant, and the singularity/NaN reporting.
#include "slung/model/dynamics.hpp"
#include "slung/model/helpers.hpp"
#include "test_vehicles.hpp"

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <utility>
#include <vector>

namespace slung::model {
namespace {

VehicleParams f450() { return VehicleParams{}; }

TEST(Dynamics, HoverIsAnEquilibrium) {
  VehicleParams p = f450();
  p.payload_drag = 0.3;
  const Dynamics model(p);
  State x = State::Zero();
  x.head<3>() << 3.0, -2.0, 10.0;  // position is irrelevant
  State xdot = State::Constant(1.0);
  ASSERT_EQ(model.derivative(x, hoverInput(p), xdot), ModelStatus::Ok);
  EXPECT_LT(xdot.norm(), 1e-12);

  // Yaw variant at any heading (ψ_d = ψ with K_ψ = 1).
  StateYaw xy = StateYaw::Zero();
  xy(ix::PSI) = 1.2;
  StateYaw xydot;
  ASSERT_EQ(model.derivative(xy, hoverInputYaw(p, 1.2), xydot), ModelStatus::Ok);
  EXPECT_LT(xydot.norm(), 1e-12);
}

TEST(Dynamics, TiltedHoverIsNot) {
  const Dynamics model(f450());
  State x = State::Zero();
  x(ix::THETA) = 0.1;
  State xdot;
  ASSERT_EQ(model.derivative(x, Input(0.1, 0.0, 2.5 * 9.81), xdot), ModelStatus::Ok);
  EXPECT_GT(xdot(ix::VX), 0.0);        // pitch pushes +x
  EXPECT_GT(xdot(ix::DTHETA_L), 0.0);  // the load lags behind: θ_l grows
}

// The geometry written out here rather than taken from helpers.hpp, so that the checks below do
// not share a wrong factor with the model: n = Rx(φ_l)·Ry(θ_l)·(0,0,−1), the payload at
// s + l·n, its velocity v + l·(∂n/∂φ_l·φ̇_l + ∂n/∂θ_l·θ̇_l), thrust along Ry(θ)·Rx(φ)·e_z.
Eigen::Vector3d cableDir(double phi_l, double theta_l) {
  return {-std::sin(theta_l), std::sin(phi_l) * std::cos(theta_l), -std::cos(phi_l) * std::cos(theta_l)};
}
Eigen::Vector3d loadVelocity(const VehicleParams& p, const State& x) {
  const double f = x(ix::PHI_L), t = x(ix::THETA_L);
  const Eigen::Vector3d dn_dphi(0.0, std::cos(f) * std::cos(t), std::sin(f) * std::cos(t));
  const Eigen::Vector3d dn_dtheta(-std::cos(t), -std::sin(f) * std::sin(t), std::cos(f) * std::sin(t));
  return x.segment<3>(ix::VX) + p.cable_length * (dn_dphi * x(ix::DPHI_L) + dn_dtheta * x(ix::DTHETA_L));
}
Eigen::Vector3d thrustDir(double roll, double pitch) {
  return {std::sin(pitch) * std::cos(roll), -std::sin(roll), std::cos(pitch) * std::cos(roll)};
}
/// ½·m_uav·|v|² + ½·m_l·|v_l|² + g·(m_uav·z + m_l·z_l) [J].
double energyOf(const VehicleParams& p, const State& x) {
  const Eigen::Vector3d v_l = loadVelocity(p, x);
  const double z_l = x(ix::Z) + p.cable_length * cableDir(x(ix::PHI_L), x(ix::THETA_L)).z();
  return 0.5 * p.uav_mass * x.segment<3>(ix::VX).squaredNorm() + 0.5 * p.payload_mass * v_l.squaredNorm() +
         p.gravity * (p.uav_mass * x(ix::Z) + p.payload_mass * z_l);
}

// Newton on each body, independently of the Lagrangian form: the total force accelerates the
// two masses, and the load's net non-cable force minus m_l·a_l lies along the cable. On the
// thesis's vehicle and on the other one (at l = 1 m a wrong factor of l would not show).
TEST(Dynamics, SatisfiesNewtonOnBothBodies) {
  VehicleParams other = test::otherVehicle();
  other.payload_drag = 0.25;
  VehicleParams thesis = f450();
  thesis.payload_drag = 0.4;
  for (const VehicleParams& p : {thesis, other}) {
    SCOPED_TRACE(p.cable_length);
    const Dynamics model(p);
    State x;
    x << 0.2, -0.1, 2.0, 0.35, -0.6, 0.8, -0.5, 0.3, 1.3, -0.7, 0.15, -0.1;
    const Input u(0.1, -0.05, 27.0);
    State xdot;
    ASSERT_EQ(model.derivative(x, u, xdot), ModelStatus::Ok);
    // Load acceleration by a central difference of its velocity along the exact derivative.
    const double h = 1e-6;
    const State xp = x + h * xdot, xm = x - h * xdot;
    const Eigen::Vector3d a_l = (loadVelocity(p, xp) - loadVelocity(p, xm)) / (2 * h);
    const Eigen::Vector3d a = xdot.segment<3>(ix::VX);
    const Eigen::Vector3d gvec(0, 0, -p.gravity);
    const Eigen::Vector3d drag = -p.payload_drag * loadVelocity(p, x);
    const Eigen::Vector3d thrust = u(iu::F) * thrustDir(x(ix::PHI), x(ix::THETA));
    const Eigen::Vector3d total =
        p.uav_mass * a + p.payload_mass * a_l - (thrust + (p.uav_mass + p.payload_mass) * gvec + drag);
    EXPECT_LT(total.norm(), 1e-6);
    const Eigen::Vector3d cable_force = p.payload_mass * (a_l - gvec) - drag;
    const Eigen::Vector3d n = cableDir(x(ix::PHI_L), x(ix::THETA_L));
    EXPECT_LT(cable_force.cross(n).norm(), 1e-6);
    EXPECT_LT(cable_force.dot(n), 0.0);  // a cable pulls the load towards the UAV
    // The cable is rigid: the load's acceleration relative to the UAV has no radial component
    // beyond the centripetal one, (a_l − a)·n = −|v_l − v|²/l.
    const Eigen::Vector3d v_rel = loadVelocity(p, x) - x.segment<3>(ix::VX);
    EXPECT_NEAR((a_l - a).dot(n), -v_rel.squaredNorm() / p.cable_length, 1e-5);
  }
}

// With d = 0 and thrust 0 the system free-falls and tumbles; with a constant thrust vector the
// thrust is a conservative force too (potential −F·b·s_uav). RK4 at 1 ms over 20 s: the energy
// drift of a 4th-order method is ~ (ω·dt)⁴ per period, far below the 1e-7 J tolerance. The
// energy is this file's own energyOf(), checked against helpers.hpp's mechanicalEnergy().
TEST(Dynamics, EnergyIsConservedWithoutDrag) {
  for (const VehicleParams& p : {f450(), test::otherVehicle()}) {
    SCOPED_TRACE(p.cable_length);
    const Dynamics model(p);
    const double dt = 1e-3;
    {  // free fall, thrust 0, load spinning
      State x = State::Zero();
      x(ix::THETA_L) = 0.5;
      x(ix::DPHI_L) = 1.0;
      x(ix::DTHETA_L) = -0.5;
      const Input u(0.0, 0.0, 0.0);
      EXPECT_NEAR(mechanicalEnergy(p, x), energyOf(p, x), 1e-12);
      const double e0 = energyOf(p, x);
      double drift = 0.0;
      for (int k = 0; k < 5000; ++k) {
        ASSERT_TRUE(hasResult(model.step(x, u, dt)));
        drift = std::max(drift, std::abs(energyOf(p, x) - e0));
      }
      std::printf("l = %.1f m, free fall 5 s: max |ΔE| = %.3e J\n", p.cable_length, drift);
      EXPECT_LT(drift, 1e-7);
    }
    {  // hover thrust, UAV level, load swinging at 0.6 rad for ~11 swings (1 m)
      State x = State::Zero();
      x(ix::THETA_L) = 0.6;
      x(ix::PHI_L) = -0.3;
      const Input u = hoverInput(p);
      const Eigen::Vector3d thrust = u(iu::F) * thrustDir(0.0, 0.0);
      auto energy = [&](const State& s) { return energyOf(p, s) - thrust.dot(s.head<3>()); };
      EXPECT_NEAR(mechanicalEnergy(p, x), energyOf(p, x), 1e-12);
      const double e0 = energy(x);
      double drift = 0.0;
      for (int k = 0; k < 20000; ++k) {
        ASSERT_TRUE(hasResult(model.step(x, u, dt)));
        drift = std::max(drift, std::abs(energy(x) - e0));
      }
      std::printf("l = %.1f m, swinging 20 s: max |ΔE| = %.3e J (swing energy %.3f J)\n", p.cable_length,
                  drift, p.payload_mass * p.gravity * p.cable_length * (1 - std::cos(0.6) * std::cos(0.3)));
      EXPECT_LT(drift, 1e-7);
    }
  }
}

// Small swing with the UAV free and level: the linearised load equation of
// HoverLinearization's derivation, θ̈_l = −M_t·g/(m_uav·l)·θ_l, gives ω² = M_t·g/(m_uav·l):
// 3.5018 rad/s on the thesis's vehicle (24.525/2), 2.5045 rad/s on the other one
// (24.525/(1.7·2.3)), worked out by hand.
TEST(Dynamics, SmallSwingFrequencyMatchesTheory) {
  const std::pair<VehicleParams, double> cases[] = {{f450(), 3.5017852589786},
                                                    {test::otherVehicle(), 2.5044717040973}};
  for (const auto& [p, expected] : cases) {
    SCOPED_TRACE(p.cable_length);
    const Dynamics model(p);
    State x = State::Zero();
    x(ix::THETA_L) = 0.01;
    const double dt = 1e-3;
    std::vector<double> crossings;  // downward zero crossings of θ_l, linearly interpolated
    double t = 0.0;
    while (crossings.size() < 6 && t < 30.0) {
      const double before = x(ix::THETA_L);
      ASSERT_EQ(model.step(x, hoverInput(p), dt), ModelStatus::Ok);
      t += dt;
      if (before > 0.0 && x(ix::THETA_L) <= 0.0) {
        crossings.push_back(t - dt * x(ix::THETA_L) / (x(ix::THETA_L) - before));
      }
    }
    ASSERT_EQ(crossings.size(), 6u);
    const double period = (crossings.back() - crossings.front()) / 5.0;
    const double omega = 2 * M_PI / period;
    std::printf("small-swing ω at l = %.1f m: measured %.5f rad/s, expected %.5f, swingFrequency %.5f\n",
                p.cable_length, omega, expected, swingFrequency(p));
    // Amplitude 0.01 rad: the nonlinear period shift is ~θ²/16 ≈ 6e-6; interpolation error ~dt².
    EXPECT_NEAR(omega, expected, 1e-4 * expected);
    EXPECT_NEAR(swingFrequency(p), expected, 1e-12);
  }
}

TEST(Dynamics, YawVariantAgreesAndRotates) {
  const VehicleParams p = f450();
  const Dynamics model(p);
  State x;
  x << 0.2, -0.1, 2.0, 0.35, -0.6, 0.8, -0.5, 0.3, 1.3, -0.7, 0.15, -0.1;
  const Input u(0.1, -0.05, 27.0);
  State xdot;
  ASSERT_EQ(model.derivative(x, u, xdot), ModelStatus::Ok);
  StateYaw xy;
  xy << x, 0.0;
  StateYaw xydot;
  ASSERT_EQ(model.derivative(xy, InputYaw(u(0), u(1), u(2), 0.0), xydot), ModelStatus::Ok);
  EXPECT_LT((xydot.head<ix::N>() - xdot).norm(), 1e-12);
  EXPECT_DOUBLE_EQ(xydot(ix::PSI), 0.0);
  // At ψ = 90° a positive pitch pushes +y.
  StateYaw level = StateYaw::Zero();
  level(ix::THETA) = 0.1;
  level(ix::PSI) = M_PI / 2;
  ASSERT_EQ(model.derivative(level, InputYaw(0.1, 0.0, 24.525, M_PI / 2), xydot), ModelStatus::Ok);
  EXPECT_NEAR(xydot(ix::VX), 0.0, 1e-12);
  EXPECT_GT(xydot(ix::VY), 0.0);
  EXPECT_NEAR(xydot(ix::PSI), 0.0, 1e-12);
}

TEST(Dynamics, ReportsSingularityAndNonFiniteInsteadOfGarbage) {
  const Dynamics model(f450());
  const Input u = hoverInput(model.params());
  State x = State::Zero();
  const State sentinel = State::Constant(42.0);
  State xdot = sentinel;

  x(ix::THETA_L) = M_PI / 2;
  EXPECT_EQ(model.derivative(x, u, xdot), ModelStatus::Singular);
  EXPECT_EQ(xdot, sentinel);

  x(ix::THETA_L) = -85.0 * M_PI / 180.0;
  EXPECT_EQ(model.derivative(x, u, xdot), ModelStatus::NearSingular);
  EXPECT_TRUE(xdot.allFinite());

  x(ix::THETA_L) = 0.0;
  x(ix::VX) = std::numeric_limits<double>::quiet_NaN();
  xdot = sentinel;
  EXPECT_EQ(model.derivative(x, u, xdot), ModelStatus::NonFinite);
  EXPECT_EQ(xdot, sentinel);

  // RK4 leaves the state unchanged when a stage fails.
  State y = State::Zero();
  y(ix::THETA_L) = M_PI / 2;
  const State y0 = y;
  EXPECT_EQ(model.step(y, u, 0.01), ModelStatus::Singular);
  EXPECT_EQ(y, y0);
  EXPECT_EQ(model.step(y, u, -1.0), ModelStatus::NonFinite);
  EXPECT_EQ(toString(ModelStatus::NearSingular), "near_singular");
}

}  // namespace
}  // namespace slung::model
