#include "slung/bridge/fly_settings.hpp"

#include "slung/io/vehicle_yaml.hpp"
#include "slung/io/yaml_reader.hpp"

namespace slung::bridge {
namespace {

std::uint8_t readId(const io::YamlMap& m, const char* key, std::uint8_t fallback) {
  const int v = m.get<int>(key, fallback);
  if (v < 1 || v > 255) m.fail(key, std::to_string(v) + " is out of range: must be in [1, 255]");
  return static_cast<std::uint8_t>(v);
}

template <class E>
E readChoice(const io::YamlMap& m, const char* key, E fallback,
             std::initializer_list<std::pair<const char*, E>> choices) {
  if (!m.has(key)) return fallback;
  const std::string v = m.get<std::string>(key);
  std::string allowed;
  for (const auto& [name, value] : choices) {
    if (v == name) return value;
    allowed += (allowed.empty() ? "" : ", ") + std::string(name);
  }
  m.fail(key, "'" + v + "' is not allowed: use " + allowed);
}

}  // namespace

VehicleFileBridge loadBridgeSettings(const std::string& vehicle_file) {
  const io::YamlFile file = io::openVehicleFile(vehicle_file);
  const io::YamlMap root = file.root();
  VehicleFileBridge out;

  const io::YamlMap a = root.map("autopilot");
  a.allowOnly({"type", "mode", "takeover", "position_source", "system_id", "component_id", "own_system_id",
               "own_component_id", "position_rate_hz", "attitude_rate_hz", "imu_rate_hz", "position_timeout",
               "attitude_timeout", "link_timeout", "fallback_time", "setpoint_warmup", "angle_boost_compensation"});
  AutopilotSettings& s = out.autopilot;
  s.type = readChoice(a, "type", s.type, {{"px4", AutopilotType::Px4}, {"ardupilot", AutopilotType::ArduPilot}});
  if (!a.has("type")) a.fail("type", "is required: px4 or ardupilot");
  s.mode = s.type == AutopilotType::Px4 ? OffboardMode::Offboard : OffboardMode::GuidedNoGps;
  s.mode = readChoice(a, "mode", s.mode,
                      {{"offboard", OffboardMode::Offboard}, {"guided_nogps", OffboardMode::GuidedNoGps},
                       {"guided", OffboardMode::Guided}});
  s.takeover = readChoice(a, "takeover", s.takeover, {{"request", Takeover::Request}, {"wait", Takeover::Wait}});
  s.position_source = readChoice(a, "position_source", s.position_source,
                                 {{"local_position_ned", PositionSource::LocalPositionNed},
                                  {"odometry", PositionSource::Odometry}});
  s.system_id = readId(a, "system_id", s.system_id);
  s.component_id = readId(a, "component_id", s.component_id);
  s.own_system_id = readId(a, "own_system_id", s.own_system_id);
  s.own_component_id = readId(a, "own_component_id", s.own_component_id);
  a.read("position_rate_hz", s.position_rate_hz);
  a.read("attitude_rate_hz", s.attitude_rate_hz);
  a.read("imu_rate_hz", s.imu_rate_hz);
  a.read("position_timeout", s.position_timeout);
  a.read("attitude_timeout", s.attitude_timeout);
  a.read("link_timeout", s.link_timeout);
  a.read("fallback_time", s.fallback_time);
  a.read("setpoint_warmup", s.setpoint_warmup);
  a.read("angle_boost_compensation", s.angle_boost_compensation);
  if (const FieldErrors errors = validate(s); !errors.empty()) io::failValidation(a, errors);

  const io::YamlMap t = root.map("thrust_model");
  t.allowOnly({"hover_throttle", "curve", "min", "max", "estimate_hover", "hover_min", "hover_max",
               "hover_time_constant"});
  ThrustModelSettings& m = out.thrust;
  if (!t.has("hover_throttle")) t.fail("hover_throttle", "is required: the normalised thrust at hover (PX4 MPC_THR_HOVER, ArduPilot MOT_THST_HOVER)");
  t.read("hover_throttle", m.hover_throttle);
  t.read("curve", m.curve);
  t.read("min", m.min);
  t.read("max", m.max);
  t.read("estimate_hover", m.estimate_hover);
  t.read("hover_min", m.hover_min);
  t.read("hover_max", m.hover_max);
  t.read("hover_time_constant", m.hover_time_constant);
  if (const FieldErrors errors = validate(m); !errors.empty()) io::failValidation(t, errors);
  return out;
}

}  // namespace slung::bridge
