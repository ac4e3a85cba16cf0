#pragma once
// The equations of motion, templated on the scalar (double for evaluation, Dual for exact
// Jacobians). Private to slung_model; the maths is documented in dynamics.hpp.
#include "dual.hpp"
#include "slung/model/dynamics.hpp"
#include "slung/model/state.hpp"
#include "slung/model/vehicle_params.hpp"

#include <cmath>

namespace slung::model::detail {

template <class S>
struct Vec3 {
  S x, y, z;
};
template <class S> Vec3<S> operator+(const Vec3<S>& a, const Vec3<S>& b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
template <class S> Vec3<S> operator-(const Vec3<S>& a, const Vec3<S>& b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
template <class S, class T> Vec3<S> operator*(const T& k, const Vec3<S>& a) { return {k * a.x, k * a.y, k * a.z}; }
template <class S> S dot(const Vec3<S>& a, const Vec3<S>& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }

/// Fills xdot[0..11] (and xdot[12] if `yaw`) from x[0..11(12)] and u[0..2(3)].
/// ψ = 0 when !yaw. Returns Ok/NearSingular/Singular from cos θ_l (value part); finiteness is
/// checked by the caller.
template <class S>
ModelStatus rates(const VehicleParams& p, const S* x, const S* u, bool yaw, S* xdot) {
  using std::cos;
  using std::sin;
  const double m = p.uav_mass, ml = p.payload_mass, mt = m + ml, l = p.cable_length,
               g = p.gravity, d = p.payload_drag;

  const S sp = sin(x[ix::PHI_L]), cp = cos(x[ix::PHI_L]);
  const S st = sin(x[ix::THETA_L]), ct = cos(x[ix::THETA_L]);
  const double ct_value = std::abs(value(ct));
  if (ct_value < kSingularCos) return ModelStatus::Singular;

  const S& dphi = x[ix::DPHI_L];
  const S& dtheta = x[ix::DTHETA_L];
  // Cable direction n and its partial derivatives (s_l = s_uav + l·n).
  const Vec3<S> n{-st, sp * ct, -cp * ct};
  const Vec3<S> n_phi{S(0.0), cp * ct, sp * ct};
  const Vec3<S> n_theta{-ct, -sp * st, cp * st};
  const Vec3<S> n_phiphi{S(0.0), -sp * ct, cp * ct};
  const Vec3<S> n_phitheta{S(0.0), -cp * st, -sp * st};
  const Vec3<S> n_thetatheta{st, -sp * ct, cp * ct};

  const Vec3<S> v{x[ix::VX], x[ix::VY], x[ix::VZ]};
  const Vec3<S> v_l = v + l * (dphi * n_phi + dtheta * n_theta);
  // J̇_l·q̇: the load's acceleration relative to the UAV at zero angular acceleration.
  const Vec3<S> h = l * ((dphi * dphi) * n_phiphi + (2.0 * dphi * dtheta) * n_phitheta +
                         (dtheta * dtheta) * n_thetatheta);

  // Thrust along body z, R = Rz(ψ)Ry(θ)Rx(φ).
  const S sr = sin(x[ix::PHI]), cr = cos(x[ix::PHI]);
  const S sq = sin(x[ix::THETA]), cq = cos(x[ix::THETA]);
  S sy(0.0), cy(1.0);
  if (yaw) {
    sy = sin(x[ix::PSI]);
    cy = cos(x[ix::PSI]);
  }
  const S& thrust = u[iu::F];
  const Vec3<S> b{cy * sq * cr + sy * sr, sy * sq * cr - cy * sr, cq * cr};
  const Vec3<S> f = thrust * b - Vec3<S>{S(0.0), S(0.0), S(m * g)};  // on the UAV
  // Load: specific force minus the centripetal term, g_l = (−m_l·g·e_z − d·v_l)/m_l − h.
  const Vec3<S> g_l = Vec3<S>{S(0.0), S(0.0), S(-g)} - (d / ml) * v_l - h;

  // Translational rows with the load rows eliminated (cable tension along n).
  const S tension_term = (ml / mt) * (m * dot(n, g_l) - dot(n, f));
  const Vec3<S> a = (1.0 / m) * (f + tension_term * n);
  const Vec3<S> rel = g_l - a;

  xdot[ix::X] = x[ix::VX];
  xdot[ix::Y] = x[ix::VY];
  xdot[ix::Z] = x[ix::VZ];
  xdot[ix::PHI_L] = dphi;
  xdot[ix::THETA_L] = dtheta;
  xdot[ix::VX] = a.x;
  xdot[ix::VY] = a.y;
  xdot[ix::VZ] = a.z;
  // Load rows: m_l·(n_φ·a + l·cos²θ_l·φ̈_l + n_φ·h) = n_φ·f_l, and likewise for θ_l (|n_θ| = 1).
  xdot[ix::DPHI_L] = dot(n_phi, rel) / (l * ct * ct);
  xdot[ix::DTHETA_L] = dot(n_theta, rel) / l;
  xdot[ix::THETA] = (p.pitch.gain * u[iu::THETA_D] - x[ix::THETA]) / p.pitch.time_constant;
  xdot[ix::PHI] = (p.roll.gain * u[iu::PHI_D] - x[ix::PHI]) / p.roll.time_constant;
  if (yaw) xdot[ix::PSI] = (p.yaw.gain * u[iu::PSI_D] - x[ix::PSI]) / p.yaw.time_constant;

  return ct_value < kNearSingularCos ? ModelStatus::NearSingular : ModelStatus::Ok;
}

}  // namespace slung::model::detail
