#include "slung/io/mpc_yaml.hpp"

#include "slung/io/vehicle_yaml.hpp"

#include <array>
#include <optional>
#include <string_view>
#include <vector>

namespace slung::io {
namespace {

// Key names of the state and input entries (docs/conventions.md order, as in mpc_settings.cpp's messages).
constexpr std::array<std::string_view, model::ix::N> kStateNames = {
    "x", "y", "z", "phi_l", "theta_l", "vx", "vy", "vz", "dphi_l", "dtheta_l", "theta", "phi"};
constexpr std::array<std::string_view, model::iu::N> kInputNames = {"theta_d", "phi_d", "thrust"};

/// A state or input vector written as a mapping by entry name (any subset).
template <class Vec, std::size_t N>
void readNamed(const YamlMap& parent, std::string_view key, const std::array<std::string_view, N>& names,
               Vec& out) {
  const auto m = parent.optionalMap(key);
  if (!m) return;
  m->allowOnly(std::vector<std::string_view>(names.begin(), names.end()));
  for (std::size_t i = 0; i < N; ++i) m->read(names[i], out(static_cast<int>(i)));
}

std::vector<std::string> split(const std::string& path) {
  std::vector<std::string> parts;
  std::size_t from = 0;
  for (std::size_t dot = path.find('.'); dot != std::string::npos; dot = path.find('.', from)) {
    parts.push_back(path.substr(from, dot - from));
    from = dot + 1;
  }
  parts.push_back(path.substr(from));
  return parts;
}

/// Throws at the key `parts` (a path below `root`), or at the deepest mapping of it that the
/// file has: a range check may fail on a default combined with a value the file set.
[[noreturn]] void failAt(const YamlMap& root, const std::vector<std::string>& parts, const std::string& message) {
  YamlMap m = root;
  for (std::size_t i = 0; i + 1 < parts.size(); ++i) {
    const auto sub = m.optionalMap(parts[i]);
    if (!sub) m.fail(parts[i], message);
    m = *sub;
  }
  m.fail(parts.back(), message);
}

/// "<Prefix>.<field> = <rest>" → (field, rest).
std::pair<std::string, std::string> fieldAndRest(const std::string& error, std::string_view prefix) {
  std::string e = error;
  if (e.rfind(prefix, 0) == 0) e = e.substr(prefix.size());
  const std::size_t eq = e.find(" = ");
  if (eq == std::string::npos) return {e, ""};
  return {e.substr(0, eq), e.substr(eq + 3)};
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
    readNamed(*w, "q", kStateNames, s.tuning.weights.q);
    readNamed(*w, "r", kInputNames, s.tuning.weights.r);
    w->read("terminal_scale", s.tuning.weights.terminal_scale);
  }
  if (const auto l = m.optionalMap("limits")) {
    l->allowOnly({"tilt_max", "speed_max", "thrust_min_ratio", "thrust_max_ratio", "soft_quadratic",
                  "soft_linear"});
    control::MpcLimits& lim = s.tuning.limits;
    l->read("tilt_max", lim.tilt_max);
    l->read("speed_max", lim.speed_max);
    l->read("thrust_min_ratio", lim.thrust_min_ratio);
    l->read("thrust_max_ratio", lim.thrust_max_ratio);
    l->read("soft_quadratic", lim.soft_quadratic);
    l->read("soft_linear", lim.soft_linear);
  }
  m.read("use_disturbance", s.use_disturbance);
  m.read("warm_start", s.warm_start);
  m.read("max_iterations", s.max_iterations);
  m.read("time_limit", s.time_limit);
  m.read("tolerance", s.tolerance);
  m.read("fallback_max_age", s.fallback_max_age);
  // checkSettings names the field as its path in this section ("mpc.weights.q.phi_l = ...").
  if (const std::string e = control::checkSettings(s); !e.empty())
    failAt(m, split(fieldAndRest(e, "mpc.").first), e);
  return s;
}

control::TrajectoryGeneratorSettings readGeneratorSettings(const YamlMap& m,
                                                           const control::TrajectoryGeneratorSettings& base) {
  m.allowOnly({"horizon", "step", "step_min", "step_max", "q", "r", "terminal_scale",
               "terminal_rate_weight", "arrival_weight", "tilt_max", "speed_max", "swing_max",
               "thrust_min_ratio", "thrust_max_ratio", "slack_linear", "slack_quadratic", "retime_accel",
               "retime_settle", "vz_nominal", "yaw_rate_max", "max_waypoints", "max_iterations",
               "discretization", "planner"});
  control::TrajectoryGeneratorSettings s = base;
  m.read("horizon", s.horizon);
  m.read("step", s.step);
  m.read("step_min", s.step_min);
  m.read("step_max", s.step_max);
  readNamed(m, "q", kStateNames, s.q_diag);
  readNamed(m, "r", kInputNames, s.r_diag);
  m.read("terminal_scale", s.terminal_scale);
  m.read("terminal_rate_weight", s.terminal_rate_weight);
  m.read("arrival_weight", s.arrival_weight);
  m.read("tilt_max", s.tilt_max);
  m.read("speed_max", s.speed_max);
  m.read("swing_max", s.swing_max);
  m.read("thrust_min_ratio", s.thrust_min_ratio);
  m.read("thrust_max_ratio", s.thrust_max_ratio);
  m.read("slack_linear", s.slack_linear);
  m.read("slack_quadratic", s.slack_quadratic);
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
  const std::string e = control::validationError(s);
  if (e.empty()) return s;
  // validationError names TrajectoryGeneratorSettings fields: q_diag[i] / r_diag[i] are the
  // q / r entries by name here, the solver's settings come from max_iterations.
  if (e.rfind("TrajectoryGeneratorSettings.solver", 0) == 0) m.fail("max_iterations", "generator." + e.substr(28));
  auto [field, rest] = fieldAndRest(e, "TrajectoryGeneratorSettings.");
  std::vector<std::string> parts{field};
  const std::size_t bracket = field.find('[');
  if (bracket != std::string::npos) {
    const int i = std::stoi(field.substr(bracket + 1));
    const bool q = field.rfind("q_diag", 0) == 0;
    parts = {q ? "q" : "r", std::string(q ? kStateNames[static_cast<std::size_t>(i)] : kInputNames[static_cast<std::size_t>(i)])};
  }
  std::string key = "generator";
  for (const auto& p : parts) key += "." + p;
  failAt(m, parts, key + " = " + rest);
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
  if (const std::string e = control::validationError(s); !e.empty()) {
    auto [field, rest] = fieldAndRest(e, "PlannerSettings.");
    m.fail(field, "generator.planner." + field + " = " + rest);
  }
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
