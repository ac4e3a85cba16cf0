#include "slung/model/dynamics.hpp"

#include "equations.hpp"
#include "slung/model/validation.hpp"

#include <cmath>

namespace slung::model {

std::string_view toString(ModelStatus s) noexcept {
  switch (s) {
    case ModelStatus::Ok: return "ok";
    case ModelStatus::NearSingular: return "near_singular";
    case ModelStatus::Singular: return "singular";
    case ModelStatus::NonFinite: return "non_finite";
  }
  return "unknown";
}

Dynamics::Dynamics(const VehicleParams& p) : p_(p) { requireValid(p_); }

namespace {

template <class X, class U>
ModelStatus evaluate(const VehicleParams& p, const X& x, const U& u, bool yaw, X& xdot) {
  if (!x.allFinite() || !u.allFinite()) return ModelStatus::NonFinite;
  X out;
  const ModelStatus s = detail::rates<double>(p, x.data(), u.data(), yaw, out.data());
  if (!hasResult(s)) return s;
  if (!out.allFinite()) return ModelStatus::NonFinite;
  xdot = out;
  return s;
}

template <class X, class U, class F>
ModelStatus rk4(X& x, const U& u, double dt, F&& f) {
  if (!(std::isfinite(dt) && dt > 0.0)) return ModelStatus::NonFinite;
  X k1, k2, k3, k4;
  ModelStatus s = f(x, u, k1);
  if (!hasResult(s)) return s;
  s = worst(s, f(X(x + 0.5 * dt * k1), u, k2));
  if (!hasResult(s)) return s;
  s = worst(s, f(X(x + 0.5 * dt * k2), u, k3));
  if (!hasResult(s)) return s;
  s = worst(s, f(X(x + dt * k3), u, k4));
  if (!hasResult(s)) return s;
  const X next = x + (dt / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
  if (!next.allFinite()) return ModelStatus::NonFinite;
  x = next;
  return s;
}

}  // namespace

ModelStatus Dynamics::derivative(const State& x, const Input& u, State& xdot) const noexcept {
  return evaluate(p_, x, u, false, xdot);
}

ModelStatus Dynamics::derivative(const StateYaw& x, const InputYaw& u, StateYaw& xdot) const noexcept {
  return evaluate(p_, x, u, true, xdot);
}

ModelStatus Dynamics::step(State& x, const Input& u, double dt) const noexcept {
  return rk4(x, u, dt, [this](const State& xs, const Input& us, State& k) { return derivative(xs, us, k); });
}

ModelStatus Dynamics::step(StateYaw& x, const InputYaw& u, double dt) const noexcept {
  return rk4(x, u, dt,
             [this](const StateYaw& xs, const InputYaw& us, StateYaw& k) { return derivative(xs, us, k); });
}

}  // namespace slung::model
