// slung's codec against an independent implementation, node-mavlink (tests/mavlink/node,
// versions pinned in its package-lock.json, installed by scripts/setup.sh): every message,
// with random fields, all-zero, and with truncated tails (extensions dropped, fields cut in the
// middle) — slung encodes and node decodes, node encodes and slung decodes, field by field by
// common.xml name. Without node on the machine the tests are skipped, saying so.
#include "message_visit.hpp"

#include "slung/mavlink/frame.hpp"
#include "slung/mavlink/parser.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace slung::mavlink {
namespace {

namespace fs = std::filesystem;

const fs::path kNodeDir = fs::path(SLUNG_SOURCE_DIR) / "tests" / "mavlink" / "node";

struct Case {
  nlohmann::json fields;
  std::uint32_t msgid;
  std::string name;
  std::vector<std::uint8_t> frame;  // slung's encoding
  bool all_zero;
};

/// Every message: random, all zero, extensions cut off, and cut at a few random points.
std::vector<Case> makeCases() {
  std::vector<Case> cases;
  std::mt19937_64 rng(77);
  std::uint8_t seq = 0;
  test::forEachMessageType([&]<class M>() {
    std::vector<std::size_t> tails{0, M::kLength, M::kLength - M::kBaseLength, 1};
    for (int k = 0; k < 4; ++k) tails.push_back(rng() % M::kLength);
    for (const std::size_t tail : tails) {
      const M m = test::withZeroTail(test::randomMessage<M>(rng), tail);
      std::array<std::uint8_t, kMaxFrameLength> buf{};
      const std::size_t n = [&] {
        std::array<std::uint8_t, M::kLength> p{};
        encodePayload(m, p);
        return writeFrame(M::kId, M::kCrcExtra, p, seq, 42, 191, buf);
      }();
      std::array<std::uint8_t, M::kLength> p{};
      encodePayload(m, p);
      const bool all_zero = std::all_of(p.begin(), p.end(), [](std::uint8_t b) { return b == 0; });
      cases.push_back({test::toJson(m), M::kId, std::string(M::kName),
                       std::vector<std::uint8_t>(buf.begin(), buf.begin() + static_cast<long>(n)), all_zero});
      ++seq;
    }
  });
  return cases;
}

std::string nodeExecutable() { return SLUNG_NODE_EXECUTABLE; }

/// Runs crosscheck.cjs `mode` over `lines`; returns its output lines.
std::vector<std::string> runNode(const std::string& mode, const std::vector<std::string>& lines) {
  const std::string tag = "slung-node-" + mode + "-" + std::to_string(::getpid()) + "-" +
                          ::testing::UnitTest::GetInstance()->current_test_info()->name();
  const fs::path in = fs::temp_directory_path() / (tag + ".in");
  const fs::path out = fs::temp_directory_path() / (tag + ".out");
  {
    std::ofstream f(in);
    for (const auto& l : lines) f << l << '\n';
  }
  const std::string cmd = "'" + nodeExecutable() + "' '" + (kNodeDir / "crosscheck.cjs").string() + "' " + mode +
                          " < '" + in.string() + "' > '" + out.string() + "'";
  const int rc = std::system(cmd.c_str());
  std::vector<std::string> result;
  std::ifstream f(out);
  for (std::string l; std::getline(f, l);) {
    if (!l.empty()) result.push_back(l);
  }
  fs::remove(in);
  fs::remove(out);
  EXPECT_EQ(rc, 0) << cmd;
  return result;
}

class NodeCrossCheck : public ::testing::Test {
 protected:
  void SetUp() override {
    if (nodeExecutable().empty()) {
      GTEST_SKIP() << "node was not found when slung was configured: the node-mavlink cross-check "
                      "is skipped (scripts/setup.sh installs nodejs and npm)";
    }
    ASSERT_TRUE(fs::exists(kNodeDir / "node_modules" / "node-mavlink" / "package.json"))
        << "node is installed but node-mavlink is not: run scripts/setup.sh (npm ci in " << kNodeDir << ")";
  }
};

TEST_F(NodeCrossCheck, SlungEncodesNodeDecodes) {
  const auto cases = makeCases();
  std::vector<std::string> hex;
  for (const auto& c : cases) hex.push_back(test::toHex(c.frame.data(), c.frame.size()));
  const auto out = runNode("decode", hex);
  ASSERT_EQ(out.size(), cases.size());
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const auto j = nlohmann::json::parse(out[i]);
    const auto& c = cases[i];
    SCOPED_TRACE(c.name + " frame " + hex[i]);
    EXPECT_TRUE(j.at("crc_ok").get<bool>());
    EXPECT_EQ(j.at("msgid").get<std::uint32_t>(), c.msgid);
    EXPECT_EQ(j.at("len").get<int>(), c.frame[1]);
    EXPECT_EQ(j.at("sysid").get<int>(), 42);
    EXPECT_EQ(j.at("compid").get<int>(), 191);
    EXPECT_EQ(j.at("seq").get<int>(), c.frame[4]);
    EXPECT_EQ(j.at("fields"), c.fields);
  }
}

TEST_F(NodeCrossCheck, NodeEncodesSlungDecodes) {
  const auto cases = makeCases();
  std::vector<std::string> specs;
  for (const auto& c : cases) {
    specs.push_back(nlohmann::json{{"msgid", c.msgid}, {"seq", c.frame[4]}, {"sysid", 42}, {"compid", 191},
                                   {"fields", c.fields}}
                        .dump());
  }
  const auto out = runNode("encode", specs);
  ASSERT_EQ(out.size(), cases.size());
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const auto& c = cases[i];
    SCOPED_TRACE(c.name + " node frame " + out[i]);
    const auto bytes = test::fromHex(out[i]);
    Parser parser;
    std::vector<Frame> frames;
    parser.parse(bytes, [&](const Frame& f) { frames.push_back(f); }, true);
    ASSERT_EQ(frames.size(), 1u);
    EXPECT_EQ(parser.stats().malformed(), 0u);
    nlohmann::json got;
    test::forEachMessageType([&]<class M>() {
      M m{};
      if (decode(frames[0], m)) got = test::toJson(m);
    });
    EXPECT_EQ(got, c.fields);
    if (c.all_zero) {
      EXPECT_EQ(bytes[1], 0);  // node sends no payload byte at all; slung keeps one
    } else {
      EXPECT_EQ(bytes, c.frame);  // then the two encoders agree byte for byte
    }
  }
}

}  // namespace
}  // namespace slung::mavlink
