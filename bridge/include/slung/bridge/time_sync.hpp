#pragma once
// Maps the autopilot's clock (its boot time) onto slung's: local = remote + offset [s].
// With TIMESYNC answers, offset = (ts1 + t_rx)/2 − tc1 from the exchange with the shortest round
// trip of the last few (the symmetric-delay estimate is best when the trip is short); until the
// first answer, from the message stamps: offset = min(t_rx − stamp), the least-delayed sample,
// which overestimates the offset by the smallest transport delay seen. A jump back of the
// remote clock by more than a second (an autopilot reboot) starts over.
#include <cstdint>

namespace slung::bridge {

class TimeSync {
 public:
  enum class Source { None, Stamps, Timesync };

  /// A TIMESYNC answer: tc1 [ns] the autopilot's time, ts1 [ns] our request's local time,
  /// received at local time `now` [s].
  void addTimesync(std::int64_t tc1_ns, std::int64_t ts1_ns, double now) noexcept;
  /// A stamped message: `remote` [s] its stamp, received at local `now` [s].
  void addStamp(double remote, double now) noexcept;

  bool valid() const noexcept { return source_ != Source::None; }
  Source source() const noexcept { return source_; }
  double offset() const noexcept { return offset_; }  ///< [s]
  double roundTrip() const noexcept { return best_rtt_; }  ///< of the TIMESYNC used [s]
  double toLocal(double remote) const noexcept { return remote + offset_; }

 private:
  Source source_ = Source::None;
  double offset_ = 0.0;
  double best_rtt_ = 0.0;
  double best_age_ = 0.0;  // local time of the best exchange
  double last_remote_ = -1.0;
};

}  // namespace slung::bridge
