#pragma once
// State and input layout shared by every module (docs/conventions.md). SI units.
#include <Eigen/Core>

#include <array>

namespace slung::model {

/// Controller state x = [x, y, z, φ_l, θ_l, ẋ, ẏ, ż, φ̇_l, θ̇_l, θ, φ]:
/// UAV position [m] in the world frame W (z up), payload cable angles [rad], their rates,
/// UAV pitch θ and roll φ [rad]. The yaw variant appends ψ [rad] at index PSI.
namespace ix {
enum : int { X = 0, Y, Z, PHI_L, THETA_L, VX, VY, VZ, DPHI_L, DTHETA_L, THETA, PHI, N };
inline constexpr int PSI = N;    ///< yaw, only in the yaw variant
inline constexpr int N_YAW = N + 1;
}  // namespace ix

/// Input u = [θ_d, φ_d, F]: desired pitch and roll [rad] and absolute collective thrust [N].
/// The yaw variant appends the desired yaw ψ_d [rad].
namespace iu {
enum : int { THETA_D = 0, PHI_D, F, N };
inline constexpr int PSI_D = N;
inline constexpr int N_YAW = N + 1;
}  // namespace iu

/// Measurement y = [x, y, z, θ, φ] (+ ψ in the yaw variant).
namespace iy {
enum : int { X = 0, Y, Z, THETA, PHI, N };
inline constexpr int PSI = N;
inline constexpr int N_YAW = N + 1;
}  // namespace iy

/// Names of the state and input entries in the order above: the keys of the YAML files'
/// state- and input-ordered weights and the field names of their validation messages.
inline constexpr std::array<const char*, ix::N> kStateNames = {
    "x", "y", "z", "phi_l", "theta_l", "vx", "vy", "vz", "dphi_l", "dtheta_l", "theta", "phi"};
inline constexpr std::array<const char*, iu::N> kInputNames = {"theta_d", "phi_d", "thrust"};

using State = Eigen::Matrix<double, ix::N, 1>;
using Input = Eigen::Matrix<double, iu::N, 1>;
using StateYaw = Eigen::Matrix<double, ix::N_YAW, 1>;
using InputYaw = Eigen::Matrix<double, iu::N_YAW, 1>;

}  // namespace slung::model
