#include "slung/mavlink/frame.hpp"

#include <algorithm>

namespace slung::mavlink {

static_assert(fieldBytes<Heartbeat>() == Heartbeat::kLength);
static_assert(fieldBytes<Attitude>() == Attitude::kLength);
static_assert(fieldBytes<AttitudeQuaternion>() == AttitudeQuaternion::kLength);
static_assert(fieldBytes<LocalPositionNed>() == LocalPositionNed::kLength);
static_assert(fieldBytes<CommandLong>() == CommandLong::kLength);
static_assert(fieldBytes<CommandAck>() == CommandAck::kLength);
static_assert(fieldBytes<SetAttitudeTarget>() == SetAttitudeTarget::kLength);
static_assert(fieldBytes<AttitudeTarget>() == AttitudeTarget::kLength);
static_assert(fieldBytes<SetPositionTargetLocalNed>() == SetPositionTargetLocalNed::kLength);
static_assert(fieldBytes<HighresImu>() == HighresImu::kLength);
static_assert(fieldBytes<Timesync>() == Timesync::kLength);
static_assert(fieldBytes<ParamRequestRead>() == ParamRequestRead::kLength);
static_assert(fieldBytes<ParamValue>() == ParamValue::kLength);
static_assert(fieldBytes<Statustext>() == Statustext::kLength);
static_assert(fieldBytes<Odometry>() == Odometry::kLength);

std::size_t truncatedLength(std::span<const std::uint8_t> payload) noexcept {
  std::size_t n = payload.size();
  while (n > 1 && payload[n - 1] == 0) --n;
  return n;
}

std::size_t writeFrame(std::uint32_t msgid, std::uint8_t crc_extra, std::span<const std::uint8_t> payload,
                       std::uint8_t seq, std::uint8_t sysid, std::uint8_t compid,
                       std::span<std::uint8_t, kMaxFrameLength> out) noexcept {
  const std::size_t len = std::min(truncatedLength(payload), kMaxPayloadLength);
  out[0] = kMagicV2;
  out[1] = static_cast<std::uint8_t>(len);
  out[2] = 0;  // incompat_flags: unsigned
  out[3] = 0;  // compat_flags
  out[4] = seq;
  out[5] = sysid;
  out[6] = compid;
  out[7] = static_cast<std::uint8_t>(msgid & 0xFF);
  out[8] = static_cast<std::uint8_t>((msgid >> 8) & 0xFF);
  out[9] = static_cast<std::uint8_t>((msgid >> 16) & 0xFF);
  std::copy_n(payload.begin(), len, out.begin() + kHeaderLength);
  std::uint16_t crc = crcAccumulate(std::span<const std::uint8_t>(out.data() + 1, kHeaderLength - 1 + len), kCrcInit);
  crc = crcAccumulate(crc_extra, crc);
  out[kHeaderLength + len] = static_cast<std::uint8_t>(crc & 0xFF);
  out[kHeaderLength + len + 1] = static_cast<std::uint8_t>(crc >> 8);
  return kHeaderLength + len + kChecksumLength;
}

}  // namespace slung::mavlink
