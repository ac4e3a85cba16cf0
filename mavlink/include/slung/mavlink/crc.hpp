#pragma once
// CRC-16/MCRF4XX (the "X.25" checksum of MAVLink): polynomial 0x1021 reflected, initial value
// 0xFFFF, no final XOR. A v2 frame's checksum runs over every byte after the magic (header and
// payload as sent), then over the message's CRC_EXTRA byte, which ties the checksum to the
// message's field layout: a sender and receiver that disagree on the layout fail the check.
#include <cstddef>
#include <cstdint>
#include <span>

namespace slung::mavlink {

inline constexpr std::uint16_t kCrcInit = 0xFFFF;

/// Accumulates one byte into `crc`.
constexpr std::uint16_t crcAccumulate(std::uint8_t byte, std::uint16_t crc) noexcept {
  std::uint8_t t = static_cast<std::uint8_t>(byte ^ (crc & 0xFF));
  t = static_cast<std::uint8_t>(t ^ (t << 4));
  return static_cast<std::uint16_t>((crc >> 8) ^ (t << 8) ^ (t << 3) ^ (t >> 4));
}

/// Accumulates `bytes` into `crc`.
constexpr std::uint16_t crcAccumulate(std::span<const std::uint8_t> bytes, std::uint16_t crc) noexcept {
  for (const std::uint8_t b : bytes) crc = crcAccumulate(b, crc);
  return crc;
}

/// CRC of `bytes` from kCrcInit.
constexpr std::uint16_t crc16(std::span<const std::uint8_t> bytes) noexcept {
  return crcAccumulate(bytes, kCrcInit);
}

}  // namespace slung::mavlink
