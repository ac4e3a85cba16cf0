#pragma once
// MAVLink v2 frames: encoding a typed message into bytes and decoding a received frame's
// payload back into one.
//
//   byte 0 magic 0xFD, 1 payload length, 2 incompat_flags, 3 compat_flags, 4 seq, 5 sysid,
//   6 compid, 7–9 msgid (24-bit little-endian), payload, CRC (uint16 LE), [13 signature bytes]
//
// The sender strips the payload's trailing zero bytes (keeping at least one); the receiver
// zero-fills to the message's full length, so a shorter (older) sender's extension fields read
// as zero. Encoding and decoding allocate nothing.
#include "slung/mavlink/crc.hpp"
#include "slung/mavlink/messages.hpp"
#include "slung/mavlink/wire.hpp"

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

namespace slung::mavlink {

inline constexpr std::uint8_t kMagicV2 = 0xFD;
inline constexpr std::uint8_t kMagicV1 = 0xFE;
inline constexpr std::size_t kHeaderLength = 10;    ///< v2, magic included
inline constexpr std::size_t kHeaderLengthV1 = 6;   ///< v1, magic included
inline constexpr std::size_t kChecksumLength = 2;
inline constexpr std::size_t kSignatureLength = 13;
inline constexpr std::size_t kMaxPayloadLength = 255;
inline constexpr std::size_t kMaxFrameLength = kHeaderLength + kMaxPayloadLength + kChecksumLength + kSignatureLength;
inline constexpr std::uint8_t kIncompatSigned = 0x01;  ///< the only incompat flag defined

/// A received (or to-be-sent) v2 frame. `payload` holds `len` bytes as sent, then zeros.
struct Frame {
  std::uint8_t len = 0;
  std::uint8_t incompat_flags = 0;
  std::uint8_t compat_flags = 0;
  std::uint8_t seq = 0;
  std::uint8_t sysid = 0;
  std::uint8_t compid = 0;
  std::uint32_t msgid = 0;  ///< 24 bits
  std::array<std::uint8_t, kMaxPayloadLength> payload{};
};

/// Length of `payload` once its trailing zeros are stripped (at least 1 unless empty).
std::size_t truncatedLength(std::span<const std::uint8_t> payload) noexcept;

/// Writes one unsigned v2 frame with the full-length `payload` (truncated here) into `out`;
/// returns the frame's length. `msgid` < 2²⁴, payload.size() ≤ 255.
std::size_t writeFrame(std::uint32_t msgid, std::uint8_t crc_extra, std::span<const std::uint8_t> payload,
                       std::uint8_t seq, std::uint8_t sysid, std::uint8_t compid,
                       std::span<std::uint8_t, kMaxFrameLength> out) noexcept;

/// Serialises a message's fields into `out` (its full length M::kLength); returns that length.
template <class M>
std::size_t encodePayload(const M& msg, std::span<std::uint8_t> out) noexcept {
  WireWriter w(out);
  M::fields(msg, w);
  return w.size();
}

/// Reads a message from a frame (zero-filled past the bytes sent). False, `out` untouched, when
/// the frame carries another message id.
template <class M>
bool decode(const Frame& frame, M& out) noexcept {
  if (frame.msgid != M::kId) return false;
  WireReader r(std::span<const std::uint8_t>(frame.payload.data(), M::kLength));
  M::fields(out, r);
  return true;
}

/// Encodes messages from one sender (system id, component id), numbering them with the
/// wrapping 8-bit sequence.
class Encoder {
 public:
  Encoder(std::uint8_t sysid, std::uint8_t compid) noexcept : sysid_(sysid), compid_(compid) {}

  /// Writes `msg` as a v2 frame into `out`; returns the frame's length.
  template <class M>
  std::size_t encode(const M& msg, std::span<std::uint8_t, kMaxFrameLength> out) noexcept {
    std::array<std::uint8_t, M::kLength> payload{};
    encodePayload(msg, payload);
    return writeFrame(M::kId, M::kCrcExtra, payload, seq_++, sysid_, compid_, out);
  }

  std::uint8_t sysid() const noexcept { return sysid_; }
  std::uint8_t compid() const noexcept { return compid_; }
  std::uint8_t nextSeq() const noexcept { return seq_; }

 private:
  std::uint8_t sysid_;
  std::uint8_t compid_;
  std::uint8_t seq_ = 0;
};

// Every struct's field list must add up to its declared length (checked at compile time).
template <class M>
constexpr std::size_t fieldBytes() {
  WireSizer s;
  M m{};
  M::fields(m, s);
  return s.size();
}

}  // namespace slung::mavlink
