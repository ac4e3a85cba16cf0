// The byte links: URL errors name the URL and what is wrong; a serial port at a common baud
// rate opens (over a pseudo-terminal pair, the simulated vehicle's serial port) and carries
// bytes both ways unchanged; UDP answers the peer that spoke last.
#include "slung/bridge/link.hpp"

#include <gtest/gtest.h>

#include <array>
#include <stdexcept>
#include <string>

namespace slung::bridge {
namespace {

std::string openError(const std::string& url) {
  try {
    openLink(url);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

/// Receives up to `n` bytes, waiting for each chunk up to 1 s.
std::string receiveAll(Link& link, std::size_t n) {
  std::string got;
  std::array<std::uint8_t, 512> buf{};
  while (got.size() < n && link.waitReadable(1.0)) {
    bool datagram = false;
    const std::size_t k = link.receive(buf, datagram);
    got.append(reinterpret_cast<const char*>(buf.data()), k);
  }
  return got;
}

TEST(Link, BadUrlsNameWhatIsWrong) {
  EXPECT_NE(openError("tcp://1.2.3.4:5").find("unknown scheme 'tcp': allowed are udp, udpin, serial, pty"),
            std::string::npos);
  EXPECT_NE(openError("udp://127.0.0.1:70000").find("port '70000' is not in [0, 65535]"), std::string::npos);
  EXPECT_NE(openError("udp://127.0.0.1:0").find("udp:// needs the autopilot's port"), std::string::npos);
  EXPECT_NE(openError("serial:///dev/ttyS0:12345").find("baud rate 12345 is not supported"), std::string::npos);
  EXPECT_NE(openError("serial:///dev/ttyS0").find("expected /dev/ttyX:BAUD"), std::string::npos);
  EXPECT_NE(openError("serial:///dev/null:115200").find("/dev/null is not a serial port"), std::string::npos);
  EXPECT_NE(openError("serial:///nonexistent/tty:921600").find("/nonexistent/tty: No such file"), std::string::npos);
}

TEST(Link, SerialAt115200OverAPseudoTerminalCarriesEveryByteBothWays) {
  const auto vehicle = openLink("pty://");
  const std::string url = vehicle->describe();
  ASSERT_EQ(url.rfind("serial:///dev/", 0), 0u) << url;
  const auto companion = openLink(url);  // 115200 baud: more than a UDP port number
  std::array<std::uint8_t, 256> all{};
  for (std::size_t i = 0; i < all.size(); ++i) all[i] = static_cast<std::uint8_t>(i);  // incl. \n, \r, ^C, ^S
  ASSERT_TRUE(vehicle->send(all));
  const std::string got = receiveAll(*companion, all.size());
  ASSERT_EQ(got.size(), all.size());
  for (std::size_t i = 0; i < all.size(); ++i) EXPECT_EQ(static_cast<std::uint8_t>(got[i]), all[i]) << "byte " << i;
  ASSERT_TRUE(companion->send(all));
  EXPECT_EQ(receiveAll(*vehicle, all.size()).size(), all.size());
}

TEST(Link, UdpInAnswersWhoeverSpokeLast) {
  const auto server = openLink("udpin://127.0.0.1:0");
  ASSERT_GT(server->localPort(), 0);
  const std::array<std::uint8_t, 3> hello{1, 2, 3};
  EXPECT_FALSE(server->send(hello)) << "no peer yet";
  const auto client = openLink("udp://127.0.0.1:" + std::to_string(server->localPort()));
  ASSERT_TRUE(client->send(hello));
  EXPECT_EQ(receiveAll(*server, 3).size(), 3u);
  ASSERT_TRUE(server->send(hello));
  EXPECT_EQ(receiveAll(*client, 3).size(), 3u);
}

}  // namespace
}  // namespace slung::bridge
