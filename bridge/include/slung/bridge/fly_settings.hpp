#pragma once
// What `slung fly` needs to know about the autopilot, from the vehicle file's `autopilot:`
// section (bridge/src/fly_yaml.cpp), and the thrust model from its `thrust_model:` section.
#include "slung/bridge/thrust_model.hpp"
#include "slung/common/validation.hpp"

#include <cstdint>
#include <string>

namespace slung::bridge {

enum class AutopilotType { Px4, ArduPilot };
/// The mode slung flies in: PX4 OFFBOARD, ArduPilot GUIDED_NOGPS (20) or GUIDED (4).
enum class OffboardMode { Offboard, GuidedNoGps, Guided };
/// request: slung asks for the mode itself once its set-points have streamed for
/// setpoint_warmup; wait: the pilot switches to it (slung streams and waits).
enum class Takeover { Request, Wait };
enum class PositionSource { LocalPositionNed, Odometry };

struct AutopilotSettings {
  AutopilotType type = AutopilotType::Px4;
  OffboardMode mode = OffboardMode::Offboard;
  Takeover takeover = Takeover::Request;
  PositionSource position_source = PositionSource::LocalPositionNed;
  std::uint8_t system_id = 1;     ///< the autopilot's MAVLink ids; frames from others are ignored
  std::uint8_t component_id = 1;
  std::uint8_t own_system_id = 1;      ///< slung's ids (an onboard computer of the same system)
  std::uint8_t own_component_id = 191;
  double position_rate_hz = 50.0;  ///< requested with SET_MESSAGE_INTERVAL (0: leave as it is)
  double attitude_rate_hz = 100.0;
  double imu_rate_hz = 100.0;      ///< HIGHRES_IMU (0: none; the filter works without it)
  /// Position older than this (on the autopilot's stamps, against its newest telemetry) →
  /// hover fallback [s].
  double position_timeout = 0.5;
  double attitude_timeout = 0.1;   ///< likewise for the attitude [s]
  /// No stamped telemetry at all for this long on slung's clock → hover fallback [s].
  double link_timeout = 0.3;
  /// Hover fallback this long, then slung stops streaming and the autopilot's failsafe takes
  /// over (PX4 COM_OF_LOSS_T, ArduPilot GUID_TIMEOUT) [s].
  double fallback_time = 0.5;
  double setpoint_warmup = 1.0;    ///< set-points streamed before the mode request [s] (PX4: ≥ 1)
  /// ArduPilot applies angle boost (1/cos tilt) to a thrust set-point; slung's thrust already
  /// holds the tilt, so it sends thrust·cos(tilt) to cancel it (unset ATC_ANGLE_BOOST instead
  /// and turn this off).
  bool angle_boost_compensation = true;
};

/// Every setting outside its range (slung/common/validation.hpp); empty when valid.
FieldErrors validate(const AutopilotSettings& s);
/// Throws ValidationError when validate(s) is not empty; returns s.
const AutopilotSettings& requireValid(const AutopilotSettings& s);

/// The custom mode number of `mode` (PX4: main mode 6 in bits 16–23; ArduPilot: the number).
std::uint32_t customModeOf(AutopilotType type, OffboardMode mode) noexcept;
/// True when a HEARTBEAT's custom_mode is `mode`.
bool isMode(AutopilotType type, OffboardMode mode, std::uint32_t custom_mode) noexcept;
/// Readable mode name, e.g. "OFFBOARD", "POSCTL", "AUTO.LOITER", "GUIDED_NOGPS", "LOITER".
std::string modeName(AutopilotType type, std::uint32_t custom_mode);

struct VehicleFileBridge {
  AutopilotSettings autopilot;
  ThrustModelSettings thrust;
};

/// Reads the `autopilot:` and `thrust_model:` sections of a vehicle file (both required for
/// `slung fly`). Throws io::YamlError at the offending key's line.
VehicleFileBridge loadBridgeSettings(const std::string& vehicle_file);

}  // namespace slung::bridge
