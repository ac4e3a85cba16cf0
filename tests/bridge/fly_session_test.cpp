// `slung fly`'s session driven tick by tick on the test's own clock, against an in-memory PX4
// (FakePx4): the hot path allocates nothing once in control, staleness is judged on the
// autopilot's stamps (a whole autopilot running late is not stale; one stream stopping is; a
// silent link is), and the log carries `slung sim`'s columns first.
#include "slung/bridge/fly.hpp"
#include "slung/bridge/frames.hpp"
#include "slung/bridge/link.hpp"
#include "slung/io/flight_log.hpp"
#include "slung/mavlink/frame.hpp"
#include "slung/mavlink/parser.hpp"
#include "alloc_counter.hpp"
#include "temp_file.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <filesystem>
#include <sstream>

namespace slung::control {
// gtest prints a parameter with this (the test's name in ctest), not as its bytes.
inline void PrintTo(PlannerMode m, std::ostream* os) {
  *os << (m == PlannerMode::Threaded ? "threaded" : "synchronous");
}
}  // namespace slung::control

namespace slung::bridge {
namespace {
namespace mav = slung::mavlink;

constexpr std::uint32_t kPosctl = 3u << 16, kOffboard = 6u << 16;

/// A PX4 vehicle hovering at `position` (ENU), in memory: telemetry is queued by publish(),
/// what slung sends is parsed in send(). Nothing here allocates after construction.
class FakePx4 final : public Link {
 public:
  Eigen::Vector3d position{1.0, 2.0, 3.0};
  double boot = 100.0;  // the autopilot's clock minus the test's [s]
  bool send_attitude = true;
  bool send_position = true;
  bool stamp_position = true;  // false: LOCAL_POSITION_NED with time_boot_ms 0 ("not stamped")
  std::uint32_t mode = kPosctl;
  long setpoints = 0, mode_requests = 0;
  float last_thrust = 0.0f;

  /// The telemetry of one 10 ms step at test time t (stamped boot + t).
  void publish(double t) {
    if (t - last_heartbeat_ >= 1.0) heartbeat(t);
    const double stamp = boot + t;
    mav::LocalPositionNed lp;
    const auto stamp_ms = static_cast<std::uint32_t>(std::lround(stamp * 1e3));
    lp.time_boot_ms = stamp_position ? stamp_ms : 0;
    const Eigen::Vector3d p = nedFromEnu(position);
    lp.x = static_cast<float>(p.x()); lp.y = static_cast<float>(p.y()); lp.z = static_cast<float>(p.z());
    if (send_position) push(lp);
    if (send_attitude) {
      mav::AttitudeQuaternion aq;
      aq.time_boot_ms = stamp_ms;
      const Eigen::Quaterniond q = nedFrdFromEnuFlu(Eigen::Quaterniond::Identity());
      aq.q1 = static_cast<float>(q.w()); aq.q2 = static_cast<float>(q.x());
      aq.q3 = static_cast<float>(q.y()); aq.q4 = static_cast<float>(q.z());
      push(aq);
    }
    mav::HighresImu imu;
    imu.time_usec = static_cast<std::uint64_t>(std::llround(stamp * 1e6));
    imu.zacc = -9.81f;
    imu.fields_updated = 0x3F;
    push(imu);
  }

  std::size_t receive(std::span<std::uint8_t> buffer, bool& datagram) noexcept override {
    datagram = true;
    if (head_ == tail_) return 0;
    const Datagram& d = queue_[tail_ % queue_.size()];
    ++tail_;
    std::copy(d.bytes.begin(), d.bytes.begin() + static_cast<long>(d.size), buffer.begin());
    return d.size;
  }
  bool send(std::span<const std::uint8_t> bytes) noexcept override {
    parser_.parse(bytes, [this](const mav::Frame& f) { onFrame(f); }, true);
    return true;
  }
  bool waitReadable(double) noexcept override { return head_ != tail_; }
  std::string describe() const override { return "fake PX4"; }

 private:
  struct Datagram {
    std::array<std::uint8_t, mav::kMaxFrameLength> bytes{};
    std::size_t size = 0;
  };
  template <class M>
  void push(const M& m) {
    if (head_ - tail_ >= queue_.size()) return;  // full: dropped, as a socket would
    Datagram& d = queue_[head_ % queue_.size()];
    d.size = enc_.encode(m, std::span<std::uint8_t, mav::kMaxFrameLength>(d.bytes));
    ++head_;
  }
  void heartbeat(double t) {
    last_heartbeat_ = t;
    mav::Heartbeat hb;
    hb.custom_mode = mode;
    hb.autopilot = mav::mav_autopilot::kPx4;
    hb.base_mode = mav::mav_mode_flag::kCustomModeEnabled | mav::mav_mode_flag::kSafetyArmed;
    push(hb);
  }
  void onFrame(const mav::Frame& f) {
    if (f.msgid == mav::SetAttitudeTarget::kId) {
      mav::SetAttitudeTarget sp;
      mav::decode(f, sp);
      ++setpoints;
      last_thrust = sp.thrust;
    } else if (f.msgid == mav::CommandLong::kId) {
      mav::CommandLong c;
      mav::decode(f, c);
      if (c.command != mav::mav_cmd::kDoSetMode) return;
      ++mode_requests;
      mode = static_cast<std::uint32_t>(std::lround(c.param2)) << 16;
      heartbeat(last_heartbeat_);  // announce it at once
    }
  }

