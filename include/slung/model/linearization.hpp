#pragma once
// Continuous-time affine models ẋ ≈ A·x + B·u + c of the nonlinear model (dynamics.hpp).
//
// The input is the ABSOLUTE input (u = [θ_d, φ_d, F] with F the collective thrust [N]), never a
// deviation: linearising f at (x₀, u₀) gives ẋ ≈ f(x₀,u₀) + A(x−x₀) + B(u−u₀), stored as
// c = f(x₀,u₀) − A·x₀ − B·u₀. At hover c carries gravity: c[VZ] = −g, so that F = M_t·g
// gives ż̈ = 0 (thesis 2.28–2.29 drop it; docs/conventions.md requires it).
#include "slung/model/dynamics.hpp"
#include "slung/model/state.hpp"

#include <Eigen/Core>

namespace slung::model {

/// ẋ = A·x + B·u + c, NX states, NU inputs (absolute coordinates).
template <int NX, int NU>
struct ContinuousLinear {
  Eigen::Matrix<double, NX, NX> A = Eigen::Matrix<double, NX, NX>::Zero();
  Eigen::Matrix<double, NX, NU> B = Eigen::Matrix<double, NX, NU>::Zero();
  Eigen::Matrix<double, NX, 1> c = Eigen::Matrix<double, NX, 1>::Zero();
};
using LinearModel = ContinuousLinear<ix::N, iu::N>;           ///< 12 states, 3 inputs
using LinearModelYaw = ContinuousLinear<ix::N_YAW, iu::N_YAW>;  ///< 13 states, 4 inputs

/// Exact Jacobians A = ∂f/∂x, B = ∂f/∂u at (x₀, u₀) (forward-mode automatic differentiation of
/// the same code as Dynamics::derivative, so exact to rounding) and the affine term c.
/// Allocation-free, noexcept. On a status without result, `out` is left unchanged.
ModelStatus linearize(const Dynamics& model, const State& x0, const Input& u0, LinearModel& out) noexcept;
ModelStatus linearize(const Dynamics& model, const StateYaw& x0, const InputYaw& u0,
                      LinearModelYaw& out) noexcept;

/// Analytic hover linearisation (φ_l = θ_l = 0, velocities 0, θ = φ = ψ = 0, F = M_t·g), the
/// reference equations of docs/conventions.md:
///   ẍ = (M_t·g·θ − m_l·g·θ_l)/m_uav,   ÿ = (−M_t·g·φ + m_l·g·φ_l)/m_uav,
///   z̈ = (F − M_t·g − d·ż)/M_t,
///   θ̈_l = M_t·g·(θ − θ_l)/(m_uav·l) + d·ẋ/(m_l·l) − d·θ̇_l/m_l,
///   φ̈_l = M_t·g·(φ − φ_l)/(m_uav·l) − d·ẏ/(m_l·l) − d·φ̇_l/m_l,
///   θ̇ = (K_θ·θ_d − θ)/T_θ,  φ̇ = (K_φ·φ_d − φ)/T_φ,
/// so c = −g at VZ. `p` must be valid (see validation.hpp).
LinearModel hoverLinearization(const VehicleParams& p) noexcept;
/// Same for the yaw variant at ψ = 0: adds ψ̇ = (K_ψ·ψ_d − ψ)/T_ψ (decoupled at ψ = 0).
LinearModelYaw hoverLinearizationYaw(const VehicleParams& p) noexcept;

}  // namespace slung::model
