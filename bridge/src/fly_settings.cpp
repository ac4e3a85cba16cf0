#include "slung/bridge/fly_settings.hpp"

#include <cmath>
#include <sstream>

namespace slung::bridge {
namespace {
std::string range(const char* field, double v, const char* allowed) {
  std::ostringstream s;
  s << "autopilot." << field << " = " << v << " is out of range: must be " << allowed;
  return s.str();
}
bool in(double v, double lo, double hi) { return std::isfinite(v) && v >= lo && v <= hi; }
}  // namespace

std::string validationError(const AutopilotSettings& s) {
  if (s.type == AutopilotType::Px4 && s.mode != OffboardMode::Offboard) {
    return "autopilot.mode: PX4 takes attitude set-points in offboard only (mode: offboard)";
  }
  if (s.type == AutopilotType::ArduPilot && s.mode == OffboardMode::Offboard) {
    return "autopilot.mode: ArduPilot takes attitude set-points in guided_nogps or guided";
  }
  if (!in(s.position_rate_hz, 0.0, 1000.0)) return range("position_rate_hz", s.position_rate_hz, "in [0, 1000] Hz");
  if (!in(s.attitude_rate_hz, 0.0, 1000.0)) return range("attitude_rate_hz", s.attitude_rate_hz, "in [0, 1000] Hz");
  if (!in(s.imu_rate_hz, 0.0, 1000.0)) return range("imu_rate_hz", s.imu_rate_hz, "in [0, 1000] Hz");
  if (!in(s.position_timeout, 0.01, 5.0)) return range("position_timeout", s.position_timeout, "in [0.01, 5] s");
  if (!in(s.attitude_timeout, 0.01, 5.0)) return range("attitude_timeout", s.attitude_timeout, "in [0.01, 5] s");
  if (!in(s.fallback_time, 0.0, 10.0)) return range("fallback_time", s.fallback_time, "in [0, 10] s");
  if (!in(s.setpoint_warmup, 0.0, 60.0)) return range("setpoint_warmup", s.setpoint_warmup, "in [0, 60] s");
  if (s.type == AutopilotType::Px4 && s.setpoint_warmup < 1.0) {
    return range("setpoint_warmup", s.setpoint_warmup, ">= 1 s for PX4 (it needs 1 s of set-points first)");
  }
  return "";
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
