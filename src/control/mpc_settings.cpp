#include "slung/control/mpc_settings.hpp"

#include "slung/model/helpers.hpp"

#include <cmath>
#include <sstream>

namespace slung::control {
namespace {

const char* kStateNames[model::ix::N] = {"x", "y", "z", "phi_l", "theta_l", "vx",
                                          "vy", "vz", "dphi_l", "dtheta_l", "theta", "phi"};
const char* kInputNames[model::iu::N] = {"theta_d", "phi_d", "thrust"};

std::string range(const char* field, double v, const char* allowed) {
  std::ostringstream os;
  os << field << " = " << v << " is out of range (allowed: " << allowed << ")";
  return os.str();
}

}  // namespace

std::string checkTuning(const MpcTuning& t) {
  for (int i = 0; i < model::ix::N; ++i) {
    const double v = t.weights.q(i);
    if (!(std::isfinite(v) && v >= 0.0))
      return range((std::string("mpc.weights.q.") + kStateNames[i]).c_str(), v, "finite, >= 0");
  }
  for (int i = 0; i < model::iu::N; ++i) {
    const double v = t.weights.r(i);
    if (!(std::isfinite(v) && v > 0.0))
      return range((std::string("mpc.weights.r.") + kInputNames[i]).c_str(), v, "finite, > 0");
  }
  const auto& w = t.weights;
  if (!(std::isfinite(w.terminal_scale) && w.terminal_scale >= 0.0))
    return range("mpc.weights.terminal_scale", w.terminal_scale, "finite, >= 0");
  const auto& l = t.limits;
  if (!(l.tilt_max > 0.0 && l.tilt_max <= 1.2)) return range("mpc.limits.tilt_max", l.tilt_max, "(0, 1.2] rad");
  if (!(std::isfinite(l.speed_max) && l.speed_max > 0.0))
    return range("mpc.limits.speed_max", l.speed_max, "finite, > 0 m/s");
  if (!(l.thrust_min_ratio >= 0.0 && l.thrust_min_ratio < 1.0))
    return range("mpc.limits.thrust_min_ratio", l.thrust_min_ratio, "[0, 1)");
  if (!(std::isfinite(l.thrust_max_ratio) && l.thrust_max_ratio > 1.0))
    return range("mpc.limits.thrust_max_ratio", l.thrust_max_ratio, "finite, > 1");
  if (!(std::isfinite(l.soft_quadratic) && l.soft_quadratic > 0.0))
    return range("mpc.limits.soft_quadratic", l.soft_quadratic, "finite, > 0");
  if (!(std::isfinite(l.soft_linear) && l.soft_linear >= 0.0))
    return range("mpc.limits.soft_linear", l.soft_linear, "finite, >= 0");
  return {};
}

std::string checkSettings(const MpcSettings& s) {
  if (!(s.horizon >= 2 && s.horizon <= 400)) return range("mpc.horizon", s.horizon, "[2, 400]");
  if (!(s.step == 0.0 || (s.step >= 1e-3 && s.step <= 1.0)))
    return range("mpc.step", s.step, "0 (thesis rule) or [0.001, 1] s");
  if (!(s.tick > 0.0 && s.tick <= 0.1)) return range("mpc.tick", s.tick, "(0, 0.1] s");
  if (!(s.max_iterations >= 1 && s.max_iterations <= 1000))
    return range("mpc.max_iterations", s.max_iterations, "[1, 1000]");
  if (!(s.time_limit > 0.0)) return range("mpc.time_limit", s.time_limit, "> 0 s (inf: none)");
  if (!(std::isfinite(s.tolerance) && s.tolerance > 0.0 && s.tolerance < 1.0))
    return range("mpc.tolerance", s.tolerance, "(0, 1)");
  if (!(std::isfinite(s.fallback_max_age) && s.fallback_max_age >= 0.0 && s.fallback_max_age <= 10.0))
    return range("mpc.fallback_max_age", s.fallback_max_age, "[0, 10] s");
  return checkTuning(s.tuning);
}

double mpcStepFor(const MpcSettings& s, const model::VehicleParams& p) noexcept {
  return s.step > 0.0 ? s.step : model::mpcStep(p, s.horizon);
}

}  // namespace slung::control
