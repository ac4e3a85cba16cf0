#pragma once
// `slung fly`: the real-time loop between an autopilot and slung's controller.
//
// Every tick (100 Hz on the steady clock): read what the link delivered (position from
// LOCAL_POSITION_NED or ODOMETRY, attitude from ATTITUDE_QUATERNION, specific force from
// HIGHRES_IMU, converted to ENU/FLU by frames.hpp), give the Measurement to the same
// control::SlungController the simulator flies, turn its Command (attitude + thrust [N]) into
// SET_ATTITUDE_TARGET (q_NED←FRD + normalised thrust from the ThrustModel) and send it.
//
// The session (see FlyPhase): wait for the autopilot's HEARTBEAT and telemetry; stream
// set-points; after setpoint_warmup ask for the configured mode (takeover: request) or wait for
// the pilot to select it (takeover: wait); arm only with `arm`; once the autopilot reports the
// mode and armed, slung is in control and the mission's waypoints start (times relative to that
// moment). It ends — streaming
// stops and the previous mode is requested back — on the stop flag (Ctrl-C, SIGTERM), at the
// end of `duration`, when the pilot or a failsafe changes the mode, or after the hover fallback
// when the position or attitude went stale.
//
// Staleness is judged on the autopilot's own stamps: a stream is stale when the newest telemetry
// the autopilot sent (any stream) is more than its limit newer than the stream's last sample —
// it stopped while the autopilot kept talking — which neither computer's load can fake; and all
// of it is stale when no stamped telemetry arrived for link_timeout on slung's clock (the
// autopilot or the link went silent).
#include "slung/bridge/link.hpp"
#include "slung/common/validation.hpp"
#include "slung/control/controller.hpp"
#include "slung/control/trajectory_planner.hpp"

#include <atomic>
#include <functional>
#include <iosfwd>
#include <memory>
#include <string>
#include <vector>

namespace slung::bridge {

struct FlyOptions {
  std::string vehicle_file;  ///< vehicle file with `autopilot:` and `thrust_model:` sections
  std::string connect;       ///< link URL (link.hpp)
  std::string mission_file;  ///< optional: `points:` with t relative to the take-over
  std::string log_path = "fly_log.csv";
  bool arm = false;          ///< arm the vehicle if it is disarmed (never otherwise)
  double duration = 0.0;     ///< [s] after the take-over, then hand back (0: until stopped)
  double rate_hz = 100.0;    ///< control rate
  /// Gives up when the autopilot has not answered for this long before the take-over [s].
  double connect_timeout = 30.0;
  /// Threaded (deployment: the generator plans beside the tick); Synchronous plans inline, so a
  /// test on its own clock is deterministic.
  control::PlannerMode planner = control::PlannerMode::Threaded;
  const std::atomic<bool>* stop = nullptr;  ///< set (e.g. by a signal handler) to end the flight
  std::ostream* out = nullptr;              ///< progress and the summary
};

/// vehicle_file and log_path given, duration in [0, 86400] s, rate_hz in [10, 1000] Hz,
/// connect_timeout in (0, 3600] s (the validation convention: common/validation.hpp).
FieldErrors validate(const FlyOptions& o);
/// Throws ValidationError naming every rejected field; FlySession's constructor calls it.
const FlyOptions& requireValid(const FlyOptions& o);

/// Why the session ended. `slung fly` exits with 3 on StaleMeasurements, NoAutopilot and
/// Refused, 0 otherwise.
enum class FlyEnd { Stopped, Duration, ModeChanged, StaleMeasurements, NoAutopilot, Refused };

/// What the session does (the fly log's `phase` column).
enum class FlyPhase { Waiting, Streaming, InControl, Fallback, Done };
const char* toString(FlyPhase p) noexcept;

struct FlySummary {
  FlyEnd end = FlyEnd::Stopped;
  std::string reason;            ///< one line for the operator
  bool took_over = false;
  double flown = 0.0;            ///< [s] in control
  long ticks = 0, ticks_in_control = 0, overruns = 0;
  long status_counts[5] = {0, 0, 0, 0, 0};  ///< per control::Status
  double latency_median_ms = 0.0, latency_max_ms = 0.0;  ///< measurement received → set-point sent
  long latency_samples = 0;
  unsigned long rx_frames = 0, rx_malformed = 0, rx_foreign = 0, rx_out_of_order = 0, tx_frames = 0;
  double hover_throttle = 0.0;   ///< final estimate
  std::string time_source;       ///< "timesync", "stamps" or "none"
};

/// One flight, tick by tick: runFly drives it on the steady clock; a test drives it on its own
/// clock through a link of its own.
class FlySession {
 public:
  /// Reads the files, builds the controller, opens the log. `clock` gives slung's time [s]
  /// (monotonic); every frame is stamped with it on arrival. Throws on setup errors.
  FlySession(const FlyOptions& options, std::unique_ptr<Link> link, std::function<double()> clock);
  ~FlySession();
  FlySession(const FlySession&) = delete;
  FlySession& operator=(const FlySession&) = delete;

  /// Parses what the link delivered. Allocates nothing.
  void receive() noexcept;
  /// Sleeps until the link has data or `timeout_s` passed; true when readable.
  bool waitReadable(double timeout_s) noexcept;
  /// One control tick: measurement → controller → set-point → log row. Allocates nothing
  /// (except for the operator's event lines). Returns false once the session has ended.
  bool tick() noexcept;
  /// Ends the session: streaming stops; after Stopped or Duration the previous mode is
  /// requested back (for up to 1.5 s); the log is flushed. Returns the summary.
  FlySummary finish();

  FlyPhase phase() const noexcept;
  double period() const noexcept;  ///< [s] between ticks

 private:
  class Impl;
  std::unique_ptr<Impl> impl_;
};

/// Runs a flight on the steady clock; throws only on setup errors (bad files, the link cannot
/// be opened).
FlySummary runFly(const FlyOptions& options);

/// Prints the summary (the lines `slung fly` ends with).
void printFlySummary(std::ostream& out, const FlySummary& s);

/// Column names of the fly log: io::logColumns() — `slung sim`'s log.csv columns, with the
/// autopilot's estimate where the simulator has the truth, NaN for what no autopilot measures —
/// then flyLinkColumns().
const std::vector<std::string>& flyLogColumns();
/// The link's columns that follow: phase, in_control, custom_mode, armed, thrust_norm,
/// hover_throttle, position_age, attitude_age, imu_age (on the autopilot's stamps [s]),
/// link_silence (since the last telemetry [s]), loop_latency_ms, rx_frames, rx_malformed,
/// rx_foreign, rx_out_of_order, tx_frames, time_offset [s].
const std::vector<std::string>& flyLinkColumns();

/// Mission waypoints from a file with `points: [{t, position: [x, y, z], yaw}]` (the scenario
/// waypoint format; t relative to the take-over [s], positions in ENU of the autopilot's local
/// origin [m]), or from a scenario file whose reference is of type waypoints. Throws
/// io::YamlError at the offending line.
std::vector<control::Waypoint> loadMission(const std::string& path);

}  // namespace slung::bridge
