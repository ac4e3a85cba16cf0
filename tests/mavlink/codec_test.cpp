// MAVLink v2 framing: the checksum, the reference frame from the notes, truncation and
// zero-fill, and every message through encode → parse → decode.
#include "message_visit.hpp"

#include "slung/mavlink/crc.hpp"
#include "slung/mavlink/frame.hpp"
#include "slung/mavlink/parser.hpp"

#include <gtest/gtest.h>

#include <array>
#include <string>
#include <vector>

namespace slung::mavlink {
namespace {

using test::fromHex;
using test::toHex;

std::vector<Frame> parseAll(std::span<const std::uint8_t> bytes, Parser& parser) {
  std::vector<Frame> frames;
  parser.parse(bytes, [&](const Frame& f) { frames.push_back(f); }, true);
  return frames;
}

TEST(MavlinkCrc, McrF4xxCheckValue) {
  // The catalogue check value of CRC-16/MCRF4XX over the ASCII digits "123456789".
  const std::string digits = "123456789";
  const std::uint16_t crc =
      crc16(std::span<const std::uint8_t>(reinterpret_cast<const std::uint8_t*>(digits.data()), digits.size()));
  EXPECT_EQ(crc, 0x6F91);
}

TEST(MavlinkFrame, HeartbeatMatchesTheReferenceBytes) {
  // The notes' check value: a GCS heartbeat from 255/190, seq 0.
  Heartbeat hb;
  hb.custom_mode = 0;
  hb.type = 6;
  hb.autopilot = 8;
  hb.base_mode = 0;
  hb.system_status = 3;
  hb.mavlink_version = 3;
  Encoder enc(255, 190);
  std::array<std::uint8_t, kMaxFrameLength> buf{};
  const std::size_t n = enc.encode(hb, buf);
  EXPECT_EQ(toHex(buf.data(), n), "fd09000000ffbe00000000000000060800030338c4");
  EXPECT_EQ(enc.nextSeq(), 1);
}

TEST(MavlinkFrame, TrailingZerosAreStrippedKeepingOneByte) {
  const std::array<std::uint8_t, 5> a{1, 2, 0, 0, 0};
  const std::array<std::uint8_t, 3> zeros{};
  EXPECT_EQ(truncatedLength(a), 2u);
  EXPECT_EQ(truncatedLength(zeros), 1u);
  CommandAck ack;  // extensions all zero: the frame carries the base fields only
  ack.command = mav_cmd::kDoSetMode;
  ack.result = mav_result::kDenied;
  std::array<std::uint8_t, kMaxFrameLength> buf{};
  Encoder enc(1, 1);
  const std::size_t n = enc.encode(ack, buf);
  EXPECT_EQ(buf[1], 3);  // 176 = 0xb0 0x00, result 2
  EXPECT_EQ(n, kHeaderLength + 3 + kChecksumLength);
}

TEST(MavlinkFrame, ExtensionsOfAShorterSenderReadAsZero) {
  // An older sender knows SET_ATTITUDE_TARGET without thrust_body: 39 bytes.
  SetAttitudeTarget full;
  full.q = {0.5f, 0.5f, -0.5f, 0.5f};
  full.thrust = 0.62f;
  full.type_mask = attitude_target_mask::kIgnoreRollRate;
  full.target_system = 1;
  full.target_component = 1;
  full.thrust_body = {0.1f, 0.2f, 0.3f};
  std::array<std::uint8_t, SetAttitudeTarget::kLength> payload{};
  encodePayload(full, payload);
  std::array<std::uint8_t, kMaxFrameLength> buf{};
  const std::size_t n = writeFrame(SetAttitudeTarget::kId, SetAttitudeTarget::kCrcExtra,
                                   std::span<const std::uint8_t>(payload.data(), SetAttitudeTarget::kBaseLength),
                                   7, 1, 1, buf);
  Parser parser;
  const auto frames = parseAll(std::span<const std::uint8_t>(buf.data(), n), parser);
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_EQ(frames[0].len, SetAttitudeTarget::kBaseLength);
  SetAttitudeTarget got;
  got.thrust_body = {9, 9, 9};
  ASSERT_TRUE(decode(frames[0], got));
  EXPECT_EQ(got.q, full.q);
  EXPECT_EQ(got.thrust, full.thrust);
  EXPECT_EQ(got.type_mask, full.type_mask);
  EXPECT_EQ(got.thrust_body, (std::array<float, 3>{0, 0, 0}));
}

TEST(MavlinkFrame, DecodeRefusesAnotherMessageId) {
  Frame f;
  f.msgid = Attitude::kId;
  Heartbeat hb;
  hb.custom_mode = 42;
  EXPECT_FALSE(decode(f, hb));
  EXPECT_EQ(hb.custom_mode, 42u);
}

TEST(MavlinkFrame, TwentyFourBitMessageIdRoundTrips) {
  Odometry o;
  o.x = 1.5f;
  std::array<std::uint8_t, kMaxFrameLength> buf{};
  Encoder enc(3, 4);
  const std::size_t n = enc.encode(o, buf);
  EXPECT_EQ(buf[7], 331 & 0xFF);
  EXPECT_EQ(buf[8], 331 >> 8);
  EXPECT_EQ(buf[9], 0);
  Parser parser;
  const auto frames = parseAll(std::span<const std::uint8_t>(buf.data(), n), parser);
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_EQ(frames[0].msgid, 331u);
  EXPECT_EQ(frames[0].sysid, 3);
  EXPECT_EQ(frames[0].compid, 4);
}

TEST(MavlinkMessages, TableHasEveryMessageWithItsLengths) {
  test::forEachMessageType([]<class M>() {
    const MessageInfo* info = findMessage(M::kId);
    ASSERT_NE(info, nullptr) << M::kName;
    EXPECT_EQ(info->crc_extra, M::kCrcExtra) << M::kName;
    EXPECT_EQ(info->length, M::kLength) << M::kName;
    EXPECT_EQ(info->base_length, M::kBaseLength) << M::kName;
    EXPECT_EQ(info->name, M::kName);
  });
  EXPECT_EQ(findMessage(1), nullptr);          // SYS_STATUS: not one of slung's
  EXPECT_EQ(findMessage(0xFFFFFF), nullptr);
  EXPECT_EQ(knownMessages().size(), std::tuple_size_v<MessageTypes>);
}

// Every message, with random fields and with truncated tails of every length, through the
// encoder, the parser and the decoder.
TEST(MavlinkMessages, EveryMessageRoundTrips) {
  std::mt19937_64 rng(12);
  test::forEachMessageType([&]<class M>() {
    for (std::size_t zero_tail = 0; zero_tail <= M::kLength; ++zero_tail) {
      const M sent = test::withZeroTail(test::randomMessage<M>(rng), zero_tail);
      std::array<std::uint8_t, kMaxFrameLength> buf{};
      Encoder enc(1, 1);
      const std::size_t n = enc.encode(sent, buf);
      const std::size_t expected_len = std::max<std::size_t>(1, M::kLength - zero_tail);
      // A random byte before the zeroed tail may itself be zero: at most that long.
      EXPECT_LE(buf[1], expected_len) << M::kName;
      Parser parser;
      const auto frames = parseAll(std::span<const std::uint8_t>(buf.data(), n), parser);
      ASSERT_EQ(frames.size(), 1u) << M::kName << " zero tail " << zero_tail;
      M got{};
      ASSERT_TRUE(decode(frames[0], got));
      EXPECT_EQ(test::toJson(got), test::toJson(sent)) << M::kName << " zero tail " << zero_tail;
    }
  });
}

TEST(MavlinkMessages, TextHelpersTruncateAndStopAtNul) {
  Statustext st;
  setText(st.text, "hover fallback: position 0.62 s old");
  EXPECT_EQ(getText(st.text), "hover fallback: position 0.62 s old");
  setText(st.text, std::string(60, 'x'));
  EXPECT_EQ(getText(st.text).size(), 50u);
}

}  // namespace
}  // namespace slung::mavlink
