#pragma once
// Small quantities every module needs: payload position and velocity, swing, pendulum period,
// the thesis's MPC step rule, hover input, thrust direction and mechanical energy.
// All noexcept, allocation-free; SI units, world frame W (z up).
#include "slung/model/attitude.hpp"  // thrustDirection
#include "slung/model/state.hpp"
#include "slung/model/vehicle_params.hpp"

#include <Eigen/Core>

namespace slung::model {

/// Unit cable direction from UAV to payload, n = Rx(φ_l)·Ry(θ_l)·(0,0,−1)
/// = (−sin θ_l, sin φ_l·cos θ_l, −cos φ_l·cos θ_l) (docs/conventions.md).
Eigen::Vector3d cableDirection(double phi_l, double theta_l) noexcept;

/// Payload position s_l = s_uav + l·n [m]. Works for State and StateYaw (first 12 entries).
Eigen::Vector3d payloadPosition(const VehicleParams& p, const Eigen::Ref<const Eigen::VectorXd>& x) noexcept;
/// Payload velocity v_l = v_uav + l·(∂n/∂φ_l·φ̇_l + ∂n/∂θ_l·θ̇_l) [m/s].
Eigen::Vector3d payloadVelocity(const VehicleParams& p, const Eigen::Ref<const Eigen::VectorXd>& x) noexcept;

/// Swing amplitude sqrt(φ_l² + θ_l²) [rad] (the measure of the thesis's tables).
double swing(double phi_l, double theta_l) noexcept;
inline double swing(const State& x) noexcept { return swing(x(ix::PHI_L), x(ix::THETA_L)); }

/// Plain pendulum period T_l = 2π·sqrt(l/g) [s] (the thesis's sizing rule; 2.006 s at 1 m).
double pendulumPeriod(const VehicleParams& p) noexcept;
/// Natural swing frequency of the load with the UAV free, ω = sqrt(M_t·g/(m_uav·l)) [rad/s].
double swingFrequency(const VehicleParams& p) noexcept;

/// MPC step rule T_d = clamp(2.5·T_l/N, 20 ms, 150 ms) [s] (thesis 5.3). N ≥ 1.
double mpcStep(const VehicleParams& p, int horizon) noexcept;
inline constexpr double kMpcStepMin = 0.020;  ///< [s]
inline constexpr double kMpcStepMax = 0.150;  ///< [s]

/// Hover input u = (0, 0, M_t·g).
Input hoverInput(const VehicleParams& p) noexcept;
/// Hover input of the yaw variant, u = (0, 0, M_t·g, ψ_d).
InputYaw hoverInputYaw(const VehicleParams& p, double yaw = 0.0) noexcept;

/// Kinetic + gravitational potential energy of UAV and payload [J] (zero at z = 0).
double mechanicalEnergy(const VehicleParams& p, const Eigen::Ref<const Eigen::VectorXd>& x) noexcept;

}  // namespace slung::model
