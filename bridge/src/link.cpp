#include "slung/bridge/link.hpp"

#include <arpa/inet.h>
#include <stdlib.h>
#include <fcntl.h>
#include <netdb.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <stdexcept>

namespace slung::bridge {
namespace {

[[noreturn]] void fail(const std::string& url, const std::string& what) {
  throw std::runtime_error("cannot open link '" + url + "': " + what);
}

bool pollFd(int fd, double timeout_s) noexcept {
  pollfd p{fd, POLLIN, 0};
  const int ms = timeout_s <= 0.0 ? 0 : static_cast<int>(std::ceil(timeout_s * 1000.0));
  return ::poll(&p, 1, ms) > 0 && (p.revents & POLLIN) != 0;
}

class UdpLink final : public Link {
 public:
  UdpLink(const std::string& url, const std::string& host, int port, bool listen) : url_(url) {
    fd_ = ::socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
    if (fd_ < 0) fail(url, std::strerror(errno));
    sockaddr_in addr{};
    addr.sin_family = AF_INET;
    addr.sin_port = htons(static_cast<std::uint16_t>(port));
    addrinfo hints{};
    hints.ai_family = AF_INET;
    hints.ai_socktype = SOCK_DGRAM;
    addrinfo* res = nullptr;
    const int rc = ::getaddrinfo(host.empty() ? "0.0.0.0" : host.c_str(), nullptr, &hints, &res);
    if (rc != 0 || res == nullptr) {
      ::close(fd_);
      fail(url, std::string("unknown host '") + host + "': " + ::gai_strerror(rc));
    }
    addr.sin_addr = reinterpret_cast<sockaddr_in*>(res->ai_addr)->sin_addr;
    ::freeaddrinfo(res);
    if (listen) {
      if (::bind(fd_, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0) {
        const std::string why = std::strerror(errno);
        ::close(fd_);
        fail(url, "bind: " + why);
      }
    } else {
      peer_ = addr;
      has_peer_ = true;
    }
    sockaddr_in local{};
    socklen_t len = sizeof local;
    ::getsockname(fd_, reinterpret_cast<sockaddr*>(&local), &len);
    local_port_ = ntohs(local.sin_port);
  }
  ~UdpLink() override { ::close(fd_); }

  std::size_t receive(std::span<std::uint8_t> buffer, bool& datagram) noexcept override {
    sockaddr_in from{};
    socklen_t len = sizeof from;
    const ssize_t n = ::recvfrom(fd_, buffer.data(), buffer.size(), 0, reinterpret_cast<sockaddr*>(&from), &len);
    datagram = true;
    if (n <= 0) return 0;
    if (listen_peer_) {
      peer_ = from;  // answer whoever spoke last
      has_peer_ = true;
    }
    return static_cast<std::size_t>(n);
  }
  bool send(std::span<const std::uint8_t> bytes) noexcept override {
    if (!has_peer_) return false;
    return ::sendto(fd_, bytes.data(), bytes.size(), 0, reinterpret_cast<const sockaddr*>(&peer_), sizeof peer_) ==
           static_cast<ssize_t>(bytes.size());
  }
  bool waitReadable(double timeout_s) noexcept override { return pollFd(fd_, timeout_s); }
  int localPort() const noexcept override { return local_port_; }
  std::string describe() const override { return url_; }
  void learnPeer(bool on) { listen_peer_ = on; }

 private:
  std::string url_;
  int fd_ = -1;
  sockaddr_in peer_{};
  bool has_peer_ = false;
  bool listen_peer_ = false;
  int local_port_ = 0;
};

speed_t baudConstant(int baud) {
  switch (baud) {
    case 9600: return B9600;
    case 19200: return B19200;
    case 38400: return B38400;
    case 57600: return B57600;
    case 115200: return B115200;
    case 230400: return B230400;
    case 460800: return B460800;
    case 500000: return B500000;
    case 921600: return B921600;
    case 1000000: return B1000000;
    case 1500000: return B1500000;
    case 2000000: return B2000000;
    case 3000000: return B3000000;
    default: return 0;
  }
}

/// A byte stream on a file descriptor (a tty or a pseudo-terminal): no datagram boundaries.
class FdStreamLink : public Link {
 public:
  std::size_t receive(std::span<std::uint8_t> buffer, bool& datagram) noexcept override {
    datagram = false;
    const ssize_t n = ::read(fd_, buffer.data(), buffer.size());
    return n > 0 ? static_cast<std::size_t>(n) : 0;
  }
  bool send(std::span<const std::uint8_t> bytes) noexcept override {
    return ::write(fd_, bytes.data(), bytes.size()) == static_cast<ssize_t>(bytes.size());
  }
  bool waitReadable(double timeout_s) noexcept override { return pollFd(fd_, timeout_s); }