  std::array<Datagram, 512> queue_{};
  std::size_t head_ = 0, tail_ = 0;
  double last_heartbeat_ = -10.0;
  mav::Encoder enc_{1, 1};
  mav::Parser parser_;
};

/// A session on the test's clock with the shipped vehicle file and a log of its own.
struct Flight {
  explicit Flight(control::PlannerMode planner = control::PlannerMode::Synchronous)
      : log("fly_log.csv", "") {
    auto link = std::make_unique<FakePx4>();
    px4 = link.get();
    FlyOptions o;
    o.vehicle_file = std::string(SLUNG_SOURCE_DIR) + "/config/f450.yaml";
    o.log_path = log.path();
    o.planner = planner;
    o.out = &events;
    session = std::make_unique<FlySession>(o, std::move(link), [this] { return now; });
  }
  /// One 10 ms step: the autopilot publishes, slung receives and ticks.
  bool step(bool publish = true) {
    now += 0.01;
    if (publish) px4->publish(now);
    session->receive();
    return session->tick();
  }
  /// Steps while slung stays in control (at most `max` steps); how many it took to leave.
  int ticksInControl(bool publish = true, int max = 100) {
    int ticks = 0;
    while (session->phase() == FlyPhase::InControl && ticks < max) {
      if (!step(publish)) {
        ADD_FAILURE() << "the session ended in control:\n" << events.str();
        break;
      }
      ++ticks;
    }
    return ticks;
  }
  /// Steps until slung is in control (at most 5 s).
  void takeOver() {
    for (int i = 0; i < 500 && session->phase() != FlyPhase::InControl; ++i) ASSERT_TRUE(step()) << events.str();
    ASSERT_EQ(session->phase(), FlyPhase::InControl) << events.str();
  }

