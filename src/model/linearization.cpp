#include "slung/model/linearization.hpp"

#include "equations.hpp"

namespace slung::model {
namespace {

template <int NX, int NU>
ModelStatus linearizeImpl(const VehicleParams& p, const Eigen::Matrix<double, NX, 1>& x0,
                          const Eigen::Matrix<double, NU, 1>& u0, bool yaw,
                          ContinuousLinear<NX, NU>& out) {
  if (!x0.allFinite() || !u0.allFinite()) return ModelStatus::NonFinite;
  using D = detail::Dual<NX + NU>;
  D x[NX], u[NU], f[NX];
  for (int i = 0; i < NX; ++i) x[i] = D::variable(x0(i), i);
  for (int j = 0; j < NU; ++j) u[j] = D::variable(u0(j), NX + j);
  const ModelStatus s = detail::rates<D>(p, x, u, yaw, f);
  if (!hasResult(s)) return s;
  ContinuousLinear<NX, NU> lin;
  Eigen::Matrix<double, NX, 1> f0;
  for (int i = 0; i < NX; ++i) {
    f0(i) = f[i].v;
    lin.A.row(i) = f[i].d.template head<NX>().transpose();
    lin.B.row(i) = f[i].d.template tail<NU>().transpose();
  }
  lin.c = f0 - lin.A * x0 - lin.B * u0;
  if (!lin.A.allFinite() || !lin.B.allFinite() || !lin.c.allFinite()) return ModelStatus::NonFinite;
  out = lin;
  return s;
}

}  // namespace

ModelStatus linearize(const Dynamics& model, const State& x0, const Input& u0, LinearModel& out) noexcept {
  return linearizeImpl<ix::N, iu::N>(model.params(), x0, u0, false, out);
}

ModelStatus linearize(const Dynamics& model, const StateYaw& x0, const InputYaw& u0,
                      LinearModelYaw& out) noexcept {
  return linearizeImpl<ix::N_YAW, iu::N_YAW>(model.params(), x0, u0, true, out);
}

namespace {
template <int NX, int NU>
void fillHover(const VehicleParams& p, ContinuousLinear<NX, NU>& m) {
  const double mu = p.uav_mass, ml = p.payload_mass, mt = p.totalMass(), g = p.gravity,
               l = p.cable_length, d = p.payload_drag;
  auto& A = m.A;
  auto& B = m.B;
  A.setZero();
  B.setZero();
  m.c.setZero();
  A(ix::X, ix::VX) = A(ix::Y, ix::VY) = A(ix::Z, ix::VZ) = 1.0;
  A(ix::PHI_L, ix::DPHI_L) = A(ix::THETA_L, ix::DTHETA_L) = 1.0;
  // ẍ = (M_t·g·θ − m_l·g·θ_l)/m_uav
  A(ix::VX, ix::THETA) = mt * g / mu;
  A(ix::VX, ix::THETA_L) = -ml * g / mu;
  // ÿ = (−M_t·g·φ + m_l·g·φ_l)/m_uav
  A(ix::VY, ix::PHI) = -mt * g / mu;
  A(ix::VY, ix::PHI_L) = ml * g / mu;
  // z̈ = (F − M_t·g − d·ż)/M_t
  A(ix::VZ, ix::VZ) = -d / mt;
  B(ix::VZ, iu::F) = 1.0 / mt;
  m.c(ix::VZ) = -g;
  // θ̈_l = M_t·g·(θ − θ_l)/(m_uav·l) + d·ẋ/(m_l·l) − d·θ̇_l/m_l
  A(ix::DTHETA_L, ix::THETA) = mt * g / (mu * l);
  A(ix::DTHETA_L, ix::THETA_L) = -mt * g / (mu * l);
  A(ix::DTHETA_L, ix::VX) = d / (ml * l);
  A(ix::DTHETA_L, ix::DTHETA_L) = -d / ml;
  // φ̈_l = M_t·g·(φ − φ_l)/(m_uav·l) − d·ẏ/(m_l·l) − d·φ̇_l/m_l
  A(ix::DPHI_L, ix::PHI) = mt * g / (mu * l);
  A(ix::DPHI_L, ix::PHI_L) = -mt * g / (mu * l);
  A(ix::DPHI_L, ix::VY) = -d / (ml * l);
  A(ix::DPHI_L, ix::DPHI_L) = -d / ml;
  // Inner loop.
  A(ix::THETA, ix::THETA) = -1.0 / p.pitch.time_constant;
  B(ix::THETA, iu::THETA_D) = p.pitch.gain / p.pitch.time_constant;
  A(ix::PHI, ix::PHI) = -1.0 / p.roll.time_constant;
  B(ix::PHI, iu::PHI_D) = p.roll.gain / p.roll.time_constant;
}
}  // namespace

LinearModel hoverLinearization(const VehicleParams& p) noexcept {
  LinearModel m;
  fillHover(p, m);
  return m;
}

LinearModelYaw hoverLinearizationYaw(const VehicleParams& p) noexcept {
  LinearModelYaw m;
  fillHover(p, m);
  m.A(ix::PSI, ix::PSI) = -1.0 / p.yaw.time_constant;
  m.B(ix::PSI, iu::PSI_D) = p.yaw.gain / p.yaw.time_constant;
  return m;
}

}  // namespace slung::model
