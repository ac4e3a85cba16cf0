#include "slung/estimation/estimator_settings.hpp"

#include <cmath>
#include <sstream>

namespace slung::estimation {

FieldErrors validate(const EstimatorSettings& s) {
  FieldChecker c;
  c.eachNonNegative("process_std", s.process_std, "(state unit)/sqrt(s)");
  c.eachPositive("position_std", s.position_std, "m");
  c.eachPositive("attitude_std", s.attitude_std, "rad");
  c.eachPositive("specific_force_std", s.specific_force_std, "m/s^2");
  c.positive("specific_force_std_z", s.specific_force_std_z, "m/s^2");
  c.nonNegative("specific_force_start_delay", s.specific_force_start_delay, "s");
  c.positive("specific_force_max_tilt", s.specific_force_max_tilt, "rad");
  c.positive("cable_tension_time_constant", s.cable_tension_time_constant, "s");
  c.check("position_latency", s.position_latency,
          s.position_latency >= 0.0 && s.position_latency < 1.0, ">= 0 and < 1", "s");
  if (s.estimate_force) c.eachPositive("force_std", s.force_std, "N/sqrt(s)");
  c.check("force_adapt_max_scale", s.force_adapt_max_scale, s.force_adapt_max_scale >= 1.0, ">= 1");
  c.positive("force_adapt_time", s.force_adapt_time, "s");
  if (s.estimate_attitude_bias) c.eachPositive("attitude_bias_std", s.attitude_bias_std, "rad/sqrt(s)");
  if (s.estimate_attitude_offset)
    c.eachPositive("attitude_offset_std", s.attitude_offset_std, "rad/sqrt(s)");
  c.positive("at_rest_velocity_std", s.at_rest_velocity_std, "m/s");
  c.positive("at_rest_swing_std", s.at_rest_swing_std, "rad");
  c.positive("at_rest_swing_rate_std", s.at_rest_swing_rate_std, "rad/s");
  c.positive("initial_position_std", s.initial_position_std, "m");
  c.positive("initial_swing_std", s.initial_swing_std, "rad");
  c.positive("initial_velocity_std", s.initial_velocity_std, "m/s");
  c.positive("initial_swing_rate_std", s.initial_swing_rate_std, "rad/s");
  c.positive("initial_attitude_std", s.initial_attitude_std, "rad");
  c.positive("initial_force_std", s.initial_force_std, "N");
  c.positive("initial_attitude_bias_std", s.initial_attitude_bias_std, "rad");
  c.positive("initial_attitude_offset_std", s.initial_attitude_offset_std, "rad");
  c.positive("hover_speed", s.hover_speed, "m/s");
  c.check("hover_velocity_scale", s.hover_velocity_scale,
          s.hover_velocity_scale > 0.0 && s.hover_velocity_scale <= 1.0, "> 0 and <= 1");
  c.check("hover_position_scale", s.hover_position_scale, s.hover_position_scale >= 1.0, ">= 1");
  c.positive("max_gap", s.max_gap, "s");
  c.positive("kick_threshold", s.kick_threshold);
  c.positive("kick_window", s.kick_window, "s");
  c.nonNegative("kick_confirm", s.kick_confirm, "s");
  c.nonNegative("kick_holdoff", s.kick_holdoff, "s");
  c.positive("kick_max_jump", s.kick_max_jump, "rad/s");
  c.positive("kick_max_tilt", s.kick_max_tilt, "rad");
  c.positive("kick_max_speed", s.kick_max_speed, "m/s");
  c.nonNegative("dt_reuse_tolerance", s.dt_reuse_tolerance, "s");
  return c.take();
}

const EstimatorSettings& requireValid(const EstimatorSettings& s) {
  throwIfInvalid("EstimatorSettings", validate(s));
  return s;
}

}  // namespace slung::estimation
