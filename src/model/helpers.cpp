#include "slung/model/helpers.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace slung::model {

Eigen::Vector3d cableDirection(double phi_l, double theta_l) noexcept {
  return {-std::sin(theta_l), std::sin(phi_l) * std::cos(theta_l),
          -std::cos(phi_l) * std::cos(theta_l)};
}

Eigen::Vector3d payloadPosition(const VehicleParams& p, const Eigen::Ref<const Eigen::VectorXd>& x) noexcept {
  return x.segment<3>(ix::X) + p.cable_length * cableDirection(x(ix::PHI_L), x(ix::THETA_L));
}

Eigen::Vector3d payloadVelocity(const VehicleParams& p, const Eigen::Ref<const Eigen::VectorXd>& x) noexcept {
  const double sp = std::sin(x(ix::PHI_L)), cp = std::cos(x(ix::PHI_L));
  const double st = std::sin(x(ix::THETA_L)), ct = std::cos(x(ix::THETA_L));
  const Eigen::Vector3d n_phi(0.0, cp * ct, sp * ct);
  const Eigen::Vector3d n_theta(-ct, -sp * st, cp * st);
  return x.segment<3>(ix::VX) +
         p.cable_length * (n_phi * x(ix::DPHI_L) + n_theta * x(ix::DTHETA_L));
}

double swing(double phi_l, double theta_l) noexcept { return std::hypot(phi_l, theta_l); }

double pendulumPeriod(const VehicleParams& p) noexcept {
  return 2.0 * std::numbers::pi * std::sqrt(p.cable_length / p.gravity);
}

double swingFrequency(const VehicleParams& p) noexcept {
  return std::sqrt(p.totalMass() * p.gravity / (p.uav_mass * p.cable_length));
}

double mpcStep(const VehicleParams& p, int horizon) noexcept {
  return std::clamp(2.5 * pendulumPeriod(p) / std::max(horizon, 1), kMpcStepMin, kMpcStepMax);
}

Input hoverInput(const VehicleParams& p) noexcept { return {0.0, 0.0, p.hoverThrust()}; }

InputYaw hoverInputYaw(const VehicleParams& p, double yaw) noexcept {
  return {0.0, 0.0, p.hoverThrust(), yaw};
}

double mechanicalEnergy(const VehicleParams& p, const Eigen::Ref<const Eigen::VectorXd>& x) noexcept {
  const Eigen::Vector3d v_l = payloadVelocity(p, x);
  const double z_l = payloadPosition(p, x).z();
  return 0.5 * p.uav_mass * x.segment<3>(ix::VX).squaredNorm() + 0.5 * p.payload_mass * v_l.squaredNorm() +
         p.gravity * (p.uav_mass * x(ix::Z) + p.payload_mass * z_l);
}

}  // namespace slung::model
