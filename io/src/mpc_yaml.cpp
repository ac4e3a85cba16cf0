#include "slung/io/mpc_yaml.hpp"

#include "slung/io/vehicle_yaml.hpp"

#include <array>
#include <optional>
#include <string_view>
#include <vector>

namespace slung::io {
namespace {

/// A state or input vector written as a mapping by entry name (any subset).
template <class Vec, std::size_t N>
void readNamed(const YamlMap& parent, std::string_view key, const std::array<const char*, N>& names,
               Vec& out) {
  const auto m = parent.optionalMap(key);
  if (!m) return;
  m->allowOnly(std::vector<std::string_view>(names.begin(), names.end()));
  for (std::size_t i = 0; i < N; ++i) m->read(names[i], out(static_cast<int>(i)));
}

}  // namespace

control::MpcSettings readMpcSettings(const YamlMap& m, const control::MpcSettings& base) {
  m.allowOnly({"horizon", "step", "tick", "weights", "limits", "use_disturbance", "warm_start",
               "max_iterations", "time_limit", "tolerance", "fallback_max_age"});
  control::MpcSettings s = base;
  m.read("horizon", s.horizon);
  m.read("step", s.step);
  m.read("tick", s.tick);
  if (const auto w = m.optionalMap("weights")) {
    w->allowOnly({"q", "r", "terminal_scale"});
    readNamed(*w, "q", model::kStateNames, s.tuning.weights.q);
    readNamed(*w, "r", model::kInputNames, s.tuning.weights.r);
    w->read("terminal_scale", s.tuning.weights.terminal_scale);
  }
  if (const auto l = m.optionalMap("limits")) {
    l->allowOnly({"tilt_max", "speed_max", "thrust_min_ratio", "thrust_max_ratio", "tilt_reserve",
                  "soft_quadratic", "soft_linear"});
    control::MpcLimits& lim = s.tuning.limits;
    l->read("tilt_max", lim.tilt_max);
    l->read("speed_max", lim.speed_max);
    l->read("thrust_min_ratio", lim.thrust_min_ratio);
    l->read("thrust_max_ratio", lim.thrust_max_ratio);
    l->read("tilt_reserve", lim.tilt_reserve);
    l->read("soft_quadratic", lim.soft_quadratic);
    l->read("soft_linear", lim.soft_linear);
  }
  m.read("use_disturbance", s.use_disturbance);
  m.read("warm_start", s.warm_start);
  m.read("max_iterations", s.max_iterations);
  m.read("time_limit", s.time_limit);
  m.read("tolerance", s.tolerance);
  m.read("fallback_max_age", s.fallback_max_age);
  // The weights and limits are MpcSettings::tuning's, written directly in this section.
  if (const FieldErrors errors = validate(s); !errors.empty())
    failValidation(m, errors, [](const std::string& field) {
      return field.rfind("tuning.", 0) == 0 ? field.substr(7) : field;
    });
  return s;
}

control::TrajectoryGeneratorSettings readGeneratorSettings(const YamlMap& m,
                                                           const control::TrajectoryGeneratorSettings& base) {
  m.allowOnly({"horizon", "step", "step_min", "step_max", "q", "r", "terminal_scale",
               "terminal_rate_weight", "arrival_weight", "arrival_ramp", "tilt_rate_weight", "hold_weight", "start_radius", "tilt_max", "speed_max", "swing_max",
               "thrust_min_ratio", "thrust_max_ratio", "soft_linear", "soft_quadratic", "retime_accel",
               "retime_settle", "vz_nominal", "yaw_rate_max", "max_waypoints", "max_iterations",
               "discretization", "planner"});
  control::TrajectoryGeneratorSettings s = base;
  m.read("horizon", s.horizon);
  m.read("step", s.step);
  m.read("step_min", s.step_min);
  m.read("step_max", s.step_max);
  readNamed(m, "q", model::kStateNames, s.q);
  readNamed(m, "r", model::kInputNames, s.r);
  m.read("terminal_scale", s.terminal_scale);
  m.read("terminal_rate_weight", s.terminal_rate_weight);
  m.read("arrival_weight", s.arrival_weight);
  m.read("arrival_ramp", s.arrival_ramp);
  m.read("tilt_rate_weight", s.tilt_rate_weight);
  m.read("hold_weight", s.hold_weight);
  m.read("start_radius", s.start_radius);
  m.read("tilt_max", s.tilt_max);
  m.read("speed_max", s.speed_max);
  m.read("swing_max", s.swing_max);
  m.read("thrust_min_ratio", s.thrust_min_ratio);
  m.read("thrust_max_ratio", s.thrust_max_ratio);
  m.read("soft_linear", s.soft_linear);
  m.read("soft_quadratic", s.soft_quadratic);
  m.read("retime_accel", s.retime_accel);
  m.read("retime_settle", s.retime_settle);
  m.read("vz_nominal", s.vz_nominal);
  m.read("yaw_rate_max", s.yaw_rate_max);
  m.read("max_waypoints", s.max_waypoints);
  m.read("max_iterations", s.solver.max_iterations);
  if (m.has("discretization")) {
    const auto d = m.get<std::string>("discretization");
    if (d == "zoh") s.discretization = model::Discretization::ZeroOrderHold;
    else if (d == "euler") s.discretization = model::Discretization::Euler;
    else m.fail("discretization", "expected 'zoh' or 'euler', got '" + d + "'");
  }
  // The solver's settings come from max_iterations.
  if (const FieldErrors errors = validate(s); !errors.empty())
    failValidation(m, errors, [](const std::string& field) {
      return field == "solver.max_iterations" ? std::string("max_iterations") : field;
    });
  return s;
}

control::PlannerSettings readPlannerSettings(const YamlMap& m, const control::PlannerSettings& base) {
  m.allowOnly({"mode", "replan_period", "latency"});
  control::PlannerSettings s = base;
  if (m.has("mode")) {
    const auto mode = m.get<std::string>("mode");
    if (mode == "threaded") s.mode = control::PlannerMode::Threaded;
    else if (mode == "synchronous") s.mode = control::PlannerMode::Synchronous;
    else m.fail("mode", "expected 'threaded' or 'synchronous', got '" + mode + "'");
  }
  m.read("replan_period", s.replan_period);
  m.read("latency", s.latency);
  if (const FieldErrors errors = validate(s); !errors.empty()) failValidation(m, errors);
  return s;
}

control::SlungControllerSettings loadMpcStackSettings(const std::string& path,
                                                      const control::SlungControllerSettings& base) {
  const YamlFile file = openVehicleFile(path);
  control::SlungControllerSettings s = base;
  if (const auto m = file.root().optionalMap("mpc")) s.mpc = readMpcSettings(*m, s.mpc);
  if (const auto g = file.root().optionalMap("generator")) {
    s.generator = readGeneratorSettings(*g, s.generator);
    if (const auto p = g->optionalMap("planner")) s.planner = readPlannerSettings(*p, s.planner);
  }
  return s;
}

}  // namespace slung::io
