// A million frames of every known message, a third of them damaged (cut short, bit-flipped,
// buried in noise), fed to the parser in random chunks as a serial line delivers them. The
// parser must not crash (run it under the sanitizers), must deliver every intact frame except
// those a false accept overlaps, and may accept a damaged candidate only at the CRC's odds (one
// that reaches the 16-bit check passes it with probability 2⁻¹⁶; after a damaged frame the
// parser searches its bytes for the next magic, so one damaged frame can make several
// candidates, most of them before the next frame's low-entropy header).
#include "slung/mavlink/frame.hpp"
#include "slung/mavlink/parser.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cstring>
#include <deque>
#include <random>
#include <vector>

namespace slung::mavlink {
namespace {

struct Expected {
  bool damaged;  // may or may not arrive (e.g. cut short by its last CRC byte, which the next
                 // frame's magic replaced by chance: the frame's content is still what was sent)
  std::uint32_t msgid;
  std::uint8_t seq, sysid, compid, len;
  std::array<std::uint8_t, kMaxPayloadLength> payload;
};

bool matches(const Frame& f, const Expected& e) {
  return f.msgid == e.msgid && f.seq == e.seq && f.sysid == e.sysid && f.compid == e.compid &&
         f.len == e.len && std::memcmp(f.payload.data(), e.payload.data(), e.len) == 0;
}

TEST(MavlinkParserFuzz, MillionFramesNoFalseAcceptBeyondCrcOddsAndResync) {
  constexpr long kFrames = 1'000'000;
  std::mt19937_64 rng(2024);
  const auto known = knownMessages();
  Parser parser;
  std::deque<Expected> expected;
  long intact = 0, damaged = 0, delivered_ok = 0, recovered = 0, false_accepts = 0, missed = 0;

  // A delivered frame must be one that was sent, as it was sent: the next intact frame, or one
  // a little later (intact frames a false accept swallowed), or a damaged one whose content
  // survived. Anything else is a false accept.
  auto on_frame = [&](const Frame& f) {
    int intact_seen = 0;
    for (std::size_t k = 0; k < expected.size() && intact_seen < 4; ++k) {
      if (matches(f, expected[k])) {
        for (std::size_t j = 0; j < k; ++j) missed += expected[j].damaged ? 0 : 1;
        (expected[k].damaged ? recovered : delivered_ok) += 1;
        expected.erase(expected.begin(), expected.begin() + static_cast<long>(k) + 1);
        return;
      }
      intact_seen += expected[k].damaged ? 0 : 1;
    }
    ++false_accepts;
  };

  std::vector<std::uint8_t> chunk;
  std::array<std::uint8_t, kMaxFrameLength> buf{};
  std::array<std::uint8_t, kMaxPayloadLength> payload{};
  for (long i = 0; i < kFrames; ++i) {
    const MessageInfo& info = known[rng() % known.size()];
    // A payload as a sender truncates it: 1 … full length bytes, the last one non-zero.
    const std::size_t len = 1 + rng() % info.length;
    for (std::size_t b = 0; b < len; ++b) payload[b] = static_cast<std::uint8_t>(rng());
    if (payload[len - 1] == 0) payload[len - 1] = 1;
    const auto seq = static_cast<std::uint8_t>(i);
    const auto sysid = static_cast<std::uint8_t>(rng() % 4);
    const auto compid = static_cast<std::uint8_t>(rng() % 4);
    std::size_t n = writeFrame(info.id, info.crc_extra, std::span<const std::uint8_t>(payload.data(), len), seq,
                               sysid, compid, buf);
    const unsigned kind = rng() % 100;
    Expected e{kind >= 67, info.id, seq, sysid, compid, static_cast<std::uint8_t>(len), {}};
    std::copy_n(payload.begin(), len, e.payload.begin());
    expected.push_back(e);
    if (kind < 67) {
      ++intact;
    } else {
      ++damaged;
      if (kind < 78) {
        n = 1 + rng() % (n - 1);  // cut short
      } else if (kind < 89) {
        // 1–3 distinct bits (two flips of one bit would give the intact frame back).
        const std::size_t flips = 1 + rng() % 3;
        std::array<std::size_t, 3> bits{};
        for (std::size_t k = 0; k < flips; ++k) {
          do bits[k] = rng() % (8 * n);
          while (std::find(bits.begin(), bits.begin() + static_cast<long>(k), bits[k]) != bits.begin() + static_cast<long>(k));
          buf[bits[k] / 8] ^= static_cast<std::uint8_t>(1u << (bits[k] % 8));
        }
      } else {
        const std::size_t noise = 1 + rng() % 20;  // noise in place of the frame's head
        for (std::size_t k = 0; k < noise && k < n; ++k) buf[k] ^= static_cast<std::uint8_t>(1 + rng() % 255);
      }
    }
    chunk.insert(chunk.end(), buf.begin(), buf.begin() + static_cast<long>(n));
    if (chunk.size() > 4096 || i + 1 == kFrames) {
      // Deliver the bytes in random pieces, as reads from a serial port do.
      std::size_t at = 0;
      while (at < chunk.size()) {
        const std::size_t piece = std::min<std::size_t>(1 + rng() % 600, chunk.size() - at);
        parser.parse(std::span<const std::uint8_t>(chunk.data() + at, piece), on_frame, i + 1 == kFrames && at + piece == chunk.size());
        at += piece;
      }
      chunk.clear();
    }
  }
  for (const auto& e : expected) missed += e.damaged ? 0 : 1;

  // Every candidate of a known id that was not an intact frame went through the checksum: the
  // rejected ones (crc_errors) and the false accepts. Each passes with probability 2⁻¹⁶.
  const auto candidates = static_cast<double>(parser.stats().crc_errors + static_cast<std::uint64_t>(false_accepts));
  const double expected_false = candidates / 65536.0;
  std::printf("intact %ld, damaged %ld: delivered %ld, missed %ld, damaged but intact content %ld; %.0f "
              "damaged candidates checked, false accepts %ld (CRC odds: %.1f)\n",
              intact, damaged, delivered_ok, missed, recovered, candidates, false_accepts, expected_false);
  // The damage did reach the checksum (noise over a frame's head destroys its magic instead).
  EXPECT_GE(candidates, static_cast<double>(damaged) / 3);
  EXPECT_LE(static_cast<double>(false_accepts), 4.0 * expected_false + 8.0);
  // An intact frame is lost only under a false accept, or after a frame cut by its last CRC
  // byte whose checksum the next frame's magic completed (that frame took the magic with it).
  EXPECT_LE(missed, 2 * false_accepts + recovered);
  EXPECT_EQ(delivered_ok + missed, intact);
  EXPECT_EQ(parser.pending(), 0u);
  EXPECT_EQ(parser.stats().frames, static_cast<std::uint64_t>(delivered_ok + recovered + false_accepts));
}

}  // namespace
}  // namespace slung::mavlink