 protected:
  int fd_ = -1;
};

class SerialLink final : public FdStreamLink {
 public:
  SerialLink(const std::string& url, const std::string& device, int baud) : url_(url) {
    const speed_t speed = baudConstant(baud);
    if (speed == 0) {
      fail(url, "baud rate " + std::to_string(baud) +
                    " is not supported: use 9600, 19200, 38400, 57600, 115200, 230400, 460800, 500000, "
                    "921600, 1000000, 1500000, 2000000 or 3000000");
    }
    fd_ = ::open(device.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
    if (fd_ < 0) fail(url, device + ": " + std::strerror(errno));
    termios t{};
    if (::tcgetattr(fd_, &t) != 0) {
      const std::string why = std::strerror(errno);
      ::close(fd_);
      fail(url, device + " is not a serial port: " + why);
    }
    ::cfmakeraw(&t);
    t.c_cflag |= CLOCAL | CREAD;
    t.c_cflag &= ~static_cast<tcflag_t>(CRTSCTS | CSTOPB);
    ::cfsetispeed(&t, speed);
    ::cfsetospeed(&t, speed);
    if (::tcsetattr(fd_, TCSANOW, &t) != 0) {
      const std::string why = std::strerror(errno);
      ::close(fd_);
      fail(url, device + ": " + why);
    }
  }
  ~SerialLink() override { ::close(fd_); }
  std::string describe() const override { return url_; }

 private:
  std::string url_;
};

/// The vehicle's end of a new pseudo-terminal pair: what it writes, a program that opens the
/// other end (`serial://SLAVE:BAUD`) reads, as over a serial cable. The slave is held open, in
/// raw mode, so the pair lives (and stays byte-transparent) until someone opens it.
class PtyLink final : public FdStreamLink {
 public:
  explicit PtyLink(const std::string& url) {
    fd_ = ::posix_openpt(O_RDWR | O_NOCTTY | O_CLOEXEC);
    if (fd_ < 0) fail(url, std::string("posix_openpt: ") + std::strerror(errno));
    const char* name = nullptr;
    if (::grantpt(fd_) != 0 || ::unlockpt(fd_) != 0 || (name = ::ptsname(fd_)) == nullptr) {
      const std::string why = std::strerror(errno);
      ::close(fd_);
      fail(url, "pseudo-terminal: " + why);
    }
    slave_name_ = name;
    slave_ = ::open(name, O_RDWR | O_NOCTTY | O_CLOEXEC);
    termios t{};
    if (slave_ < 0 || ::tcgetattr(slave_, &t) != 0) {
      const std::string why = std::strerror(errno);
      ::close(fd_);
      if (slave_ >= 0) ::close(slave_);
      fail(url, slave_name_ + ": " + why);
    }
    ::cfmakeraw(&t);
    ::tcsetattr(slave_, TCSANOW, &t);
    ::fcntl(fd_, F_SETFL, ::fcntl(fd_, F_GETFL) | O_NONBLOCK);
  }
  ~PtyLink() override {
    ::close(slave_);
    ::close(fd_);
  }
  std::string describe() const override { return "serial://" + slave_name_ + ":115200"; }

 private:
  int slave_ = -1;
  std::string slave_name_;
};

/// "NAME:NUMBER" → name, number in [0, max] (throws with the URL, calling the number `what`).
void splitAtColon(const std::string& url, const std::string& rest, const char* expected, const char* what, long max,
                  std::string& name, int& number) {
  const auto colon = rest.rfind(':');
  if (colon == std::string::npos) fail(url, std::string("expected ") + expected + " after the scheme");
  name = rest.substr(0, colon);
  const std::string p = rest.substr(colon + 1);
  char* end = nullptr;
  const long v = std::strtol(p.c_str(), &end, 10);
  if (p.empty() || *end != '\0' || v < 0 || v > max) {
    fail(url, std::string(what) + " '" + p + "' is not in [0, " + std::to_string(max) + "]");
  }
  number = static_cast<int>(v);
}

}  // namespace

std::unique_ptr<Link> openLink(const std::string& url) {
  const auto scheme_end = url.find("://");
  if (scheme_end == std::string::npos) {
    fail(url, "expected udp://HOST:PORT, udpin://HOST:PORT or serial:///dev/ttyX:BAUD");
  }
  const std::string scheme = url.substr(0, scheme_end);
  const std::string rest = url.substr(scheme_end + 3);
  std::string host;
  int port = 0;
  if (scheme == "udp" || scheme == "udpin") {
    splitAtColon(url, rest, "HOST:PORT", "port", 65535, host, port);
    const bool listen = scheme == "udpin";
    if (!listen && port == 0) fail(url, "udp:// needs the autopilot's port (udpin:// listens)");
    auto link = std::make_unique<UdpLink>(url, host, port, listen);
    link->learnPeer(listen);
    return link;
  }
  if (scheme == "serial") {
    splitAtColon(url, rest, "/dev/ttyX:BAUD", "baud rate", 3000000, host, port);
    return std::make_unique<SerialLink>(url, host, port);
  }
  if (scheme == "pty") {
    if (!rest.empty()) fail(url, "pty:// takes nothing after the scheme");
    return std::make_unique<PtyLink>(url);
  }
  fail(url, "unknown scheme '" + scheme + "': allowed are udp, udpin, serial, pty");
}

}  // namespace slung::bridge
