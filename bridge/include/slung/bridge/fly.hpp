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
// mode, the mission's waypoints start (times relative to that moment). It ends — streaming
// stops and the previous mode is requested back — on the stop flag (Ctrl-C, SIGTERM), at the
// end of `duration`, when the pilot or a failsafe changes the mode, or after the hover fallback
// when the position or attitude went stale.
#include "slung/control/controller.hpp"

#include <atomic>
#include <iosfwd>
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
  const std::atomic<bool>* stop = nullptr;  ///< set (e.g. by a signal handler) to end the flight
  std::ostream* out = nullptr;              ///< progress and the summary
};

/// Why the session ended.
enum class FlyEnd { Stopped, Duration, ModeChanged, StaleMeasurements, NoAutopilot, Refused };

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

/// Runs a flight; throws only on setup errors (bad files, the link cannot be opened).
FlySummary runFly(const FlyOptions& options);

/// Prints the summary (the lines `slung fly` ends with).
void printFlySummary(std::ostream& out, const FlySummary& s);

/// Column names of the fly log: `slung sim`'s log.csv columns (with the autopilot's estimate
/// where the simulator has the truth, NaN for what no autopilot measures) + link statistics.
const std::vector<std::string>& flyLogColumns();

/// Mission waypoints from a file with `points: [{t, position: [x, y, z], yaw}]` (the scenario
/// waypoint format; t relative to the take-over [s], positions in ENU of the autopilot's local
/// origin [m]), or from a scenario file whose reference is of type waypoints. Throws
/// io::YamlError at the offending line.
std::vector<control::Waypoint> loadMission(const std::string& path);

}  // namespace slung::bridge
