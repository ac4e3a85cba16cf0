#include "slung/mavlink/parser.hpp"

#include <algorithm>
#include <cstring>

namespace slung::mavlink {

void Parser::reset() noexcept {
  start_ = size_ = 0;
  stats_ = {};
}

std::size_t Parser::fill(std::span<const std::uint8_t> bytes) noexcept {
  if (start_ > 0 && start_ + size_ + bytes.size() > buffer_.size()) {
    std::memmove(buffer_.data(), buffer_.data() + start_, size_);
    start_ = 0;
  }
  const std::size_t n = std::min(bytes.size(), buffer_.size() - start_ - size_);
  std::memcpy(buffer_.data() + start_ + size_, bytes.data(), n);
  size_ += n;
  stats_.bytes += n;
  return n;
}

void Parser::consume(std::size_t n) noexcept {
  start_ += n;
  size_ -= n;
  if (size_ == 0) start_ = 0;
}

bool Parser::next() noexcept {
  while (size_ > 0) {
    // Skip to the next magic byte.
    const std::uint8_t* p = data();
    std::size_t skip = 0;
    while (skip < size_ && p[skip] != kMagicV2 && p[skip] != kMagicV1) ++skip;
    if (skip > 0) {
      stats_.garbage_bytes += skip;
      consume(skip);
      continue;
    }

    if (p[0] == kMagicV1) {
      if (size_ < kHeaderLengthV1) return false;
      const std::size_t len = p[1];
      const std::size_t frame_len = kHeaderLengthV1 + len + kChecksumLength;
      if (size_ < frame_len) return false;
      const MessageInfo* info = findMessage(p[5]);
      if (info != nullptr) {
        std::uint16_t crc = crcAccumulate(std::span<const std::uint8_t>(p + 1, kHeaderLengthV1 - 1 + len), kCrcInit);
        crc = crcAccumulate(info->crc_extra, crc);
        const std::uint16_t got = static_cast<std::uint16_t>(p[frame_len - 2] | (p[frame_len - 1] << 8));
        if (crc == got) {
          ++stats_.v1_frames;
          consume(frame_len);
          continue;
        }
      }
      // Not a frame we can confirm: the 0xFE was noise (or an unknown v1 message).
      ++stats_.garbage_bytes;
      consume(1);
      continue;
    }

    if (size_ < kHeaderLength) return false;
    const std::size_t len = p[1];
    const std::uint8_t incompat = p[2];
    const bool is_signed = (incompat & kIncompatSigned) != 0;
    const std::size_t frame_len = kHeaderLength + len + kChecksumLength + (is_signed ? kSignatureLength : 0);
    if (size_ < frame_len) return false;
    const std::uint32_t msgid = static_cast<std::uint32_t>(p[7]) | (static_cast<std::uint32_t>(p[8]) << 8) |
                                (static_cast<std::uint32_t>(p[9]) << 16);
    const MessageInfo* info = findMessage(msgid);
    if (info == nullptr) {
      ++stats_.unknown_msgid;
      consume(1);
      continue;
    }
    std::uint16_t crc = crcAccumulate(std::span<const std::uint8_t>(p + 1, kHeaderLength - 1 + len), kCrcInit);
    crc = crcAccumulate(info->crc_extra, crc);
    const std::size_t crc_at = kHeaderLength + len;
    const std::uint16_t got = static_cast<std::uint16_t>(p[crc_at] | (p[crc_at + 1] << 8));
    if (crc != got) {
      ++stats_.crc_errors;
      consume(1);
      continue;
    }
    if ((incompat & ~kIncompatSigned) != 0) {
      ++stats_.incompat_dropped;
      consume(frame_len);
      continue;
    }
    if (is_signed) {
      ++stats_.signed_dropped;
      consume(frame_len);
      continue;
    }
    frame_.len = static_cast<std::uint8_t>(len);
    frame_.incompat_flags = incompat;
    frame_.compat_flags = p[3];
    frame_.seq = p[4];
    frame_.sysid = p[5];
    frame_.compid = p[6];
    frame_.msgid = msgid;
    std::memcpy(frame_.payload.data(), p + kHeaderLength, len);
    std::memset(frame_.payload.data() + len, 0, frame_.payload.size() - len);
    ++stats_.frames;
    consume(frame_len);
    return true;
  }
  return false;
}

}  // namespace slung::mavlink
