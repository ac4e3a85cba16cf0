#include "slung/control/mpc_settings.hpp"

#include "slung/model/helpers.hpp"


namespace slung::control {

FieldErrors validate(const MpcTuning& t) {
  FieldChecker c;
  const auto& w = t.weights;
  c.eachNonNegative("weights.q", w.q, model::kStateNames);
  c.eachPositive("weights.r", w.r, model::kInputNames);
  c.nonNegative("weights.terminal_scale", w.terminal_scale);
  const auto& l = t.limits;
  c.check("limits.tilt_max", l.tilt_max, l.tilt_max > 0.0 && l.tilt_max <= 1.2, "in (0, 1.2]", "rad");
  c.positive("limits.speed_max", l.speed_max, "m/s");
  c.check("limits.thrust_min_ratio", l.thrust_min_ratio,
          l.thrust_min_ratio >= 0.0 && l.thrust_min_ratio < 1.0, "in [0, 1)");
  c.check("limits.thrust_max_ratio", l.thrust_max_ratio, l.thrust_max_ratio > 1.0, "> 1");
  c.check("limits.tilt_reserve", l.tilt_reserve, l.tilt_reserve >= 0.0 && l.tilt_reserve <= 1.2, "in [0, 1.2]",
          "rad");
  c.positive("limits.soft_quadratic", l.soft_quadratic);
  c.nonNegative("limits.soft_linear", l.soft_linear);
  return c.take();
}

FieldErrors validate(const MpcSettings& s) {
  FieldChecker c;
  c.inRange("horizon", s.horizon, 2, 400);
  c.check("step", s.step, s.step == 0.0 || (s.step >= 1e-3 && s.step <= 1.0),
          "0 (thesis rule) or in [0.001, 1]", "s");
  c.check("tick", s.tick, s.tick > 0.0 && s.tick <= 0.1, "in (0, 0.1]", "s");
  c.inRange("max_iterations", s.max_iterations, 1, 1000);
  c.checkNotNan("time_limit", s.time_limit, s.time_limit > 0.0, "> 0 (inf: none)", "s");
  c.check("tolerance", s.tolerance, s.tolerance > 0.0 && s.tolerance < 1.0, "in (0, 1)");
  c.inRange("fallback_max_age", s.fallback_max_age, 0.0, 10.0, "s");
  c.nested("tuning", validate(s.tuning));
  return c.take();
}

const MpcTuning& requireValid(const MpcTuning& t) {
  throwIfInvalid("MpcTuning", validate(t));
  return t;
}

const MpcSettings& requireValid(const MpcSettings& s) {
  throwIfInvalid("MpcSettings", validate(s));
  return s;
}

double mpcStepFor(const MpcSettings& s, const model::VehicleParams& p) noexcept {
  return s.step > 0.0 ? s.step : model::mpcStep(p, s.horizon);
}

}  // namespace slung::control
