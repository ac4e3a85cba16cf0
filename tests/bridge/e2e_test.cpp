// End to end over loopback UDP, as two processes: `slung sim --serve-mavlink` (the plant as a
// PX4 vehicle) and `slung fly`. Each test lets the system pick the vehicle's port and reads it
// from the simulator's first line, names its files by test and process, and asserts outcomes
// (target reached, swing damped, modes changed, fallbacks taken); the timeouts only bound a
// hang. Run on the wall clock, beside whatever else the machine does.
#include "slung/bridge/sim_vehicle.hpp"
#include "slung/sim/log.hpp"

#include <gtest/gtest.h>
#include <poll.h>
#include <sched.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <optional>
#include <string>
#include <thread>
#include <vector>

extern char** environ;

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

const std::string kSlung = SLUNG_EXECUTABLE;
const fs::path kSource = SLUNG_SOURCE_DIR;

/// Both processes run at a real-time priority (SCHED_FIFO 10) where the system permits it, as
/// docs/mavlink.md advises for `slung fly` on a companion computer and as an autopilot on its
/// own processor effectively is: at load 13 on this 2-core machine `fly` then ticked with gaps
/// of at most 14 ms and the vehicle never stalled, against 41–53 ms gaps (34–38 overruns in
/// 14 s) and stalls at normal priority, and a 1.07 s starvation of `fly` once that lost the
/// step. Where it is not permitted they run at normal priority, said once on stderr.
bool spawnRealtime(pid_t& pid, char* const argv[], const posix_spawn_file_actions_t* fa) {
  static bool permitted = true;
  if (permitted) {
    posix_spawnattr_t at;
    posix_spawnattr_init(&at);
    sched_param sp{};
    sp.sched_priority = 10;
    posix_spawnattr_setschedpolicy(&at, SCHED_FIFO);
    posix_spawnattr_setschedparam(&at, &sp);
    posix_spawnattr_setflags(&at, POSIX_SPAWN_SETSCHEDULER);
    const int rc = posix_spawn(&pid, argv[0], fa, &at, argv, environ);
    posix_spawnattr_destroy(&at);
    if (rc == 0) return true;
    permitted = false;  // EPERM without the privilege; any other refusal the same way
    std::cerr << "e2e: SCHED_FIFO refused here (" << std::strerror(rc)
              << "); slung runs at normal priority (a heavily loaded machine may then starve it)\n";
  }
  return posix_spawn(&pid, argv[0], fa, nullptr, argv, environ) == 0;
}

/// A child process whose stdout we read line by line.
class Child {
 public:
  explicit Child(const std::vector<std::string>& args) {
    int fds[2];
    if (::pipe(fds) != 0) throw std::runtime_error("pipe failed");
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_adddup2(&fa, fds[1], 1);
    posix_spawn_file_actions_addclose(&fa, fds[0]);
    std::vector<char*> argv;
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    if (!spawnRealtime(pid_, argv.data(), &fa)) throw std::runtime_error("cannot start " + args[0]);
    posix_spawn_file_actions_destroy(&fa);
    ::close(fds[1]);
    fd_ = fds[0];
  }
  ~Child() {
    if (pid_ > 0 && !exited_) {
      ::kill(pid_, SIGKILL);
      int st = 0;
      ::waitpid(pid_, &st, 0);
    }
    if (fd_ >= 0) ::close(fd_);
  }
  /// The next line containing `needle`, waiting up to `timeout_s`; every line read is kept.
  std::optional<std::string> waitFor(const std::string& needle, double timeout_s) {
    const auto end = Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(timeout_s));
    while (true) {
      while (true) {
        const auto nl = pending_.find('\n');
        if (nl == std::string::npos) break;
        const std::string line = pending_.substr(0, nl);
        pending_.erase(0, nl + 1);
        lines_.push_back(line);
        if (line.find(needle) != std::string::npos) return line;
      }
      const double left = std::chrono::duration<double>(end - Clock::now()).count();
      if (left <= 0.0 || fd_ < 0) return std::nullopt;
      pollfd p{fd_, POLLIN, 0};
      if (::poll(&p, 1, static_cast<int>(std::min(left, 1.0) * 1000) + 1) <= 0) continue;
      char buf[4096];
      const ssize_t n = ::read(fd_, buf, sizeof buf);
      if (n <= 0) {
        ::close(fd_);
        fd_ = -1;
        continue;
      }
      pending_.append(buf, static_cast<std::size_t>(n));
    }
  }
  /// Exit code, waiting up to `timeout_s` (then killed: -1).
  int wait(double timeout_s) {
    waitFor("\x01never\x01", 0.0);
    const auto end = Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(timeout_s));
    while (Clock::now() < end) {
      waitFor("\x01never\x01", 0.05);  // keep the pipe drained
      int st = 0;
      if (::waitpid(pid_, &st, WNOHANG) == pid_) {
        exited_ = true;
        waitFor("\x01never\x01", 0.5);
        return WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
      }
    }
    return -1;
  }
  void signal(int sig) { ::kill(pid_, sig); }
  std::string output() const {
    std::string s;
    for (const auto& l : lines_) s += l + "\n";
    return s + pending_;
  }

 private:
  pid_t pid_ = -1;
  int fd_ = -1;
  bool exited_ = false;
  std::string pending_;
  std::vector<std::string> lines_;
};

