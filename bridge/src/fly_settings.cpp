#include "slung/bridge/fly_settings.hpp"


namespace slung::bridge {
FieldErrors validate(const AutopilotSettings& s) {
  FieldChecker c;
  const double mode = static_cast<double>(static_cast<int>(s.mode));
  if (s.type == AutopilotType::Px4 && s.mode != OffboardMode::Offboard)
    c.fail("mode", mode, "mode: PX4 takes attitude set-points in offboard only (mode: offboard)");
  if (s.type == AutopilotType::ArduPilot && s.mode == OffboardMode::Offboard)
    c.fail("mode", mode, "mode: ArduPilot takes attitude set-points in guided_nogps or guided");
  c.inRange("position_rate_hz", s.position_rate_hz, 0.0, 1000.0, "Hz");
  c.inRange("attitude_rate_hz", s.attitude_rate_hz, 0.0, 1000.0, "Hz");
  c.inRange("imu_rate_hz", s.imu_rate_hz, 0.0, 1000.0, "Hz");
  c.inRange("position_timeout", s.position_timeout, 0.01, 5.0, "s");
  c.inRange("attitude_timeout", s.attitude_timeout, 0.01, 5.0, "s");
  c.inRange("link_timeout", s.link_timeout, 0.05, 5.0, "s");
  c.inRange("fallback_time", s.fallback_time, 0.0, 10.0, "s");
  c.inRange("setpoint_warmup", s.setpoint_warmup, 0.0, 60.0, "s");
  if (s.type == AutopilotType::Px4)
    c.check("setpoint_warmup", s.setpoint_warmup, s.setpoint_warmup >= 1.0,
            ">= 1 for PX4 (it needs 1 s of set-points first)", "s");
  return c.take();
}

const AutopilotSettings& requireValid(const AutopilotSettings& s) {
  throwIfInvalid("AutopilotSettings", validate(s));
  return s;
}

std::uint32_t customModeOf(AutopilotType type, OffboardMode mode) noexcept {
  if (type == AutopilotType::Px4) return 6u << 16;
  return mode == OffboardMode::Guided ? 4u : 20u;
}

bool isMode(AutopilotType type, OffboardMode mode, std::uint32_t custom_mode) noexcept {
  if (type == AutopilotType::Px4) return ((custom_mode >> 16) & 0xFF) == 6;
  return custom_mode == customModeOf(type, mode);
}

std::string modeName(AutopilotType type, std::uint32_t c) {
  if (type == AutopilotType::Px4) {
    const unsigned main = (c >> 16) & 0xFF, sub = (c >> 24) & 0xFF;
    static const char* mains[] = {"?", "MANUAL", "ALTCTL", "POSCTL", "AUTO", "ACRO", "OFFBOARD", "STABILIZED", "RATTITUDE"};
    static const char* autos[] = {"?", "READY", "TAKEOFF", "LOITER", "MISSION", "RTL", "LAND", "RTGS", "FOLLOW", "PRECLAND"};
    std::string s = main < 9 ? mains[main] : "main " + std::to_string(main);
    if (main == 4) s += std::string(".") + (sub < 10 ? autos[sub] : std::to_string(sub).c_str());
    return s;
  }
  switch (c) {
    case 0: return "STABILIZE";
    case 2: return "ALT_HOLD";
    case 3: return "AUTO";
    case 4: return "GUIDED";
    case 5: return "LOITER";
    case 6: return "RTL";
    case 9: return "LAND";
    case 16: return "POSHOLD";
    case 17: return "BRAKE";
    case 20: return "GUIDED_NOGPS";
    default: return "mode " + std::to_string(c);
  }
}

}  // namespace slung::bridge
