#pragma once
// The byte link to an autopilot (or to `slung sim --serve-mavlink`):
//   udp://HOST:PORT     send to HOST:PORT from an ephemeral port (the autopilot answers there)
//   udpin://HOST:PORT   listen on HOST:PORT (PORT 0: the system picks one, see localPort()) and
//                       answer whoever sent the latest datagram
//   serial:///dev/ttyX:BAUD   a serial port, raw 8N1
//   pty://              a new pseudo-terminal pair, this end the master (a simulated vehicle's
//                       serial port): describe() names the other end as serial:///dev/pts/N:115200
// Non-blocking: receive() returns at once; waitReadable() sleeps until data or a deadline.
// Opening throws std::runtime_error naming the URL and the system's reason; receive() and
// send() never throw and allocate nothing.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <string>

namespace slung::bridge {

class Link {
 public:
  virtual ~Link() = default;
  /// Reads what is there into `buffer`; returns the byte count (0: nothing). `datagram` is set
  /// when the bytes are one whole datagram (frames never span two).
  virtual std::size_t receive(std::span<std::uint8_t> buffer, bool& datagram) noexcept = 0;
  /// Sends `bytes`; false when nothing was sent (no peer yet, or the system refused).
  virtual bool send(std::span<const std::uint8_t> bytes) noexcept = 0;
  /// Waits until data can be read or `timeout_s` passed; true when readable.
  virtual bool waitReadable(double timeout_s) noexcept = 0;
  /// The local UDP port (0 for serial).
  virtual int localPort() const noexcept { return 0; }
  virtual std::string describe() const = 0;
};

/// Opens a link from its URL (see above).
std::unique_ptr<Link> openLink(const std::string& url);

}  // namespace slung::bridge
