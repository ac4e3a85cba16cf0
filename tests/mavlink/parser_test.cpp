// The streaming parser: what it drops, what it counts, how it finds the next frame, and that
// it allocates nothing.
#include "message_visit.hpp"

#include "alloc_counter.hpp"
#include "slung/mavlink/frame.hpp"
#include "slung/mavlink/parser.hpp"

#include <gtest/gtest.h>

#include <vector>

namespace slung::mavlink {
namespace {

std::vector<std::uint8_t> frameBytes(const auto& msg, std::uint8_t seq = 0, std::uint8_t sysid = 1,
                                     std::uint8_t compid = 1) {
  std::array<std::uint8_t, kMaxFrameLength> buf{};
  const std::size_t n = writeFrame(std::remove_cvref_t<decltype(msg)>::kId,
                                   std::remove_cvref_t<decltype(msg)>::kCrcExtra,
                                   [&] {
                                     std::array<std::uint8_t, std::remove_cvref_t<decltype(msg)>::kLength> p{};
                                     encodePayload(msg, p);
                                     return p;
                                   }(),
                                   seq, sysid, compid, buf);
  return {buf.begin(), buf.begin() + static_cast<long>(n)};
}

/// A v1 frame (magic 0xFE, 8-bit id, no flags): 6-byte header, payload, CRC with CRC_EXTRA.
std::vector<std::uint8_t> v1Frame(const Heartbeat& hb) {
  std::array<std::uint8_t, Heartbeat::kLength> p{};
  encodePayload(hb, p);
  std::vector<std::uint8_t> f{kMagicV1, static_cast<std::uint8_t>(p.size()), 0, 1, 1, 0};
  f.insert(f.end(), p.begin(), p.end());
  std::uint16_t crc = crcAccumulate(std::span<const std::uint8_t>(f.data() + 1, f.size() - 1), kCrcInit);
  crc = crcAccumulate(Heartbeat::kCrcExtra, crc);
  f.push_back(static_cast<std::uint8_t>(crc & 0xFF));
  f.push_back(static_cast<std::uint8_t>(crc >> 8));
  return f;
}

struct Collect {
  std::vector<Frame> frames;
  void operator()(const Frame& f) { frames.push_back(f); }
};

Attitude attitude(std::uint32_t t) {
  Attitude a;
  a.time_boot_ms = t;
  a.roll = 0.1f;
  a.yaw = -2.0f;
  return a;
}

TEST(MavlinkParser, SkipsGarbageBetweenFrames) {
  std::vector<std::uint8_t> stream{0x00, 0x13, 0x37, 0xFD};  // a stray magic with no frame after it
  for (int i = 0; i < 3; ++i) {
    const auto f = frameBytes(attitude(100 + i), static_cast<std::uint8_t>(i));
    stream.insert(stream.end(), f.begin(), f.end());
    stream.insert(stream.end(), {0xAA, 0x55});
  }
  Parser p;
  Collect c;
  p.parse(stream, c, true);
  ASSERT_EQ(c.frames.size(), 3u);
  for (int i = 0; i < 3; ++i) {
    Attitude a;
    ASSERT_TRUE(decode(c.frames[i], a));
    EXPECT_EQ(a.time_boot_ms, 100u + i);
  }
  EXPECT_EQ(p.stats().frames, 3u);
  EXPECT_GT(p.stats().garbage_bytes, 0u);
  EXPECT_EQ(p.pending(), 0u);
}

TEST(MavlinkParser, ByteByByteGivesTheSameFrames) {
  std::vector<std::uint8_t> stream;
  for (int i = 0; i < 20; ++i) {
    const auto f = frameBytes(attitude(i), static_cast<std::uint8_t>(i));
    stream.insert(stream.end(), f.begin(), f.end());
  }
  Parser p;
  Collect c;
  for (const std::uint8_t b : stream) p.parse(std::span<const std::uint8_t>(&b, 1), c);
  EXPECT_EQ(c.frames.size(), 20u);
  EXPECT_EQ(p.stats().malformed(), 0u);
}

TEST(MavlinkParser, V1FramesAreSkippedWhole) {
  Heartbeat hb;
  hb.custom_mode = 0xFDFDFDFD;  // magic bytes inside the v1 frame must not start a v2 candidate
  std::vector<std::uint8_t> stream = v1Frame(hb);
  const auto v2 = frameBytes(attitude(5));
  stream.insert(stream.end(), v2.begin(), v2.end());
  Parser p;
  Collect c;
  p.parse(stream, c, true);
  ASSERT_EQ(c.frames.size(), 1u);
  EXPECT_EQ(c.frames[0].msgid, Attitude::kId);
  EXPECT_EQ(p.stats().v1_frames, 1u);
  EXPECT_EQ(p.stats().malformed(), 0u);
}

TEST(MavlinkParser, ACorruptFrameCostsOnlyItself) {
  auto bad = frameBytes(attitude(1));
  bad[14] ^= 0x40;  // a payload bit: the checksum fails
  const auto good = frameBytes(attitude(2), 1);
  std::vector<std::uint8_t> stream = bad;
  stream.insert(stream.end(), good.begin(), good.end());
  Parser p;
  Collect c;
  p.parse(stream, c);
  ASSERT_EQ(c.frames.size(), 1u);
  Attitude a;
  ASSERT_TRUE(decode(c.frames[0], a));
  EXPECT_EQ(a.time_boot_ms, 2u);
  EXPECT_EQ(p.stats().crc_errors, 1u);
}

TEST(MavlinkParser, AFrameCutShortDoesNotSwallowTheNextOne) {
  // On a serial line: half a frame, then a whole one. The half frame's length field reaches into
  // the next frame; its checksum fails there and the parser finds the next frame's magic.
  const auto first = frameBytes(attitude(1));
  const auto second = frameBytes(attitude(2), 1);
  std::vector<std::uint8_t> stream(first.begin(), first.begin() + 15);
  stream.insert(stream.end(), second.begin(), second.end());
  Parser p;
  Collect c;
  p.parse(stream, c);
  ASSERT_EQ(c.frames.size(), 1u);
  EXPECT_EQ(c.frames[0].seq, 1);
}

TEST(MavlinkParser, EndOfDatagramResolvesAPartialFrameAtOnce) {
  const auto f = frameBytes(attitude(1));
  Parser p;
  Collect c;
  p.parse(std::span<const std::uint8_t>(f.data(), f.size() - 3), c, true);
  EXPECT_TRUE(c.frames.empty());
  EXPECT_EQ(p.pending(), 0u);
  EXPECT_EQ(p.stats().truncated, 1u);
  p.parse(f, c, true);  // the next datagram is parsed on its own
  EXPECT_EQ(c.frames.size(), 1u);
}

TEST(MavlinkParser, SignedAndUnknownFlagFramesAreDroppedAndCounted) {
  auto signed_frame = frameBytes(attitude(1));
  signed_frame[2] = kIncompatSigned;
  // Re-checksum with the flag set, then append a (fake) 13-byte signature.
  const std::size_t crc_at = signed_frame.size() - 2;
  std::uint16_t crc = crcAccumulate(std::span<const std::uint8_t>(signed_frame.data() + 1, crc_at - 1), kCrcInit);
  crc = crcAccumulate(Attitude::kCrcExtra, crc);
  signed_frame[crc_at] = static_cast<std::uint8_t>(crc & 0xFF);
  signed_frame[crc_at + 1] = static_cast<std::uint8_t>(crc >> 8);
  signed_frame.insert(signed_frame.end(), 13, 0xFD);
  auto flagged = frameBytes(attitude(2));
  flagged[2] = 0x02;
  crc = crcAccumulate(std::span<const std::uint8_t>(flagged.data() + 1, crc_at - 1), kCrcInit);
  crc = crcAccumulate(Attitude::kCrcExtra, crc);
  flagged[crc_at] = static_cast<std::uint8_t>(crc & 0xFF);
  flagged[crc_at + 1] = static_cast<std::uint8_t>(crc >> 8);
  std::vector<std::uint8_t> stream = signed_frame;
  stream.insert(stream.end(), flagged.begin(), flagged.end());
  const auto good = frameBytes(attitude(3));
  stream.insert(stream.end(), good.begin(), good.end());
  Parser p;
  Collect c;
  p.parse(stream, c, true);
  ASSERT_EQ(c.frames.size(), 1u);
  EXPECT_EQ(p.stats().signed_dropped, 1u);
  EXPECT_EQ(p.stats().incompat_dropped, 1u);
}

TEST(MavlinkParser, UnknownMessageIdsAreCountedNotDelivered) {
  std::array<std::uint8_t, kMaxFrameLength> buf{};
  const std::array<std::uint8_t, 31> sys_status{1, 2, 3};
  const std::size_t n = writeFrame(1, 124, sys_status, 0, 1, 1, buf);
  Parser p;
  Collect c;
  p.parse(std::span<const std::uint8_t>(buf.data(), n), c, true);
  EXPECT_TRUE(c.frames.empty());
  EXPECT_EQ(p.stats().unknown_msgid, 1u);
}

TEST(MavlinkParser, ZeroLengthPayloadDecodesAsAllZero) {
  // node-mavlink truncates an all-zero payload to nothing (the C library keeps one byte).
  std::array<std::uint8_t, kMaxFrameLength> buf{};
  const std::size_t n = writeFrame(Attitude::kId, Attitude::kCrcExtra, {}, 0, 1, 1, buf);
  ASSERT_EQ(buf[1], 0);
  Parser p;
  Collect c;
  p.parse(std::span<const std::uint8_t>(buf.data(), n), c, true);
  ASSERT_EQ(c.frames.size(), 1u);
  Attitude a = attitude(9);
  ASSERT_TRUE(decode(c.frames[0], a));
  EXPECT_EQ(a.time_boot_ms, 0u);
  EXPECT_EQ(a.yaw, 0.0f);
}

TEST(MavlinkParser, ParsingAllocatesNothing) {
  std::vector<std::uint8_t> stream;
  std::mt19937_64 rng(3);
  for (int i = 0; i < 200; ++i) {
    const auto f = frameBytes(test::randomMessage<Odometry>(rng), static_cast<std::uint8_t>(i));
    stream.insert(stream.end(), f.begin(), f.end());
    stream.push_back(static_cast<std::uint8_t>(rng()));
  }
  Parser p;
  std::size_t frames = 0;
  Odometry o;
  slung::test::AllocationScope scope;
  p.parse(stream, [&](const Frame& f) { frames += decode(f, o) ? 1 : 0; }, true);
  EXPECT_EQ(scope.count(), 0u);
  EXPECT_EQ(frames, 200u);
}

}  // namespace
}  // namespace slung::mavlink
