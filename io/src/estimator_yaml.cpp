#include "slung/io/estimator_yaml.hpp"

#include "slung/io/vehicle_yaml.hpp"

#include <vector>

namespace slung::io {
namespace {

template <class Vec>
void readVector(const YamlMap& m, std::string_view key, Vec& out) {
  if (!m.has(key)) return;
  const auto v = m.get<std::vector<double>>(key);
  if (static_cast<int>(v.size()) != out.size())
    m.fail(key, "expected " + std::to_string(out.size()) + " numbers, got " + std::to_string(v.size()));
  for (int i = 0; i < out.size(); ++i) out(i) = v[static_cast<std::size_t>(i)];
}

}  // namespace

estimation::EstimatorSettings readEstimatorSettings(const YamlMap& e) {
  return readEstimatorSettings(e, estimation::EstimatorSettings{});
}

estimation::EstimatorSettings readEstimatorSettings(const YamlMap& e,
                                                    const estimation::EstimatorSettings& base) {
  e.allowOnly({"process_std", "position_std", "attitude_std", "specific_force_std", "specific_force_std_z", "specific_force_start_delay", "specific_force_max_tilt", "cable_tension_from_accelerometer", "cable_tension_time_constant", "position_latency", "estimate_force",
               "force_std", "force_adapt_max_scale", "force_adapt_time", "estimate_attitude_bias", "attitude_bias_std", "estimate_attitude_offset",
               "attitude_offset_std", "start_at_rest", "at_rest_std", "initial_std", "max_gap",
               "dt_reuse_tolerance", "discretization", "detect_kicks", "kick_threshold", "kick_window",
               "kick_confirm", "kick_holdoff", "kick_max_jump", "kick_max_tilt", "kick_max_speed", "hover_speed",
               "hover_velocity_scale", "hover_position_scale"});
  estimation::EstimatorSettings s = base;
  readVector(e, "process_std", s.process_std);
  readVector(e, "position_std", s.position_std);
  readVector(e, "attitude_std", s.attitude_std);
  readVector(e, "specific_force_std", s.specific_force_std);
  e.read("specific_force_std_z", s.specific_force_std_z);
  e.read("specific_force_start_delay", s.specific_force_start_delay);
  e.read("specific_force_max_tilt", s.specific_force_max_tilt);
  s.cable_tension_from_accelerometer =
      e.get<bool>("cable_tension_from_accelerometer", s.cable_tension_from_accelerometer);
  e.read("cable_tension_time_constant", s.cable_tension_time_constant);
  e.read("position_latency", s.position_latency);
  s.estimate_force = e.get<bool>("estimate_force", s.estimate_force);
  readVector(e, "force_std", s.force_std);
  e.read("force_adapt_max_scale", s.force_adapt_max_scale);
  e.read("force_adapt_time", s.force_adapt_time);
  s.estimate_attitude_bias = e.get<bool>("estimate_attitude_bias", s.estimate_attitude_bias);
  readVector(e, "attitude_bias_std", s.attitude_bias_std);
  s.estimate_attitude_offset = e.get<bool>("estimate_attitude_offset", s.estimate_attitude_offset);
  readVector(e, "attitude_offset_std", s.attitude_offset_std);
  s.start_at_rest = e.get<bool>("start_at_rest", s.start_at_rest);
  if (auto rest = e.optionalMap("at_rest_std")) {
    rest->allowOnly({"velocity", "swing", "swing_rate"});
    rest->read("velocity", s.at_rest_velocity_std);
    rest->read("swing", s.at_rest_swing_std);
    rest->read("swing_rate", s.at_rest_swing_rate_std);
  }
  if (auto init = e.optionalMap("initial_std")) {
    init->allowOnly({"position", "swing", "velocity", "swing_rate", "attitude", "force", "attitude_bias", "attitude_offset"});
    init->read("position", s.initial_position_std);
    init->read("swing", s.initial_swing_std);
    init->read("velocity", s.initial_velocity_std);
    init->read("swing_rate", s.initial_swing_rate_std);
    init->read("attitude", s.initial_attitude_std);
    init->read("force", s.initial_force_std);
    init->read("attitude_bias", s.initial_attitude_bias_std);
    init->read("attitude_offset", s.initial_attitude_offset_std);
  }
  e.read("max_gap", s.max_gap);
  s.detect_kicks = e.get<bool>("detect_kicks", s.detect_kicks);
  e.read("kick_threshold", s.kick_threshold);
  e.read("kick_window", s.kick_window);
  e.read("kick_max_jump", s.kick_max_jump);
  e.read("hover_speed", s.hover_speed);
  e.read("hover_velocity_scale", s.hover_velocity_scale);
  e.read("hover_position_scale", s.hover_position_scale);
  e.read("kick_confirm", s.kick_confirm);
  e.read("kick_holdoff", s.kick_holdoff);
  e.read("kick_max_tilt", s.kick_max_tilt);
  e.read("kick_max_speed", s.kick_max_speed);
  e.read("dt_reuse_tolerance", s.dt_reuse_tolerance);
  if (e.has("discretization")) {
    const auto d = e.get<std::string>("discretization");
    if (d == "zoh") s.discretization = model::Discretization::ZeroOrderHold;
    else if (d == "euler") s.discretization = model::Discretization::Euler;
    else e.fail("discretization", "expected 'zoh' or 'euler', got '" + d + "'");
  }

  // Field names are the key names, with "[i]" for a list entry and "initial_<x>_std" /
  // "at_rest_<x>_std" for the initial_std / at_rest_std map's <x> (the messages keep the field
  // names).
  const FieldErrors errors = estimation::validate(s);
  if (!errors.empty()) {
    std::string key = errors.front().field.substr(0, errors.front().field.find('['));
    if (key.rfind("initial_", 0) == 0)
      key = "initial_std." + key.substr(8, key.size() - 8 - 4);  // initial_<x>_std
    else if (key.rfind("at_rest_", 0) == 0)
      key = "at_rest_std." + key.substr(8, key.size() - 8 - 4);  // at_rest_<x>_std
    e.failAtPath(key, joinMessages(errors));
  }
  return s;
}

estimation::EstimatorSettings loadEstimatorSettings(const std::string& path) {
  const YamlFile file = openVehicleFile(path);
  if (auto e = file.root().optionalMap("estimator")) return readEstimatorSettings(*e);
  return {};
}

}  // namespace slung::io