fs::path testDir() {
  const std::string name = ::testing::UnitTest::GetInstance()->current_test_info()->name();
  const fs::path d = fs::temp_directory_path() / ("slung-e2e-" + name + "-" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

/// Removes a test's folder once it passed; a failed test keeps its logs for the post-mortem
/// (an ASSERT returns before this line and keeps them too).
void removeUnlessFailed(const fs::path& dir) {
  if (!::testing::Test::HasFailure()) {
    fs::remove_all(dir);
  } else {
    std::cerr << "the logs are kept in " << dir.string() << "\n";
  }
}

/// The vehicle file for `slung fly`: config/f450.yaml as shipped, with `edits` (from → to)
/// applied to its text. The staleness limits stay as shipped: they are judged on the vehicle's
/// stamps, so a loaded machine that delays both processes does not trip them. The link's
/// silence is judged on slung's clock, and here the vehicle shares slung's machine: beside CPU
/// hogs and builds (load 9–13 on 2 cores) the served vehicle stalled for 0.35–0.72 s while
/// `fly` ticked on time, which a real autopilot on its own processor does not; these tests take
/// 1 s for it (the 0.3 s rule itself is tested on a test clock, FlyStaleness.ASilentLink…).
/// Under AddressSanitizer a QP solve takes about 9 ms, over the shipped 8 ms budget, and every
/// tick would fall back to hover; there the budget is 50 ms (the loop then runs late, which the
/// stamps tolerate).
std::string vehicleFile(const fs::path& dir, std::vector<std::pair<std::string, std::string>> edits = {}) {
  std::ifstream in(kSource / "config" / "f450.yaml");
  std::stringstream ss;
  ss << in.rdbuf();
  std::string text = ss.str();
  edits.insert(edits.begin(), {"link_timeout: 0.3 ", "link_timeout: 1.0 "});  // a later edit may undo it
#ifdef SLUNG_SANITIZED
  edits.emplace_back("  # time_limit: 0.008", "  time_limit: 0.05 #");
#endif
  for (const auto& [from, to] : edits) {
    const auto at = text.find(from);
    if (at == std::string::npos) throw std::runtime_error("config/f450.yaml has no '" + from + "'");
    text.replace(at, from.size(), to);
  }
  const fs::path p = dir / "vehicle.yaml";
  std::ofstream(p) << text;
  return p.string();
}

/// `slung sim SCENARIO --serve-mavlink URL … --out DIR/sim`: the scenario's plant served for
/// 120 s, longer than any test flies (a loaded machine slows `fly`'s start-up by seconds); the
/// tests stop it with SIGTERM.
std::vector<std::string> vehicleArgs(const std::string& scenario, const std::string& url, const fs::path& dir,
                                     const std::vector<std::string>& extra = {}) {
  std::vector<std::string> a{kSlung, "sim", scenario, "--serve-mavlink", url, "--duration", "120"};
  a.insert(a.end(), extra.begin(), extra.end());
  a.insert(a.end(), {"--out", (dir / "sim").string(), "--no-plots"});
  return a;
}

/// Starts the served vehicle and returns its URL (udp://… or serial://…).
std::string startVehicle(Child& sim) {
  const auto line = sim.waitFor("listening on ", 60.0);
  if (!line) throw std::runtime_error("the simulator did not start:\n" + sim.output());
  return line->substr(line->find("listening on ") + 13);
}

/// Stops the served vehicle with SIGTERM; its exit status (its summary, real-time lateness
/// included, is then in sim.output()).
int stopVehicle(Child& sim) {
  sim.signal(SIGTERM);
  return sim.wait(120.0);
}

/// The simulator's truth log.
slung::sim::CsvTable truth(const fs::path& dir) { return slung::sim::readCsv((dir / "sim" / "log.csv").string()); }

/// The time in the simulator's output after `prefix` (e.g. "mode OFFBOARD at t=").
std::optional<double> timeAfter(const std::string& output, const std::string& prefix) {
  const auto at = output.find(prefix);
  if (at == std::string::npos) return std::nullopt;
  return std::stod(output.substr(at + prefix.size()));
}

/// The simulator's time of slung's hand-back: the first mode change after the line starting
/// with `takeover` (e.g. "mode OFFBOARD at t="). On the simulator's clock, which a stall of the
/// machine holds back against slung's: slung flies its --duration on its own clock.
std::optional<double> handBack(const std::string& output, const std::string& takeover) {
  const auto at = output.find(takeover);
  if (at == std::string::npos) return std::nullopt;
  const auto next = output.find("\nmode ", at);
  if (next == std::string::npos) return std::nullopt;
  const auto eol = output.find('\n', next + 1);
  return timeAfter(output.substr(next, eol == std::string::npos ? std::string::npos : eol - next), " at t=");
}

/// The truth log's row at time `at` [s] (the first at or after it).
std::size_t rowAt(const slung::sim::CsvTable& log, double at) {
  const auto& t = log.column("t");
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (t[i] >= at) return i;
  }
  throw std::runtime_error("the log ends at t = " + std::to_string(t.back()) + " s, before " + std::to_string(at));
}

TEST(MavlinkEndToEnd, FiveMetreStepWithThePayloadDamped) {
  const fs::path dir = testDir();
  const std::string scenario = (kSource / "scenarios" / "mavlink_step.yaml").string();
  Child sim(vehicleArgs(scenario, "udp://127.0.0.1:0", dir));
  const std::string url = startVehicle(sim);
  Child fly({kSlung, "fly", vehicleFile(dir), "--connect", url, "--mission", scenario,
             "--duration", "14", "--log", (dir / "fly.csv").string()});
  const int fly_rc = fly.wait(120.0);
  const int sim_rc = stopVehicle(sim);  // the rest of the scenario is not needed
  ASSERT_EQ(fly_rc, 0) << fly.output() << sim.output();
  EXPECT_NE(fly.output().find("in control: yes"), std::string::npos) << fly.output();
  EXPECT_NE(fly.output().find("handed back"), std::string::npos) << fly.output();
  ASSERT_EQ(sim_rc, 0) << sim.output();

  // The truth, from the simulator's log: at the hand-back the UAV is at the target and the
  // payload hangs still (the simulator's MPC step criteria).
  const slung::sim::CsvTable log = truth(dir);
  const auto& x = log.column("x");
  const auto& y = log.column("y");
  const auto& z = log.column("z");
  const auto& phi = log.column("phi_l");
  const auto& theta = log.column("theta_l");
  const auto off = timeAfter(sim.output(), "mode OFFBOARD at t=");
  const auto back = handBack(sim.output(), "mode OFFBOARD at t=");
  ASSERT_TRUE(off && back) << sim.output();
  const std::size_t i = rowAt(log, *back);
  double swing_max = 0.0;
  for (std::size_t k = rowAt(log, *off); k <= i; ++k) swing_max = std::max(swing_max, std::hypot(phi[k], theta[k]));
  const double err = std::sqrt((x[i] - 5) * (x[i] - 5) + y[i] * y[i] + (z[i] - 2) * (z[i] - 2));
  EXPECT_LT(err, 0.1) << "target not reached";
  EXPECT_LT(std::hypot(phi[i], theta[i]), 0.05) << "swing not damped";
  EXPECT_GT(swing_max, 0.02) << "a 5 m step should swing the payload at all";
  // 0.29–0.30 rad on a quiet link (and in `slung sim`); set-points delayed by a loaded machine
  // add to it, a broken controller or frame conversion swings far beyond.
  EXPECT_LT(swing_max, 0.5);
  ::testing::Test::RecordProperty("swing_max", std::to_string(swing_max));
  removeUnlessFailed(dir);
}

TEST(MavlinkEndToEnd, KillingFlyMakesTheVehicleLeaveOffboard) {
  const fs::path dir = testDir();
  const std::string scenario = (kSource / "scenarios" / "mavlink_step.yaml").string();
  Child sim(vehicleArgs(scenario, "udp://127.0.0.1:0", dir));
  const std::string url = startVehicle(sim);
  Child fly({kSlung, "fly", vehicleFile(dir), "--connect", url, "--log",
             (dir / "fly.csv").string()});
  ASSERT_TRUE(sim.waitFor("mode OFFBOARD", 60.0)) << sim.output() << fly.output();
  fly.signal(SIGKILL);  // no hand-back: the vehicle's own rule must act
  fly.wait(30.0);
  const auto lost = sim.waitFor("offboard lost after", 60.0);
  ASSERT_TRUE(lost) << sim.output() << fly.output();
  const double gap = std::stod(lost->substr(lost->find("after") + 6));
  EXPECT_GE(gap, 1.0);   // COM_OF_LOSS_T
  EXPECT_LE(gap, 1.05);  // in the simulator's own time: the first tick past the timeout
  EXPECT_TRUE(sim.waitFor("mode AUTO.LOITER", 10.0)) << sim.output();
  sim.signal(SIGTERM);
  EXPECT_EQ(sim.wait(60.0), 0) << sim.output();
  removeUnlessFailed(dir);
}

TEST(MavlinkEndToEnd, StalledPositionStreamTriggersTheHoverFallback) {
  const fs::path dir = testDir();
  const std::string scenario = (kSource / "scenarios" / "mavlink_stall.yaml").string();
  Child sim(vehicleArgs(scenario, "udp://127.0.0.1:0", dir));
  const std::string url = startVehicle(sim);
  Child fly({kSlung, "fly", vehicleFile(dir), "--connect", url, "--log",
             (dir / "fly.csv").string()});
  const int rc = fly.wait(120.0);
  EXPECT_EQ(rc, 3) << fly.output() << sim.output();
  EXPECT_NE(fly.output().find("position went stale"), std::string::npos) << fly.output();
  EXPECT_TRUE(sim.waitFor("offboard lost after", 60.0)) << sim.output();
  EXPECT_TRUE(sim.waitFor("mode AUTO.LOITER", 10.0)) << sim.output();
  sim.signal(SIGTERM);
  EXPECT_EQ(sim.wait(60.0), 0) << sim.output();

  const slung::sim::CsvTable log = slung::sim::readCsv((dir / "fly.csv").string());
  const auto& status = log.column("status");
  const auto& in_control = log.column("in_control");
  long fallback = 0, controlled = 0;
  for (std::size_t i = 0; i < status.size(); ++i) {
    fallback += status[i] == 2 ? 1 : 0;  // control::Status::HoverFallback
    controlled += in_control[i] == 1 ? 1 : 0;
  }
  EXPECT_GT(controlled, 0) << "slung never flew before the stall";
  EXPECT_GT(fallback, 10) << "no hover fallback ticks in the log";
  removeUnlessFailed(dir);
}

TEST(MavlinkEndToEnd, ArduPilotWithoutGuidOptionsBit3IsRefused) {
  const fs::path dir = testDir();
  const std::string scenario = (kSource / "scenarios" / "mavlink_step.yaml").string();
  Child sim(vehicleArgs(scenario, "udp://127.0.0.1:0", dir, {"--autopilot", "ardupilot", "--guid-options", "0"}));
  const std::string url = startVehicle(sim);
  Child fly({kSlung, "fly", vehicleFile(dir, {{"type: px4", "type: ardupilot"}, {"mode: offboard", "mode: guided_nogps"}}),
             "--connect", url, "--log", (dir / "fly.csv").string()});
  EXPECT_EQ(fly.wait(60.0), 3) << fly.output() << sim.output();
  EXPECT_NE(fly.output().find("GUID_OPTIONS = 0: bit 3 (value 8) is not set"), std::string::npos) << fly.output();
  EXPECT_NE(fly.output().find("in control: no"), std::string::npos) << fly.output();
  sim.signal(SIGTERM);
  EXPECT_EQ(sim.wait(60.0), 0) << sim.output();
  EXPECT_NE(sim.output().find("set-points: 0 flown, 0 ignored; 0 mode requests"), std::string::npos)
      << "slung neither streamed nor asked for a mode:\n" << sim.output();
  removeUnlessFailed(dir);
}

TEST(MavlinkEndToEnd, ArduPilotGuidedNoGpsOverASerialLinkFliesTheStep) {
  // GUID_OPTIONS bit 3 checked, GUIDED_NOGPS requested, thrust read as thrust with ArduCopter's
  // angle boost (which slung cancels), handed back to LOITER, all over a serial port. At the
  // hand-back the UAV is at the target (the step's criteria); on the way the height stays within
  // 1 m of 2 m: 0.08 m on a quiet machine (0.11 m with angle_boost_compensation off: this step
  // tilts too little to single the compensation out); thrust misread would leave it by metres.
  const fs::path dir = testDir();
  const std::string scenario = (kSource / "scenarios" / "mavlink_step.yaml").string();
  Child sim(vehicleArgs(scenario, "pty://", dir, {"--autopilot", "ardupilot"}));
  const std::string url = startVehicle(sim);
  ASSERT_EQ(url.rfind("serial:///dev/", 0), 0u) << url;
  Child fly({kSlung, "fly", vehicleFile(dir, {{"type: px4", "type: ardupilot"}, {"mode: offboard", "mode: guided_nogps"}}),
             "--connect", url, "--mission", scenario, "--duration", "14", "--log", (dir / "fly.csv").string()});
  const int fly_rc = fly.wait(120.0);
  const int sim_rc = stopVehicle(sim);
  ASSERT_EQ(fly_rc, 0) << fly.output() << sim.output();
  EXPECT_NE(fly.output().find("bit 3 set"), std::string::npos) << fly.output();
  EXPECT_NE(fly.output().find("in control (GUIDED_NOGPS)"), std::string::npos) << fly.output();
  EXPECT_NE(fly.output().find("handed back: the vehicle is in LOITER"), std::string::npos) << fly.output();
  ASSERT_EQ(sim_rc, 0) << sim.output();
  const auto t_guided = timeAfter(sim.output(), "mode GUIDED_NOGPS at t=");
  const auto back = handBack(sim.output(), "mode GUIDED_NOGPS at t=");
  ASSERT_TRUE(t_guided && back) << sim.output();
  const slung::sim::CsvTable log = truth(dir);
  const auto& z = log.column("z");
  double dz = 0.0;
  const std::size_t end = rowAt(log, *back);
  for (std::size_t i = rowAt(log, *t_guided); i <= end; ++i) dz = std::max(dz, std::abs(z[i] - 2.0));
  EXPECT_LT(dz, 1.0) << "height lost in the step";
  EXPECT_NEAR(log.column("x")[end], 5.0, 0.1) << "target not reached";
  EXPECT_NEAR(log.column("y")[end], 0.0, 0.1) << "target not reached";
  EXPECT_NEAR(log.column("z")[end], 2.0, 0.1) << "target not reached";
  removeUnlessFailed(dir);
}

TEST(MavlinkEndToEnd, OdometryThePilotsTakeOverAndALiveTarget) {
  // takeover: wait — slung streams and waits until the pilot selects OFFBOARD; position from
  // ODOMETRY (velocity in the body frame); 2 s into the flight a ground station sends a
  // position target 2 m north, which slung flies to.
  const fs::path dir = testDir();
  const std::string scenario = (kSource / "scenarios" / "mavlink_step.yaml").string();
  Child sim(vehicleArgs(scenario, "udp://127.0.0.1:0", dir, {"--pilot-mode-at", "3", "--gcs-target", "2,0,2,2"}));
  const std::string url = startVehicle(sim);
  Child fly({kSlung, "fly",
             vehicleFile(dir, {{"takeover: request", "takeover: wait"},
                               {"component_id: 1\n", "component_id: 1\n  position_source: odometry\n"}}),
             "--connect", url, "--duration", "10", "--log", (dir / "fly.csv").string()});
  const int fly_rc = fly.wait(120.0);
  const int sim_rc = stopVehicle(sim);
  ASSERT_EQ(fly_rc, 0) << fly.output() << sim.output();
  EXPECT_NE(fly.output().find("waiting for the pilot to select OFFBOARD"), std::string::npos) << fly.output();
  EXPECT_NE(fly.output().find("live position target: x 0.000000, y 2.000000, z 2.000000"), std::string::npos)
      << fly.output();
  ASSERT_EQ(sim_rc, 0) << sim.output();
  EXPECT_NE(sim.output().find("pilot selects OFFBOARD"), std::string::npos) << sim.output();
  const auto t_off = timeAfter(sim.output(), "mode OFFBOARD at t=");
  const auto back = handBack(sim.output(), "mode OFFBOARD at t=");
  ASSERT_TRUE(t_off && back) << sim.output();
  EXPECT_GE(*t_off, 3.0) << "slung took over before the pilot";

  const slung::sim::CsvTable log = truth(dir);
  const std::size_t end = rowAt(log, *back);
  EXPECT_NEAR(log.column("x")[end], 0.0, 0.15);
  EXPECT_NEAR(log.column("y")[end], 2.0, 0.15) << "the live target was not reached";
  EXPECT_NEAR(log.column("z")[end], 2.0, 0.15);

  // ODOMETRY's body-frame velocity, back in ENU: the move is northward (+y).
  const slung::sim::CsvTable flown = slung::sim::readCsv((dir / "fly.csv").string());
  const auto& vx = flown.column("vx");
  const auto& vy = flown.column("vy");
  double vy_max = 0.0, vx_max = 0.0;
  for (std::size_t i = 0; i < flown.rows(); ++i) {
    vy_max = std::max(vy_max, vy[i]);
    vx_max = std::max(vx_max, std::abs(vx[i]));
  }
  EXPECT_GT(vy_max, 0.4);
  EXPECT_LT(vx_max, 0.3);
  removeUnlessFailed(dir);
}

TEST(MavlinkEndToEnd, ArmsOnlyWhenToldTo) {
  const fs::path dir = testDir();
  const std::string scenario = (kSource / "scenarios" / "mavlink_step.yaml").string();
  Child sim(vehicleArgs(scenario, "udp://127.0.0.1:0", dir, {"--disarmed"}));
  const std::string url = startVehicle(sim);
  const std::string vehicle = vehicleFile(dir);
  {
    Child fly({kSlung, "fly", vehicle, "--connect", url, "--log", (dir / "fly1.csv").string()});
    ASSERT_TRUE(fly.waitFor("the vehicle is disarmed: slung waits", 60.0)) << fly.output();
    fly.signal(SIGINT);
    EXPECT_EQ(fly.wait(30.0), 0) << fly.output();
    EXPECT_NE(fly.output().find("in control: no"), std::string::npos) << fly.output();
    EXPECT_FALSE(sim.waitFor("armed at t=", 0.5)) << "armed without --arm:\n" << sim.output();
  }
  {
    Child fly({kSlung, "fly", vehicle, "--connect", url, "--arm", "--duration", "3", "--log",
               (dir / "fly2.csv").string()});
    EXPECT_EQ(fly.wait(60.0), 0) << fly.output();
    EXPECT_NE(fly.output().find("arming (--arm)"), std::string::npos) << fly.output();
    EXPECT_NE(fly.output().find("in control: yes"), std::string::npos) << fly.output();
  }
  sim.signal(SIGTERM);
  ASSERT_EQ(sim.wait(60.0), 0) << sim.output();
  EXPECT_TRUE(timeAfter(sim.output(), "armed at t=")) << sim.output();
  EXPECT_TRUE(timeAfter(sim.output(), "mode OFFBOARD at t=")) << sim.output();
  removeUnlessFailed(dir);
}

TEST(MavlinkEndToEnd, AVehicleFrozenForHalfASecondIsASilentLink) {
  // The served vehicle is stopped (SIGSTOP) for 0.6 s in OFFBOARD. slung, with the shipped 0.3 s
  // link timeout, flies its hover fallback and stops streaming; the vehicle reports the stall,
  // its world paused for it, and then loses OFFBOARD by its own rule.
  const fs::path dir = testDir();
  const std::string scenario = (kSource / "scenarios" / "mavlink_step.yaml").string();
  Child sim(vehicleArgs(scenario, "udp://127.0.0.1:0", dir));
  const std::string url = startVehicle(sim);
  Child fly({kSlung, "fly", vehicleFile(dir, {{"link_timeout: 1.0 ", "link_timeout: 0.3 "}}), "--connect", url,
             "--log", (dir / "fly.csv").string()});
  ASSERT_TRUE(sim.waitFor("mode OFFBOARD", 60.0)) << sim.output() << fly.output();
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  sim.signal(SIGSTOP);
  std::this_thread::sleep_for(std::chrono::milliseconds(600));
  sim.signal(SIGCONT);
  EXPECT_EQ(fly.wait(60.0), 3) << fly.output() << sim.output();
  EXPECT_NE(fly.output().find("stale telemetry (the link went silent): hover fallback"), std::string::npos)
      << fly.output();
  EXPECT_TRUE(sim.waitFor("offboard lost after", 60.0)) << sim.output();
  const int sim_rc = stopVehicle(sim);
  EXPECT_EQ(sim_rc, 0) << sim.output();
  const auto stall = timeAfter(sim.output(), "(longest ");
  ASSERT_TRUE(stall) << sim.output();
  EXPECT_GE(*stall, 0.55) << sim.output();
  removeUnlessFailed(dir);
}

TEST(SimVehicleOptions, BadOptionsNameTheFieldTheValueAndTheRange) {
  slung::bridge::SimVehicleOptions o;
  EXPECT_TRUE(validate(o).empty());
  o.guid_options = 70000;
  o.pilot_mode_at = -2.0;
  o.guided_timeout = 0.0;
  const slung::FieldErrors e = validate(o);
  ASSERT_EQ(e.size(), 3u) << slung::joinMessages(e);
  EXPECT_EQ(e[0].message, "guid_options = 70000 is out of range: must be in [0, 65535]");
  EXPECT_EQ(e[1].message, "pilot_mode_at = -2 is out of range: must be in [0, 86400] s");
  EXPECT_EQ(e[2].field, "guided_timeout");
}

}  // namespace
