#pragma once
// The MAVLink messages slung speaks, as plain structs with the field names, types, wire order,
// message id and CRC_EXTRA of message_definitions/v1.0/common.xml (and minimal.xml for
// HEARTBEAT). Each struct lists its fields once, in wire order, in `fields()`: base fields sorted
// by type size (largest first), then the extension fields in XML order (MAVLink v2 rule).
// kBaseLength is the payload without extensions (the CRC_EXTRA is derived from those fields),
// kLength with them. Units and frames are MAVLink's: NED world, FRD body, SI units unless noted.
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>
#include <tuple>

namespace slung::mavlink {

// ---- enum values used by slung (common.xml / minimal.xml) -----------------------------------
namespace mav_type {
inline constexpr std::uint8_t kGeneric = 0, kQuadrotor = 2, kGcs = 6, kOnboardController = 18;
}
namespace mav_autopilot {
inline constexpr std::uint8_t kGeneric = 0, kArduPilotMega = 3, kInvalid = 8, kPx4 = 12;
}
namespace mav_mode_flag {
inline constexpr std::uint8_t kCustomModeEnabled = 1, kSafetyArmed = 128;
}
namespace mav_state {
inline constexpr std::uint8_t kUninit = 0, kStandby = 3, kActive = 4, kCritical = 5;
}
namespace mav_result {
inline constexpr std::uint8_t kAccepted = 0, kTemporarilyRejected = 1, kDenied = 2, kUnsupported = 3,
                              kFailed = 4, kInProgress = 5;
}
namespace mav_cmd {
inline constexpr std::uint16_t kDoSetMode = 176, kComponentArmDisarm = 400, kSetMessageInterval = 511;
}
namespace mav_frame {
inline constexpr std::uint8_t kLocalNed = 1;
}
namespace mav_severity {
inline constexpr std::uint8_t kEmergency = 0, kAlert = 1, kCritical = 2, kError = 3, kWarning = 4,
                              kNotice = 5, kInfo = 6, kDebug = 7;
}
namespace mav_comp {
inline constexpr std::uint8_t kAll = 0, kAutopilot1 = 1, kOnboardComputer = 191;
}
namespace mav_param_type {
inline constexpr std::uint8_t kInt32 = 6, kReal32 = 9;
}

/// Minimal heartbeat: who a node is and, for an autopilot, its mode and arming state.
struct Heartbeat {
  static constexpr std::uint32_t kId = 0;
  static constexpr std::uint8_t kCrcExtra = 50;
  static constexpr std::size_t kBaseLength = 9, kLength = 9;
  static constexpr std::string_view kName = "HEARTBEAT";
  std::uint32_t custom_mode = 0;  ///< autopilot-specific (PX4: main mode in bits 16–23)
  std::uint8_t type = 0;          ///< MAV_TYPE
  std::uint8_t autopilot = 0;     ///< MAV_AUTOPILOT
  std::uint8_t base_mode = 0;     ///< MAV_MODE_FLAG bits
  std::uint8_t system_status = 0; ///< MAV_STATE
  std::uint8_t mavlink_version = 3;
  template <class S, class IO>
  static constexpr void fields(S& s, IO& io) {
    io("custom_mode", s.custom_mode); io("type", s.type); io("autopilot", s.autopilot); io("base_mode", s.base_mode); io("system_status", s.system_status);
    io("mavlink_version", s.mavlink_version);
  }
};

/// Attitude as Euler angles (NED → FRD, ZYX) [rad] and body rates [rad/s].
struct Attitude {
  static constexpr std::uint32_t kId = 30;
  static constexpr std::uint8_t kCrcExtra = 39;
  static constexpr std::size_t kBaseLength = 28, kLength = 28;
  static constexpr std::string_view kName = "ATTITUDE";
  std::uint32_t time_boot_ms = 0;  ///< [ms] since the sender booted
  float roll = 0, pitch = 0, yaw = 0;
  float rollspeed = 0, pitchspeed = 0, yawspeed = 0;
  template <class S, class IO>
  static constexpr void fields(S& s, IO& io) {
    io("time_boot_ms", s.time_boot_ms); io("roll", s.roll); io("pitch", s.pitch); io("yaw", s.yaw); io("rollspeed", s.rollspeed); io("pitchspeed", s.pitchspeed);
    io("yawspeed", s.yawspeed);
  }
};

/// Attitude quaternion q_NED←FRD (q1 = w) and body rates [rad/s].
struct AttitudeQuaternion {
  static constexpr std::uint32_t kId = 31;
  static constexpr std::uint8_t kCrcExtra = 246;
  static constexpr std::size_t kBaseLength = 32, kLength = 48;
  static constexpr std::string_view kName = "ATTITUDE_QUATERNION";
  std::uint32_t time_boot_ms = 0;  ///< [ms]
  float q1 = 1, q2 = 0, q3 = 0, q4 = 0;  ///< (w, x, y, z)
  float rollspeed = 0, pitchspeed = 0, yawspeed = 0;
  std::array<float, 4> repr_offset_q{};  ///< [ext] rotation offset of the reported frame
  template <class S, class IO>
  static constexpr void fields(S& s, IO& io) {
    io("time_boot_ms", s.time_boot_ms); io("q1", s.q1); io("q2", s.q2); io("q3", s.q3); io("q4", s.q4); io("rollspeed", s.rollspeed);
    io("pitchspeed", s.pitchspeed); io("yawspeed", s.yawspeed); io("repr_offset_q", s.repr_offset_q);
  }
};

/// Local position [m] and velocity [m/s] in the NED frame of the autopilot's origin.
struct LocalPositionNed {
  static constexpr std::uint32_t kId = 32;
  static constexpr std::uint8_t kCrcExtra = 185;
  static constexpr std::size_t kBaseLength = 28, kLength = 28;
  static constexpr std::string_view kName = "LOCAL_POSITION_NED";
  std::uint32_t time_boot_ms = 0;  ///< [ms]
  float x = 0, y = 0, z = 0;
  float vx = 0, vy = 0, vz = 0;
  template <class S, class IO>
  static constexpr void fields(S& s, IO& io) {
    io("time_boot_ms", s.time_boot_ms); io("x", s.x); io("y", s.y); io("z", s.z); io("vx", s.vx); io("vy", s.vy); io("vz", s.vz);
  }
};

/// A command with seven float parameters (MAV_CMD_*), answered by COMMAND_ACK.
struct CommandLong {
  static constexpr std::uint32_t kId = 76;
  static constexpr std::uint8_t kCrcExtra = 152;
  static constexpr std::size_t kBaseLength = 33, kLength = 33;
  static constexpr std::string_view kName = "COMMAND_LONG";
  float param1 = 0, param2 = 0, param3 = 0, param4 = 0, param5 = 0, param6 = 0, param7 = 0;
  std::uint16_t command = 0;     ///< MAV_CMD
  std::uint8_t target_system = 0, target_component = 0;
  std::uint8_t confirmation = 0;  ///< 0 first transmission, then +1 per retry
  template <class S, class IO>
  static constexpr void fields(S& s, IO& io) {
    io("param1", s.param1); io("param2", s.param2); io("param3", s.param3); io("param4", s.param4);
    io("param5", s.param5); io("param6", s.param6); io("param7", s.param7); io("command", s.command); io("target_system", s.target_system); io("target_component", s.target_component); io("confirmation", s.confirmation);
  }
};

/// The answer to a COMMAND_LONG.
struct CommandAck {
  static constexpr std::uint32_t kId = 77;
  static constexpr std::uint8_t kCrcExtra = 143;
  static constexpr std::size_t kBaseLength = 3, kLength = 10;
  static constexpr std::string_view kName = "COMMAND_ACK";
  std::uint16_t command = 0;  ///< MAV_CMD acknowledged
  std::uint8_t result = 0;    ///< MAV_RESULT
  std::uint8_t progress = 0;  ///< [ext] [%] while in progress
  std::int32_t result_param2 = 0;  ///< [ext]
  std::uint8_t target_system = 0, target_component = 0;  ///< [ext] who sent the command
  template <class S, class IO>
  static constexpr void fields(S& s, IO& io) {
    io("command", s.command); io("result", s.result); io("progress", s.progress); io("result_param2", s.result_param2); io("target_system", s.target_system);
    io("target_component", s.target_component);
  }
};

/// SET_ATTITUDE_TARGET type_mask bits.
namespace attitude_target_mask {
inline constexpr std::uint8_t kIgnoreRollRate = 1, kIgnorePitchRate = 2, kIgnoreYawRate = 4,
                              kThrustBodySet = 32, kIgnoreThrottle = 64, kIgnoreAttitude = 128;
}

/// Attitude (q_NED←FRD, w first) + collective thrust set-point to the autopilot.
struct SetAttitudeTarget {
  static constexpr std::uint32_t kId = 82;
  static constexpr std::uint8_t kCrcExtra = 49;
  static constexpr std::size_t kBaseLength = 39, kLength = 51;
  static constexpr std::string_view kName = "SET_ATTITUDE_TARGET";
  std::uint32_t time_boot_ms = 0;  ///< [ms] of the sender
  std::array<float, 4> q{1, 0, 0, 0};  ///< (w, x, y, z)
  float body_roll_rate = 0, body_pitch_rate = 0, body_yaw_rate = 0;  ///< [rad/s]
  float thrust = 0;  ///< normalised collective thrust, 0 … 1 (multicopter)
  std::uint8_t target_system = 0, target_component = 0;
  std::uint8_t type_mask = 0;  ///< attitude_target_mask bits
  std::array<float, 3> thrust_body{};  ///< [ext] normalised thrust vector in FRD
  template <class S, class IO>
  static constexpr void fields(S& s, IO& io) {
    io("time_boot_ms", s.time_boot_ms); io("q", s.q); io("body_roll_rate", s.body_roll_rate); io("body_pitch_rate", s.body_pitch_rate);
    io("body_yaw_rate", s.body_yaw_rate); io("thrust", s.thrust); io("target_system", s.target_system); io("target_component", s.target_component);
    io("type_mask", s.type_mask); io("thrust_body", s.thrust_body);
  }
};

/// What the autopilot's attitude controller tracks (its echo of SET_ATTITUDE_TARGET).
struct AttitudeTarget {
  static constexpr std::uint32_t kId = 83;
  static constexpr std::uint8_t kCrcExtra = 22;
  static constexpr std::size_t kBaseLength = 37, kLength = 37;
  static constexpr std::string_view kName = "ATTITUDE_TARGET";
  std::uint32_t time_boot_ms = 0;
  std::array<float, 4> q{1, 0, 0, 0};
  float body_roll_rate = 0, body_pitch_rate = 0, body_yaw_rate = 0;
  float thrust = 0;
  std::uint8_t type_mask = 0;
  template <class S, class IO>
  static constexpr void fields(S& s, IO& io) {
    io("time_boot_ms", s.time_boot_ms); io("q", s.q); io("body_roll_rate", s.body_roll_rate); io("body_pitch_rate", s.body_pitch_rate);
    io("body_yaw_rate", s.body_yaw_rate); io("thrust", s.thrust); io("type_mask", s.type_mask);
  }
};

/// SET_POSITION_TARGET_LOCAL_NED type_mask bits (a set bit means "ignore").
namespace position_target_mask {
inline constexpr std::uint16_t kIgnoreX = 1, kIgnoreY = 2, kIgnoreZ = 4, kIgnoreVx = 8,
                               kIgnoreVy = 16, kIgnoreVz = 32, kIgnoreAx = 64, kIgnoreAy = 128,
                               kIgnoreAz = 256, kForceSet = 512, kIgnoreYaw = 1024,
                               kIgnoreYawRate = 2048;
}

/// Position / velocity / acceleration set-point in a local frame (MAV_FRAME).
struct SetPositionTargetLocalNed {
  static constexpr std::uint32_t kId = 84;
  static constexpr std::uint8_t kCrcExtra = 143;
  static constexpr std::size_t kBaseLength = 53, kLength = 53;
  static constexpr std::string_view kName = "SET_POSITION_TARGET_LOCAL_NED";
  std::uint32_t time_boot_ms = 0;
  float x = 0, y = 0, z = 0;
  float vx = 0, vy = 0, vz = 0;
  float afx = 0, afy = 0, afz = 0;
  float yaw = 0, yaw_rate = 0;
  std::uint16_t type_mask = 0;  ///< position_target_mask bits
  std::uint8_t target_system = 0, target_component = 0;
  std::uint8_t coordinate_frame = 0;  ///< MAV_FRAME (1 = LOCAL_NED)
  template <class S, class IO>
  static constexpr void fields(S& s, IO& io) {
    io("time_boot_ms", s.time_boot_ms); io("x", s.x); io("y", s.y); io("z", s.z); io("vx", s.vx); io("vy", s.vy); io("vz", s.vz); io("afx", s.afx);
    io("afy", s.afy); io("afz", s.afz); io("yaw", s.yaw); io("yaw_rate", s.yaw_rate); io("type_mask", s.type_mask); io("target_system", s.target_system);
    io("target_component", s.target_component); io("coordinate_frame", s.coordinate_frame);
  }
};

/// IMU readings in the body frame FRD: specific force [m/s²], rates [rad/s], field [gauss].
struct HighresImu {
  static constexpr std::uint32_t kId = 105;
  static constexpr std::uint8_t kCrcExtra = 93;
  static constexpr std::size_t kBaseLength = 62, kLength = 63;
  static constexpr std::string_view kName = "HIGHRES_IMU";
  std::uint64_t time_usec = 0;  ///< [µs] since boot (or UNIX epoch)
  float xacc = 0, yacc = 0, zacc = 0;
  float xgyro = 0, ygyro = 0, zgyro = 0;
  float xmag = 0, ymag = 0, zmag = 0;
  float abs_pressure = 0, diff_pressure = 0;  ///< [hPa]
  float pressure_alt = 0, temperature = 0;    ///< [m], [°C]
  std::uint16_t fields_updated = 0;  ///< bit 0–2 acc, 3–5 gyro, …
  std::uint8_t id = 0;               ///< [ext] IMU instance
  template <class S, class IO>
  static constexpr void fields(S& s, IO& io) {
    io("time_usec", s.time_usec); io("xacc", s.xacc); io("yacc", s.yacc); io("zacc", s.zacc); io("xgyro", s.xgyro); io("ygyro", s.ygyro); io("zgyro", s.zgyro);
    io("xmag", s.xmag); io("ymag", s.ymag); io("zmag", s.zmag); io("abs_pressure", s.abs_pressure); io("diff_pressure", s.diff_pressure);
    io("pressure_alt", s.pressure_alt); io("temperature", s.temperature); io("fields_updated", s.fields_updated); io("id", s.id);
  }
};

/// Time synchronisation: a request carries tc1 = 0 and ts1 = the requester's time [ns]; the
/// answer carries tc1 = the answerer's time [ns] and echoes ts1.
struct Timesync {
  static constexpr std::uint32_t kId = 111;
  static constexpr std::uint8_t kCrcExtra = 34;
  static constexpr std::size_t kBaseLength = 16, kLength = 18;
  static constexpr std::string_view kName = "TIMESYNC";
  std::int64_t tc1 = 0;
  std::int64_t ts1 = 0;
  std::uint8_t target_system = 0, target_component = 0;  ///< [ext]
  template <class S, class IO>
  static constexpr void fields(S& s, IO& io) {
    io("tc1", s.tc1); io("ts1", s.ts1); io("target_system", s.target_system); io("target_component", s.target_component);
  }
};

/// Reads one parameter by name (param_index = −1) or index.
struct ParamRequestRead {
  static constexpr std::uint32_t kId = 20;
  static constexpr std::uint8_t kCrcExtra = 214;
  static constexpr std::size_t kBaseLength = 20, kLength = 20;
  static constexpr std::string_view kName = "PARAM_REQUEST_READ";
  std::int16_t param_index = -1;
  std::uint8_t target_system = 0, target_component = 0;
  std::array<char, 16> param_id{};  ///< NUL-terminated unless 16 characters long
  template <class S, class IO>
  static constexpr void fields(S& s, IO& io) {
    io("param_index", s.param_index); io("target_system", s.target_system); io("target_component", s.target_component); io("param_id", s.param_id);
  }
};

/// A parameter's value (the answer to PARAM_REQUEST_READ).
struct ParamValue {
  static constexpr std::uint32_t kId = 22;
  static constexpr std::uint8_t kCrcExtra = 220;
  static constexpr std::size_t kBaseLength = 25, kLength = 25;
  static constexpr std::string_view kName = "PARAM_VALUE";
  float param_value = 0;  ///< the value's bytes; an integer parameter's bytes in the float (PX4)
                          ///< or the integer converted to float (ArduPilot)
  std::uint16_t param_count = 0, param_index = 0;
  std::array<char, 16> param_id{};
  std::uint8_t param_type = 0;  ///< MAV_PARAM_TYPE
  template <class S, class IO>
  static constexpr void fields(S& s, IO& io) {
    io("param_value", s.param_value); io("param_count", s.param_count); io("param_index", s.param_index); io("param_id", s.param_id); io("param_type", s.param_type);
  }
};

/// A line of text for the operator (up to 50 characters per chunk).
struct Statustext {
  static constexpr std::uint32_t kId = 253;
  static constexpr std::uint8_t kCrcExtra = 83;
  static constexpr std::size_t kBaseLength = 51, kLength = 54;
  static constexpr std::string_view kName = "STATUSTEXT";
  std::uint8_t severity = 0;     ///< MAV_SEVERITY
  std::array<char, 50> text{};   ///< NUL-terminated unless 50 characters long
  std::uint16_t id = 0;          ///< [ext] message id for chunked texts (0: single chunk)
  std::uint8_t chunk_seq = 0;    ///< [ext]
  template <class S, class IO>
  static constexpr void fields(S& s, IO& io) {
    io("severity", s.severity); io("text", s.text); io("id", s.id); io("chunk_seq", s.chunk_seq);
  }
};

/// Odometry: pose and twist in frame_id / child_frame_id (MAV_FRAME), with covariances.
struct Odometry {
  static constexpr std::uint32_t kId = 331;
  static constexpr std::uint8_t kCrcExtra = 91;
  static constexpr std::size_t kBaseLength = 230, kLength = 233;
  static constexpr std::string_view kName = "ODOMETRY";
  std::uint64_t time_usec = 0;  ///< [µs]
  float x = 0, y = 0, z = 0;    ///< [m]
  std::array<float, 4> q{1, 0, 0, 0};  ///< (w, x, y, z)
  float vx = 0, vy = 0, vz = 0;  ///< [m/s]
  float rollspeed = 0, pitchspeed = 0, yawspeed = 0;  ///< [rad/s]
  std::array<float, 21> pose_covariance{};      ///< upper triangle; first NaN: unknown
  std::array<float, 21> velocity_covariance{};
  std::uint8_t frame_id = 0, child_frame_id = 0;  ///< MAV_FRAME (LOCAL_NED = 1, BODY_FRD = 12)
  std::uint8_t reset_counter = 0;  ///< [ext]
  std::uint8_t estimator_type = 0; ///< [ext] MAV_ESTIMATOR_TYPE
  std::int8_t quality = 0;         ///< [ext] [%], −1 failed, 0 unknown
  template <class S, class IO>
  static constexpr void fields(S& s, IO& io) {
    io("time_usec", s.time_usec); io("x", s.x); io("y", s.y); io("z", s.z); io("q", s.q); io("vx", s.vx); io("vy", s.vy); io("vz", s.vz);
    io("rollspeed", s.rollspeed); io("pitchspeed", s.pitchspeed); io("yawspeed", s.yawspeed); io("pose_covariance", s.pose_covariance);
    io("velocity_covariance", s.velocity_covariance); io("frame_id", s.frame_id); io("child_frame_id", s.child_frame_id); io("reset_counter", s.reset_counter);
    io("estimator_type", s.estimator_type); io("quality", s.quality);
  }
};

/// Every message type above, for code that handles them all alike (tables, tests).
using MessageTypes = std::tuple<Heartbeat, ParamRequestRead, ParamValue, Attitude, AttitudeQuaternion,
                                LocalPositionNed, CommandLong, CommandAck, SetAttitudeTarget, AttitudeTarget,
                                SetPositionTargetLocalNed, HighresImu, Timesync, Statustext, Odometry>;

/// What the parser needs to know of a message to check a frame: its CRC_EXTRA and lengths.
struct MessageInfo {
  std::uint32_t id;
  std::uint8_t crc_extra;
  std::uint8_t base_length;
  std::uint8_t length;
  std::string_view name;
};

/// The messages above, by id; nullptr for an id slung does not know.
const MessageInfo* findMessage(std::uint32_t msgid) noexcept;
/// All of them, in increasing id.
std::span<const MessageInfo> knownMessages() noexcept;

/// Copies `text` into a fixed char field (truncated to N, NUL-padded).
template <std::size_t N>
void setText(std::array<char, N>& field, std::string_view text) noexcept {
  field.fill('\0');
  for (std::size_t i = 0; i < N && i < text.size(); ++i) field[i] = text[i];
}
/// The text of a fixed char field, up to its first NUL.
template <std::size_t N>
std::string_view getText(const std::array<char, N>& field) noexcept {
  std::size_t n = 0;
  while (n < N && field[n] != '\0') ++n;
  return {field.data(), n};
}

}  // namespace slung::mavlink