  test::TempFile log;
  std::ostringstream events;
  double now = 0.0;
  FakePx4* px4 = nullptr;
  std::unique_ptr<FlySession> session;
};

class FlyTick : public ::testing::TestWithParam<control::PlannerMode> {};

TEST_P(FlyTick, AllocatesNothingOnceInControl) {
  Flight f(GetParam());
  {
    test::AllocationScope setup;
    f.takeOver();
    EXPECT_GT(setup.count(), 0u) << "the take-over's event lines allocate: the counter counts";
  }
  EXPECT_EQ(f.px4->mode, kOffboard);
  for (int i = 0; i < 50; ++i) ASSERT_TRUE(f.step());  // the log's buffer, the first solves
  const long setpoints_before = f.px4->setpoints;
  test::AllocationScope scope;
  for (int i = 0; i < 500; ++i) {
    if (!f.step()) break;
  }
  EXPECT_EQ(scope.count(), 0u) << "allocations in 500 ticks of receive + tick";
  EXPECT_EQ(f.session->phase(), FlyPhase::InControl) << f.events.str();
  EXPECT_EQ(f.px4->setpoints - setpoints_before, 500) << "one SET_ATTITUDE_TARGET per tick";
  EXPECT_GT(f.px4->last_thrust, 0.5f);  // holding the weight: about the hover throttle 0.645
  EXPECT_LT(f.px4->last_thrust, 0.8f);
}

INSTANTIATE_TEST_SUITE_P(Planner, FlyTick,
                         ::testing::Values(control::PlannerMode::Synchronous, control::PlannerMode::Threaded),
                         [](const auto& p) {
                           return p.param == control::PlannerMode::Threaded ? "Threaded" : "Synchronous";
                         });

TEST(FlyStaleness, AnAutopilotRunningLateAsAWholeIsNotStale) {
  // Nothing arrives for 0.2 s (more than the 0.1 s attitude limit, less than the 0.3 s link
  // limit), then the missed samples come in a burst, as from a simulator catching up: on the
  // autopilot's stamps every stream kept pace, so slung stays in control.
  Flight f;
  f.takeOver();
  for (int i = 0; i < 20; ++i) ASSERT_TRUE(f.step(false));
  for (int i = 1; i <= 20; ++i) f.px4->publish(f.now - 0.2 + 0.01 * i);
  for (int i = 0; i < 100; ++i) ASSERT_TRUE(f.step()) << f.events.str();
  EXPECT_EQ(f.session->phase(), FlyPhase::InControl) << f.events.str();
}

TEST(FlyStaleness, AnAttitudeStreamThatStopsIsStaleWithinItsLimit) {
  Flight f;
  f.takeOver();
  f.px4->send_attitude = false;  // position and IMU go on
  const int ticks = f.ticksInControl();
  EXPECT_EQ(f.session->phase(), FlyPhase::Fallback);
  EXPECT_GE(ticks, 10);  // 0.1 s of the autopilot's time
  EXPECT_LE(ticks, 12);
  EXPECT_NE(f.events.str().find("stale attitude: hover fallback"), std::string::npos) << f.events.str();
  // The hover fallback for fallback_time (0.5 s), then the session ends without a hand-back.
  int fallback = 0;
  while (f.step()) ++fallback;
  EXPECT_GE(fallback, 45);
  EXPECT_LE(fallback, 52);
  const FlySummary s = f.session->finish();
  EXPECT_EQ(s.end, FlyEnd::StaleMeasurements);
  EXPECT_EQ(f.px4->mode, kOffboard) << "no mode request: the autopilot's own failsafe acts";
}

TEST(FlyStaleness, ASilentLinkIsStaleAfterTheLinkTimeout) {
  Flight f;
  f.takeOver();
  const int ticks = f.ticksInControl(false);
  EXPECT_EQ(f.session->phase(), FlyPhase::Fallback);
  EXPECT_GE(ticks, 30);  // link_timeout 0.3 s
  EXPECT_LE(ticks, 32);
  EXPECT_NE(f.events.str().find("stale telemetry (the link went silent)"), std::string::npos) << f.events.str();
}

TEST(FlyStaleness, UnstampedPositionIsStampedOnArrivalAndStillJudged) {
  // time_boot_ms 0 means "not stamped": each such sample is taken as of its arrival on the
  // autopilot's clock (synchronised by the stamped attitude), not dropped as out of order.
  Flight f;
  f.px4->stamp_position = false;
  f.takeOver();
  for (int i = 0; i < 200; ++i) ASSERT_TRUE(f.step()) << f.events.str();
  EXPECT_EQ(f.session->phase(), FlyPhase::InControl) << f.events.str();
  f.px4->send_position = false;  // attitude and IMU go on
  const int ticks = f.ticksInControl();
  EXPECT_EQ(f.session->phase(), FlyPhase::Fallback);
  EXPECT_GE(ticks, 49);  // position_timeout 0.5 s of the autopilot's time
  EXPECT_LE(ticks, 52);
  const FlySummary s = f.session->finish();
  EXPECT_EQ(s.rx_out_of_order, 0u) << "unstamped samples counted as out of order";
}

TEST(FlyOptions, BadOptionsNameTheFieldTheValueAndTheRange) {
  FlyOptions o;
  o.vehicle_file = "v.yaml";
  o.connect = "udp://127.0.0.1:14540";
  EXPECT_TRUE(validate(o).empty());
  o.rate_hz = 5.0;
  o.duration = -1.0;
  o.connect_timeout = std::nan("");
  o.log_path.clear();
  const FieldErrors e = validate(o);
  ASSERT_EQ(e.size(), 4u) << joinMessages(e);
  EXPECT_EQ(e[0].field, "log_path");
  EXPECT_EQ(e[1].message, "duration = -1 is out of range: must be in [0, 86400] s");
  EXPECT_EQ(e[2].message, "rate_hz = 5 is out of range: must be in [10, 1000] Hz");
  EXPECT_EQ(e[3].field, "connect_timeout");
  // The session refuses them before it opens anything.
  EXPECT_THROW(FlySession(o, std::make_unique<FakePx4>(), [] { return 0.0; }), ValidationError);
}

TEST(FlyLog, StartsWithSlungSimsColumnsAndHoldsTheAutopilotsEstimate) {
  Flight f;
  f.takeOver();
  for (int i = 0; i < 20; ++i) ASSERT_TRUE(f.step());
  const FlySummary s = f.session->finish();
  EXPECT_EQ(s.end, FlyEnd::Stopped);
  EXPECT_NE(f.events.str().find("handed back: the vehicle is in POSCTL"), std::string::npos) << f.events.str();

  const io::CsvTable log = io::readCsv(f.log.path());
  EXPECT_EQ(log.columns, flyLogColumns());
  const auto& sim = io::logColumns();
  ASSERT_GE(log.columns.size(), sim.size());
  EXPECT_TRUE(std::equal(sim.begin(), sim.end(), log.columns.begin())) << "sim's columns, in sim's order, first";
  const auto& in_control = log.column("in_control");
  const auto& x = log.column("x");
  const auto& z = log.column("z");
  const auto& payload = log.column("phi_l");
  long rows = 0;
  for (std::size_t i = 0; i < log.rows(); ++i) {
    if (in_control[i] != 1.0) continue;
    ++rows;
    EXPECT_NEAR(x[i], 1.0, 1e-6);  // ENU, as published in NED
    EXPECT_NEAR(z[i], 3.0, 1e-6);
    EXPECT_TRUE(std::isnan(payload[i])) << "no autopilot measures the cable angle";
  }
  EXPECT_GE(rows, 20);
  EXPECT_EQ(log.column("attitude_age")[log.rows() - 1], 0.0) << "every stream up to date";
}

}  // namespace
}  // namespace slung::bridge
