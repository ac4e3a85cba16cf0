#include "slung/bridge/time_sync.hpp"

namespace slung::bridge {

void TimeSync::addTimesync(std::int64_t tc1_ns, std::int64_t ts1_ns, double now) noexcept {
  const double ts1 = static_cast<double>(ts1_ns) * 1e-9;
  const double tc1 = static_cast<double>(tc1_ns) * 1e-9;
  const double rtt = now - ts1;
  if (!(rtt >= 0.0) || rtt > 1.0) return;  // not our request, or too stale to help
  // Keep the shortest trip of the last 10 s; a longer one replaces it only once that is old.
  if (source_ != Source::Timesync || rtt <= best_rtt_ || now - best_age_ > 10.0) {
    offset_ = 0.5 * (ts1 + now) - tc1;
    best_rtt_ = rtt;
    best_age_ = now;
    source_ = Source::Timesync;
  }
}

void TimeSync::addStamp(double remote, double now) noexcept {
  if (last_remote_ >= 0.0 && remote < last_remote_ - 1.0) source_ = Source::None;  // reboot
  last_remote_ = remote;
  if (source_ == Source::Timesync) return;
  const double candidate = now - remote;
  if (source_ == Source::None || candidate < offset_) {
    offset_ = candidate;
    source_ = Source::Stamps;
  }
}

}  // namespace slung::bridge
