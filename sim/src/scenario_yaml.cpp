#include "slung/sim/scenario_yaml.hpp"

#include "slung/io/estimator_yaml.hpp"
#include "slung/io/file_kind.hpp"
#include "slung/io/vehicle_yaml.hpp"
#include "slung/io/yaml_reader.hpp"
#include "slung/sim/controller_factory.hpp"
#include "slung/sim/plant.hpp"

#include <cmath>
#include <filesystem>
#include <limits>
#include <optional>
#include <sstream>
#include <stdexcept>

namespace slung::sim {
namespace {

using io::YamlMap;
namespace fs = std::filesystem;
constexpr double kInf = std::numeric_limits<double>::infinity();

std::string fmt(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

/// A number in [lo, hi] (open at lo when lo_open), `fallback` when absent.
double number(const YamlMap& m, std::string_view key, double fallback, double lo, double hi,
              const char* unit, bool lo_open = false) {
  const double v = m.get<double>(key, fallback);
  const bool ok = std::isfinite(v) && (lo_open ? v > lo : v >= lo) && v <= hi;
  if (!ok) {
    std::string range = std::string(lo_open ? "(" : "[") + fmt(lo) + ", " + (hi == kInf ? "inf)" : fmt(hi) + "]");
    m.fail(key, fmt(v) + " is out of range: must be in " + range + (unit[0] ? " " : "") + unit);
  }
  return v;
}

Eigen::Vector3d vec3(const YamlMap& m, std::string_view key, const Eigen::Vector3d& fallback) {
  if (!m.has(key)) return fallback;
  const auto v = m.get<std::vector<double>>(key);
  if (v.size() != 3) m.fail(key, "expected 3 numbers [x, y, z], got " + std::to_string(v.size()));
  Eigen::Vector3d out(v[0], v[1], v[2]);
  if (!out.allFinite()) m.fail(key, "every entry must be finite");
  return out;
}

Eigen::Vector3d nonNegative3(const YamlMap& m, std::string_view key, const Eigen::Vector3d& fallback) {
  const Eigen::Vector3d v = vec3(m, key, fallback);
  if (v.minCoeff() < 0.0) m.fail(key, "has " + fmt(v.minCoeff()) + ": every entry must be >= 0");
  return v;
}

Eigen::Vector3d positive3(const YamlMap& m, std::string_view key, const Eigen::Vector3d& fallback) {
  const Eigen::Vector3d v = vec3(m, key, fallback);
  if (v.minCoeff() <= 0.0) m.fail(key, "has " + fmt(v.minCoeff()) + ": every entry must be > 0");
  return v;
}

/// The reference; `start` is set when the reference implies where the vehicle starts.
Reference readReference(const YamlMap& r, std::optional<Eigen::Vector3d>& start) {
  const std::string type = r.get<std::string>("type");
  if (type == "figure8") {
    r.allowOnly({"type", "centre", "amplitude", "period", "laps", "start", "ramp", "sample_interval"});
    Figure8 f;
    f.centre = vec3(r, "centre", f.centre);
    if (r.has("amplitude")) {
      const auto a = r.get<std::vector<double>>("amplitude");
      if (a.size() != 2 || !std::isfinite(a[0]) || !std::isfinite(a[1])) {
        r.fail("amplitude", "expected 2 finite numbers [a_x, a_y] in m");
      }
      f.amplitude_x = a[0];
      f.amplitude_y = a[1];
    }
    f.period = number(r, "period", f.period, 0.0, 3600.0, "s", true);
    f.laps = r.get<int>("laps", f.laps);
    if (f.laps < 1 || f.laps > 100) r.fail("laps", std::to_string(f.laps) + " is out of range: must be in [1, 100]");
    f.start = number(r, "start", f.start, 0.0, 3600.0, "s");
    f.ramp = number(r, "ramp", f.ramp, 0.0, 0.5 * f.laps * f.period, "s (at most half the figure)");
    f.sample_interval = number(r, "sample_interval", f.sample_interval, 0.0, 1.0, "s", true);
    return Reference::fromFigure8(f);
  }
  if (type == "step") {
    r.allowOnly({"type", "from", "to", "time", "yaw"});
    const double yaw = number(r, "yaw", 0.0, -M_PI, M_PI, "rad");
    const Eigen::Vector3d from = vec3(r, "from", Eigen::Vector3d(0, 0, 2));
    if (!r.has("to")) r.fail("to", "is required for a step: the target [x, y, z] in m");
    const Eigen::Vector3d to = vec3(r, "to", from);
    const double time = number(r, "time", 1.0, 0.0, 3600.0, "s");
    if (time == 0.0) start = from;  // no preview: the target jumps at once, the vehicle starts at `from`
    return Reference::step(from, to, time, yaw);
  }
  if (type == "waypoints") {
    r.allowOnly({"type", "points"});
    std::vector<control::Waypoint> wps;
    for (const YamlMap& w : r.maps("points")) {
      w.allowOnly({"t", "position", "yaw"});
      control::Waypoint p;
      p.t = number(w, "t", 0.0, 0.0, 3600.0, "s");
      if (!w.has("position")) w.fail("position", "is required: [x, y, z] in m");
      p.position = vec3(w, "position", Eigen::Vector3d::Zero());
      p.yaw = number(w, "yaw", 0.0, -M_PI, M_PI, "rad");
      if (!wps.empty() && !(p.t > wps.back().t)) {
        w.fail("t", fmt(p.t) + " is not after the previous waypoint's " + fmt(wps.back().t) +
                        " s: times must increase strictly");
      }
      wps.push_back(p);
    }
    if (wps.empty()) r.fail("points", "needs at least one waypoint");
    return Reference::fromWaypoints(std::move(wps));
  }
  r.fail("type", "'" + type + "' is not a reference type: allowed are figure8, step, waypoints");
}

void readChannel(const YamlMap& c, SensorChannelParams& p, const char* unit, Eigen::Vector3d* offset) {
  if (offset) {
    c.allowOnly({"enabled", "rate", "noise_std", "latency", "dropout_probability", "outages", "offset"});
  } else {
    c.allowOnly({"enabled", "rate", "noise_std", "latency", "dropout_probability", "outages"});
  }
  p.enabled = c.get<bool>("enabled", p.enabled);
  p.rate_hz = number(c, "rate", p.rate_hz, 0.0, 1000.0, "Hz", true);
  p.noise_std = number(c, "noise_std", p.noise_std, 0.0, 10.0, unit);
  p.latency = number(c, "latency", p.latency, 0.0, 1.0, "s");
  p.dropout_probability = number(c, "dropout_probability", p.dropout_probability, 0.0, 0.99, "");
  if (c.has("outages")) {
    for (const YamlMap& o : c.maps("outages")) {
      o.allowOnly({"from", "to"});
      Outage out;
      out.from = number(o, "from", 0.0, 0.0, 3600.0, "s");
      out.to = number(o, "to", out.from, out.from, 3600.0, "s");
      p.outages.push_back(out);
    }
  }
  if (offset) *offset = vec3(c, "offset", *offset);
}

ScriptedForce readForce(const YamlMap& f) {
  ScriptedForce s;
  const std::string type = f.get<std::string>("type");
  const std::string target = f.get<std::string>("target", std::string("payload"));
  if (target == "payload") s.target = ScriptedForce::Target::Payload;
  else if (target == "uav") s.target = ScriptedForce::Target::Uav;
  else f.fail("target", "'" + target + "' is not allowed: payload or uav");
  if (type == "impulse") {
    f.allowOnly({"type", "target", "time", "impulse", "duration"});
    s.kind = ScriptedForce::Kind::Impulse;
    if (!f.has("impulse")) f.fail("impulse", "is required: [Jx, Jy, Jz] in N*s");
    s.value = vec3(f, "impulse", Eigen::Vector3d::Zero());
    s.duration = number(f, "duration", 0.05, 0.0, 10.0, "s", true);
  } else if (type == "step") {
    f.allowOnly({"type", "target", "time", "force", "duration"});
    s.kind = ScriptedForce::Kind::Step;
    if (!f.has("force")) f.fail("force", "is required: [Fx, Fy, Fz] in N");
    s.value = vec3(f, "force", Eigen::Vector3d::Zero());
    s.duration = f.has("duration") ? number(f, "duration", kInf, 0.0, 3600.0, "s", true) : kInf;
  } else {
    f.fail("type", "'" + type + "' is not a force type: allowed are impulse, step");
  }
  s.start = number(f, "time", 0.0, 0.0, 3600.0, "s");
  return s;
}

void readPlant(const YamlMap& p, PlantParams& pl) {
  p.allowOnly({"timestep", "uav_inertia", "arm_length", "uav_drag_coeff", "rotor_thrust_coeff",
               "rotor_torque_coeff", "rotor_max_speed", "rotor_min_speed", "motor_time_constant",
               "cable_attach_offset", "cable_segments", "rope_mass", "cable_time_constant",
               "cable_damping_ratio", "payload_radius", "payload_drag_coeff", "air_density",
               "payload_mass", "cable_length", "payload_mass_scale", "cable_length_scale"});
  pl.timestep = number(p, "timestep", pl.timestep, 0.0, 0.01, "s", true);
  pl.uav_inertia = positive3(p, "uav_inertia", pl.uav_inertia);
  pl.arm_length = number(p, "arm_length", pl.arm_length, 0.0, 5.0, "m", true);
  pl.uav_drag_coeff = number(p, "uav_drag_coeff", pl.uav_drag_coeff, 0.0, 100.0, "N/(m/s)^2");
  pl.rotor_thrust_coeff = number(p, "rotor_thrust_coeff", pl.rotor_thrust_coeff, 0.0, 1.0, "N/(rad/s)^2", true);
  pl.rotor_torque_coeff = number(p, "rotor_torque_coeff", pl.rotor_torque_coeff, 0.0, 1.0, "N*m/(rad/s)^2");
  pl.rotor_max_speed = number(p, "rotor_max_speed", pl.rotor_max_speed, 0.0, 1e5, "rad/s", true);
  pl.rotor_min_speed = number(p, "rotor_min_speed", pl.rotor_min_speed, 0.0, pl.rotor_max_speed, "rad/s");
  pl.motor_time_constant = number(p, "motor_time_constant", pl.motor_time_constant, 0.0, 1.0, "s", true);
  pl.cable_attach_offset = number(p, "cable_attach_offset", pl.cable_attach_offset, 0.0, 0.49, "m");
  pl.cable_segments = p.get<int>("cable_segments", pl.cable_segments);
  if (pl.cable_segments < 1 || pl.cable_segments > 50) {
    p.fail("cable_segments", std::to_string(pl.cable_segments) + " is out of range: must be in [1, 50]");
  }
  pl.rope_mass = number(p, "rope_mass", pl.rope_mass, 0.0, 10.0, "kg", pl.cable_segments > 1);
  pl.cable_time_constant = number(p, "cable_time_constant", pl.cable_time_constant, 2.0 * pl.timestep, 1.0, "s (>= 2*timestep)");
  pl.cable_damping_ratio = number(p, "cable_damping_ratio", pl.cable_damping_ratio, 0.0, 10.0, "", true);
  pl.payload_radius = number(p, "payload_radius", pl.payload_radius, 0.0, 1.0, "m", true);
  pl.payload_drag_coeff = number(p, "payload_drag_coeff", pl.payload_drag_coeff, 0.0, 10.0, "");
  pl.air_density = number(p, "air_density", pl.air_density, 0.0, 10.0, "kg/m^3");
  // Plant mismatch on purpose: the true payload/cable differ from what the controller is told.
  // Either the true value or its ratio to what the controller is told (a sweep varies the
  // told value and the mismatch apart).
  if (p.has("payload_mass") && p.has("payload_mass_scale")) {
    p.fail("payload_mass_scale", "cannot be given with plant.payload_mass: set one of them");
  }
  if (p.has("cable_length") && p.has("cable_length_scale")) {
    p.fail("cable_length_scale", "cannot be given with plant.cable_length: set one of them");
  }
  pl.payload_mass = number(p, "payload_mass", pl.payload_mass, 0.0, 100.0, "kg");
  pl.cable_length = number(p, "cable_length", pl.cable_length, 0.0, 100.0, "m", true);
  pl.payload_mass *= number(p, "payload_mass_scale", 1.0, 0.0, 10.0, "(true / told)");
  pl.cable_length *= number(p, "cable_length_scale", 1.0, 0.0, 10.0, "(true / told)", true);
}

void readInnerLoop(const YamlMap& m, InnerLoopSettings& p) {
  m.allowOnly({"rate", "attitude_p", "max_rate", "rate_p", "rate_i", "rate_d", "integrator_limit",
               "derivative_cutoff"});
  p.rate_hz = number(m, "rate", p.rate_hz, 250.0, 1000.0, "Hz");
  p.attitude_p = positive3(m, "attitude_p", p.attitude_p);
  p.max_rate = positive3(m, "max_rate", p.max_rate);
  p.rate_p = positive3(m, "rate_p", p.rate_p);
  p.rate_i = nonNegative3(m, "rate_i", p.rate_i);
  p.rate_d = nonNegative3(m, "rate_d", p.rate_d);
  p.integrator_limit = nonNegative3(m, "integrator_limit", p.integrator_limit);
  p.derivative_cutoff_hz = number(m, "derivative_cutoff", p.derivative_cutoff_hz, 0.0, 500.0, "Hz", true);
}

ScenarioFile read(const io::YamlFile& file, const std::string& base_dir) {
  const YamlMap root = file.root();
  io::requireFileKind(root, io::FileKind::Scenario);
  root.allowOnly({"name", "description", "vehicle", "payload_mass", "cable_length", "controller",
                  "controller_rate", "duration", "seed", "initial", "reference", "disturbances",
                  "sensors", "plant", "inner_loop", "estimator"});
  ScenarioFile out;
  out.path = file.file();
  Scenario& s = out.scenario;
  s.name = root.get<std::string>("name", fs::path(file.file()).stem().string());

  // Vehicle: a path relative to the scenario's folder; the default vehicle file if absent.
  if (root.has("vehicle")) {
    const fs::path v(root.get<std::string>("vehicle"));
    out.vehicle_file = (v.is_absolute() ? v : fs::path(base_dir) / v).lexically_normal().string();
    if (!fs::exists(out.vehicle_file)) root.fail("vehicle", "file '" + out.vehicle_file + "' does not exist");
  } else {
    out.vehicle_file = io::findDefaultVehicleFile(SLUNG_SOURCE_DIR, "");
    if (out.vehicle_file.empty()) root.fail("vehicle", "not given and no default config/f450.yaml was found");
  }
  s.vehicle = io::loadVehicleParams(out.vehicle_file);
  s.vehicle.payload_mass = number(root, "payload_mass", s.vehicle.payload_mass, 0.0, 100.0, "kg", true);
  s.vehicle.cable_length = number(root, "cable_length", s.vehicle.cable_length, 0.0, 100.0, "m", true);
  s.syncPlantWithVehicle();
  s.estimator = io::loadEstimatorSettings(out.vehicle_file);
  if (auto e = root.optionalMap("estimator")) {
    s.estimator = io::readEstimatorSettings(*e, s.estimator);
    s.observe = true;
  }

  s.controller = root.get<std::string>("controller", s.controller);
  bool known = false;
  for (const auto& n : controllerNames()) known |= n == s.controller;
  if (!known) root.fail("controller", "'" + s.controller + "' is not a controller: allowed are " + controllerNameList());
  s.controller_rate_hz = number(root, "controller_rate", s.controller_rate_hz, 1.0, 1000.0, "Hz");
  s.duration = number(root, "duration", s.duration, 0.0, 3600.0, "s", true);
  const int seed = root.get<int>("seed", 1);
  if (seed < 0) root.fail("seed", std::to_string(seed) + " is out of range: must be >= 0");
  s.seed = static_cast<std::uint64_t>(seed);

  if (!root.has("reference")) root.fail("reference", "is required (type: figure8, step or waypoints)");
  std::optional<Eigen::Vector3d> implied_start;
  s.reference = readReference(root.map("reference"), implied_start);
  s.initial_position = implied_start;

  bool at_rest = false;
  if (auto init = root.optionalMap("initial")) {
    init->allowOnly({"position", "payload_angles", "at_rest"});
    at_rest = init->get<bool>("at_rest", false);
    if (at_rest && init->has("payload_angles")) {
      init->fail("at_rest", "cannot be true with initial.payload_angles: set one of them");
    }
    if (init->has("position")) s.initial_position = vec3(*init, "position", Eigen::Vector3d::Zero());
    if (init->has("payload_angles")) {
      const auto a = init->get<std::vector<double>>("payload_angles");
      if (a.size() != 2 || !(std::abs(a[0]) < 1.5) || !(std::abs(a[1]) < 1.5)) {
        init->fail("payload_angles", "expected [phi_l, theta_l] in rad, each |angle| < 1.5");
      }
      s.initial_payload_angles = {a[0], a[1]};
    }
  }
  if (auto d = root.optionalMap("disturbances")) {
    d->allowOnly({"wind", "forces"});
    if (auto w = d->optionalMap("wind")) {
      w->allowOnly({"mean", "speed", "direction", "gust_std", "gust_time_constant"});
      if (w->has("mean") && (w->has("speed") || w->has("direction"))) {
        w->fail(w->has("speed") ? "speed" : "direction", "cannot be given with mean: set mean, or speed and direction");
      }
      if (w->has("direction") && !w->has("speed")) w->fail("direction", "needs speed");
      s.wind.mean = vec3(*w, "mean", s.wind.mean);
      if (w->has("speed")) {
        // Horizontal wind blowing towards `direction`, counter-clockwise from +x.
        const double speed = number(*w, "speed", 0.0, 0.0, 100.0, "m/s");
        const double direction = number(*w, "direction", 0.0, -2.0 * M_PI, 2.0 * M_PI, "rad");
        s.wind.mean = Eigen::Vector3d(speed * std::cos(direction), speed * std::sin(direction), 0.0);
      }
      s.wind.gust_std = nonNegative3(*w, "gust_std", s.wind.gust_std);
      s.wind.gust_time_constant = number(*w, "gust_time_constant", s.wind.gust_time_constant, 0.0, 3600.0, "s", true);
    }
    if (d->has("forces")) {
      for (const YamlMap& f : d->maps("forces")) s.forces.push_back(readForce(f));
    }
  }
  if (auto sn = root.optionalMap("sensors")) {
    sn->allowOnly({"position", "attitude", "accelerometer"});
    if (auto p = sn->optionalMap("position")) readChannel(*p, s.sensors.position, "m", nullptr);
    if (auto a = sn->optionalMap("attitude")) readChannel(*a, s.sensors.attitude, "rad", &s.sensors.attitude_offset);
    if (auto a = sn->optionalMap("accelerometer")) readChannel(*a, s.sensors.accelerometer, "m/s^2", nullptr);
  }
  if (auto p = root.optionalMap("plant")) {
    readPlant(*p, s.plant);
    // A new k_f keeps the vehicle's capacity unless the plant's rotor speed limit is set too (a
    // plant mismatch on purpose, like its payload_mass).
    if (!p->has("rotor_max_speed")) s.syncRotorsWithVehicle();
  }
  if (auto il = root.optionalMap("inner_loop")) readInnerLoop(*il, s.inner_loop);
  // After plant and wind: the resting state depends on the true plant and the mean wind.
  if (at_rest) {
    const RestingState rest = restingState(s.plant, s.wind.mean, s.reference.yaw(0.0));
    s.initial_payload_angles = rest.payload_angles;
    s.initial_tilt = rest.uav_tilt;
  }

  // Cross-field checks (rate divisibility and the like), at the key of the first error. The
  // inner loop's rates are written without their unit suffix.
  if (const FieldErrors errors = validate(s); !errors.empty())
    io::failValidation(root, errors, [](const std::string& field) {
      if (field == "inner_loop.rate_hz") return std::string("inner_loop.rate");
      if (field == "inner_loop.derivative_cutoff_hz") return std::string("inner_loop.derivative_cutoff");
      return field;
    });
  return out;
}

}  // namespace

ScenarioFile loadScenario(const std::string& path) {
  const io::YamlFile file = io::YamlFile::load(path);
  return read(file, fs::path(path).parent_path().string());
}

ScenarioFile parseScenario(const std::string& text, const std::string& name, const std::string& base_dir) {
  return read(io::YamlFile::parse(text, name), base_dir);
}

std::string findDefaultScenario(const std::string& executable) {
  std::vector<fs::path> candidates = {fs::path(SLUNG_SOURCE_DIR) / "scenarios/mpc_figure8.yaml"};
  if (!executable.empty()) {
    const fs::path dir = fs::path(executable).parent_path();
    candidates.push_back(dir / "../../scenarios/mpc_figure8.yaml");
    candidates.push_back(dir / "../share/slung/scenarios/mpc_figure8.yaml");
  }
  candidates.emplace_back("scenarios/mpc_figure8.yaml");
  for (const auto& c : candidates) {
    std::error_code ec;
    if (fs::exists(c, ec)) return c.lexically_normal().string();
  }
  return "";
}

}  // namespace slung::sim
