#include "slung/estimation/estimator_settings.hpp"

#include <cmath>
#include <sstream>

namespace slung::estimation {
namespace {

void check(std::vector<SettingsError>& out, const std::string& field, double v, bool ok,
           const char* range, const char* unit) {
  if (std::isfinite(v) && ok) return;
  std::ostringstream msg;
  msg << field << " = " << v << " is out of range: must be " << range << (unit[0] ? " " : "")
      << unit;
  out.push_back({field, v, msg.str()});
}

template <class Vec>
void checkEach(std::vector<SettingsError>& out, const std::string& name, const Vec& v,
               bool strictly_positive, const char* unit) {
  for (int i = 0; i < v.size(); ++i) {
    const double x = v(i);
    check(out, name + "[" + std::to_string(i) + "]", x, strictly_positive ? x > 0.0 : x >= 0.0,
          strictly_positive ? "> 0" : ">= 0", unit);
  }
}

}  // namespace

std::vector<SettingsError> validate(const EstimatorSettings& s) {
  std::vector<SettingsError> e;
  checkEach(e, "process_std", s.process_std, false, "(state unit)/sqrt(s)");
  checkEach(e, "position_std", s.position_std, true, "m");
  checkEach(e, "attitude_std", s.attitude_std, true, "rad");
  checkEach(e, "specific_force_std", s.specific_force_std, true, "m/s^2");
  check(e, "specific_force_std_z", s.specific_force_std_z, s.specific_force_std_z > 0, "> 0", "m/s^2");
  check(e, "specific_force_start_delay", s.specific_force_start_delay, s.specific_force_start_delay >= 0, ">= 0", "s");
  check(e, "specific_force_max_tilt", s.specific_force_max_tilt, s.specific_force_max_tilt > 0, "> 0", "rad");
  check(e, "position_latency", s.position_latency,
        s.position_latency >= 0.0 && s.position_latency < 1.0, ">= 0 and < 1", "s");
  if (s.estimate_force) checkEach(e, "force_std", s.force_std, true, "N/sqrt(s)");
  if (s.estimate_attitude_bias) checkEach(e, "attitude_bias_std", s.attitude_bias_std, true, "rad/sqrt(s)");
  check(e, "initial_position_std", s.initial_position_std, s.initial_position_std > 0, "> 0", "m");
  check(e, "initial_swing_std", s.initial_swing_std, s.initial_swing_std > 0, "> 0", "rad");
  check(e, "initial_velocity_std", s.initial_velocity_std, s.initial_velocity_std > 0, "> 0", "m/s");
  check(e, "initial_swing_rate_std", s.initial_swing_rate_std, s.initial_swing_rate_std > 0, "> 0", "rad/s");
  check(e, "initial_attitude_std", s.initial_attitude_std, s.initial_attitude_std > 0, "> 0", "rad");
  check(e, "initial_force_std", s.initial_force_std, s.initial_force_std > 0, "> 0", "N");
  check(e, "initial_attitude_bias_std", s.initial_attitude_bias_std,
        s.initial_attitude_bias_std > 0, "> 0", "rad");
  check(e, "hover_speed", s.hover_speed, s.hover_speed > 0, "> 0", "m/s");
  check(e, "hover_velocity_scale", s.hover_velocity_scale,
        s.hover_velocity_scale > 0 && s.hover_velocity_scale <= 1, "> 0 and <= 1", "");
  check(e, "hover_position_scale", s.hover_position_scale, s.hover_position_scale >= 1, ">= 1", "");
  check(e, "max_gap", s.max_gap, s.max_gap > 0, "> 0", "s");
  check(e, "kick_threshold", s.kick_threshold, s.kick_threshold > 0, "> 0", "");
  check(e, "kick_window", s.kick_window, s.kick_window > 0, "> 0", "s");
  check(e, "kick_confirm", s.kick_confirm, s.kick_confirm >= 0, ">= 0", "s");
  check(e, "kick_holdoff", s.kick_holdoff, s.kick_holdoff >= 0, ">= 0", "s");
  check(e, "kick_max_jump", s.kick_max_jump, s.kick_max_jump > 0, "> 0", "rad/s");
  check(e, "kick_max_tilt", s.kick_max_tilt, s.kick_max_tilt > 0, "> 0", "rad");
  check(e, "kick_max_speed", s.kick_max_speed, s.kick_max_speed > 0, "> 0", "m/s");
  check(e, "dt_reuse_tolerance", s.dt_reuse_tolerance, s.dt_reuse_tolerance >= 0, ">= 0", "s");
  return e;
}

}  // namespace slung::estimation
