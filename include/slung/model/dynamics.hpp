#pragma once
// Nonlinear model of a multirotor with a payload on a rigid cable (thesis ch. 2, eq. 2.19–2.26,
// drag as in docs/model.md; frames and signs: docs/conventions.md):
//
//   M(q)·q̈ + (C(q,q̇) + D(q))·q̇ + g(q) = f_ext,   q = [x, y, z, φ_l, θ_l]
//   θ̇ = (K_θ·θ_d − θ)/T_θ,  φ̇ = (K_φ·φ_d − φ)/T_φ  (first-order inner loop, thesis 2.21)
//   [ψ̇ = (K_ψ·ψ_d − ψ)/T_ψ in the yaw variant; ψ ≡ 0 in the 12-state model]
//
// with the payload at s_l = s_uav + l·n, n = Rx(φ_l)·Ry(θ_l)·(0,0,−1), thrust f = F·R·e_z,
// R = Rz(ψ)Ry(θ)Rx(φ), drag as the generalised force J_lᵀ(−d·v_l), J_l = ∂s_l/∂q.
// For point masses the Lagrange equations are Σ m_i J_iᵀ(J_i q̈ + J̇_i q̇) = Σ J_iᵀ f_i, which is
// how they are evaluated: M is never formed or inverted. Eliminating q̈_l in closed form gives
//   s̈_uav = (1/m_uav)·[f + (m_l/M_t)·n·(m_uav·n·g_l − n·f)],  g_l = f_l/m_l − (centripetal)
// (cable tension along n), then θ̈_l and φ̈_l from the load rows. Only φ̈_l divides by cos θ_l:
// M(q) is singular at θ_l = ±π/2 (a coordinate singularity, not a physical one), reported
// through ModelStatus.
//
// Allocation-free and noexcept after construction; all sizes fixed.
#include "slung/model/state.hpp"
#include "slung/model/vehicle_params.hpp"

#include <cstdint>
#include <string_view>

namespace slung::model {

/// Outcome of a model evaluation. Only Ok and NearSingular produce a result.
enum class ModelStatus : std::uint8_t {
  Ok,            ///< result valid
  NearSingular,  ///< result valid but |cos θ_l| < kNearSingularCos: ill-conditioned, leave this region
  Singular,      ///< |cos θ_l| < kSingularCos: no result computed, output left unchanged
  NonFinite,     ///< NaN/inf in the state, the input or the result: output left unchanged
};

/// Readable name, e.g. "near_singular".
std::string_view toString(ModelStatus s) noexcept;

/// True for the statuses that come with a valid result.
constexpr bool hasResult(ModelStatus s) noexcept {
  return s == ModelStatus::Ok || s == ModelStatus::NearSingular;
}

/// The worse of two statuses (Ok < NearSingular < Singular < NonFinite).
constexpr ModelStatus worst(ModelStatus a, ModelStatus b) noexcept { return a > b ? a : b; }

/// |cos θ_l| below which results are flagged NearSingular (|θ_l| > 80°).
inline constexpr double kNearSingularCos = 0.17364817766693041;  // cos(80°)
/// |cos θ_l| below which nothing is computed (|θ_l| within ≈ 0.006° of 90°).
inline constexpr double kSingularCos = 1e-4;

/// The nonlinear model for one vehicle. Parameters are validated once, at construction.
class Dynamics {
 public:
  /// Throws ValidationError (validation.hpp) when `p` is out of range.
  explicit Dynamics(const VehicleParams& p);

  const VehicleParams& params() const noexcept { return p_; }

  /// ẋ = f(x, u) for the 12-state model (ψ ≡ 0). On failure `xdot` is left unchanged.
  ModelStatus derivative(const State& x, const Input& u, State& xdot) const noexcept;
  /// ẋ = f(x, u) for the 13-state yaw variant.
  ModelStatus derivative(const StateYaw& x, const InputYaw& u, StateYaw& xdot) const noexcept;

  /// One classical RK4 step of length dt [s] with u held constant (zero-order hold), in place.
  /// Returns the worst status of the four stages; on failure (or dt not finite and > 0) `x` is
  /// left unchanged.
  ModelStatus step(State& x, const Input& u, double dt) const noexcept;
  ModelStatus step(StateYaw& x, const InputYaw& u, double dt) const noexcept;

 private:
  VehicleParams p_;
};

}  // namespace slung::model
