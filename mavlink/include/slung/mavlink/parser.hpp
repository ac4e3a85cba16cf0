#pragma once
// Streaming MAVLink v2 parser. Bytes go in as they arrive (a UDP datagram, a serial read); every
// complete frame of a known message (messages.hpp) whose checksum holds comes out, zero-filled
// to 255 bytes. Everything else is counted and dropped, never thrown:
//  - bytes outside any frame (line noise, a partial frame at start-up);
//  - candidate frames whose checksum fails, or whose id slung does not know (the CRC_EXTRA is
//    unknown, so the checksum cannot be checked): the parser drops one byte and searches for
//    the next magic byte inside, so a corrupted or truncated frame costs only itself, never the
//    valid frame that follows it;
//  - valid v1 frames (magic 0xFE) are skipped whole;
//  - signed frames (slung checks no signatures) and frames with unknown incompat flags.
// The parser owns a fixed buffer of twice the largest frame: it never allocates.
#include "slung/mavlink/frame.hpp"

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

namespace slung::mavlink {

struct ParserStats {
  std::uint64_t bytes = 0;             ///< bytes fed in
  std::uint64_t frames = 0;            ///< v2 frames delivered
  std::uint64_t crc_errors = 0;        ///< candidates of a known id whose checksum failed
  std::uint64_t unknown_msgid = 0;     ///< candidates of an id slung does not know
  std::uint64_t v1_frames = 0;         ///< valid v1 frames skipped
  std::uint64_t signed_dropped = 0;    ///< valid signed frames dropped
  std::uint64_t incompat_dropped = 0;  ///< valid frames with an unknown incompat flag dropped
  std::uint64_t truncated = 0;         ///< frames cut short by the end of a datagram
  std::uint64_t garbage_bytes = 0;     ///< bytes skipped between frames
  /// Everything that was not a delivered frame or a skipped v1 frame.
  std::uint64_t malformed() const noexcept {
    return crc_errors + unknown_msgid + signed_dropped + incompat_dropped + truncated;
  }
};

class Parser {
 public:
  /// Feeds `bytes`; calls `on_frame(const Frame&)` for every valid frame, in order. With
  /// `end_of_datagram`, the bytes are a whole datagram (UDP): a frame still incomplete at its end
  /// is truncated (counted) and the bytes after its magic are searched for frames at once,
  /// instead of waiting for more. noexcept as long as `on_frame` is.
  template <class OnFrame>
  void parse(std::span<const std::uint8_t> bytes, OnFrame&& on_frame, bool end_of_datagram = false) {
    while (!bytes.empty()) {
      const std::size_t taken = fill(bytes);
      bytes = bytes.subspan(taken);
      while (next()) on_frame(frame_);
    }
    if (end_of_datagram) {
      while (size_ > 0) {
        if (next()) {
          on_frame(frame_);
        } else if (size_ > 0) {
          ++stats_.truncated;
          consume(1);
        }
      }
    }
  }

  const ParserStats& stats() const noexcept { return stats_; }
  /// Bytes held back waiting for the rest of a frame.
  std::size_t pending() const noexcept { return size_; }
  /// Drops pending bytes and zeroes the counters.
  void reset() noexcept;

 private:
  std::size_t fill(std::span<const std::uint8_t> bytes) noexcept;
  /// Delivers the next frame into frame_; false when more bytes are needed.
  bool next() noexcept;
  void consume(std::size_t n) noexcept;
  const std::uint8_t* data() const noexcept { return buffer_.data() + start_; }

  std::array<std::uint8_t, 2 * kMaxFrameLength> buffer_{};
  std::size_t start_ = 0;
  std::size_t size_ = 0;
  Frame frame_;
  ParserStats stats_;
};

}  // namespace slung::mavlink
