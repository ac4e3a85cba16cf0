#pragma once
// `slung sim SCENARIO --serve-mavlink URL`: the scenario's MuJoCo plant in real time behind a
// MAVLink endpoint that behaves like a PX4 multicopter (or, with autopilot ArduPilot, like
// ArduCopter):
//  - HEARTBEAT at 1 Hz with the custom mode (PX4: main mode in bits 16–23; ArduCopter: the mode
//    number), armed and in flight — or disarmed, its plant standing still until armed;
//  - telemetry in NED/FRD from the scenario's sensor models (their rates, noise, latency and
//    outages): LOCAL_POSITION_NED, ATTITUDE_QUATERNION, HIGHRES_IMU, and ODOMETRY once asked
//    for with SET_MESSAGE_INTERVAL (id 331), stamped with the vehicle's boot clock; TIMESYNC
//    answered; SET_MESSAGE_INTERVAL acknowledged (the rates stay the scenario's, as a real
//    vehicle's sensors do);
//  - COMMAND_LONG DO_SET_MODE and COMPONENT_ARM_DISARM answered with COMMAND_ACK. PX4:
//    OFFBOARD, POSCTL, AUTO.LOITER; OFFBOARD only after ≥ 1 s of set-points at > 2 Hz (PX4's
//    rule). ArduCopter: GUIDED_NOGPS, GUIDED, LOITER, BRAKE; PARAM_REQUEST_READ of GUID_OPTIONS
//    answered with PARAM_VALUE;
//  - SET_ATTITUDE_TARGET (attitude + normalised thrust, ids 1/1 or 0) fed to the simulated
//    inner loop in OFFBOARD / GUIDED(_NOGPS); a quaternion with |q| < 0.001 or non-finite
//    values is ignored; ArduCopter flies it only with GUID_OPTIONS bit 3 (thrust as thrust,
//    then with angle boost: F = u·F_max / (cos φ·cos θ)), else counts it ignored;
//  - set-point loss: PX4 — none for offboard_loss_timeout (COM_OF_LOSS_T, 1 s) → AUTO.LOITER;
//    ArduCopter — none for 3 s (GUID_TIMEOUT) → levels and holds, staying in the mode. Outside
//    slung's mode the vehicle holds position on its own position loop (slung's SE(3) controller
//    on the true state standing in for the autopilot's);
//  - optionally a pilot who selects slung's mode at pilot_mode_at, and a ground station
//    (system 255) that sends one SET_POSITION_TARGET_LOCAL_NED to slung through the vehicle's
//    link, as a MAVLink router would.
// Normalised thrust u maps to F = u·F_max with F_max the plant's rotor count × max rotor thrust
// (PX4 with THR_MDL_FAC matched to the propulsion, ArduPilot with MOT_THST_EXPO matched).
#include "slung/bridge/fly_settings.hpp"
#include "slung/common/validation.hpp"
#include "slung/sim/log.hpp"
#include "slung/sim/metrics.hpp"
#include "slung/sim/scenario.hpp"

#include <atomic>
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

namespace slung::bridge {

/// A live target the simulated ground station sends to slung.
struct GcsTarget {
  double after_takeover = 0.0;                         ///< [s] after slung's mode was entered
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  ///< ENU [m]
};

struct SimVehicleOptions {
  /// udp://127.0.0.1:PORT (listened on; PORT 0: the system picks one), or pty:// (a serial port
  /// on a new pseudo-terminal; the first line names its other end, serial:///dev/pts/N:115200).
  std::string url;
  AutopilotType autopilot = AutopilotType::Px4;
  int guid_options = 8;   ///< ArduPilot's GUID_OPTIONS (bit 3: thrust read as thrust)
  bool armed = true;      ///< false: disarmed on the spot, plant still, until armed
  std::optional<double> pilot_mode_at;  ///< [s]: the pilot selects OFFBOARD / GUIDED_NOGPS
  std::optional<GcsTarget> gcs_target;
  double offboard_loss_timeout = 1.0;  ///< COM_OF_LOSS_T [s]
  double guided_timeout = 3.0;         ///< ArduPilot's GUID_TIMEOUT [s]
  double boot_time = 42.0;             ///< the vehicle's clock at the start [s]
  const std::atomic<bool>* stop = nullptr;
  std::ostream* out = nullptr;  ///< event lines ("listening on …", "mode OFFBOARD …", …)
};

/// guid_options in [0, 65535], pilot_mode_at in [0, 86400] s, the GCS target finite and not
/// before the take-over, both loss timeouts in (0, 60] s, boot_time in [0, 1e6] s.
FieldErrors validate(const SimVehicleOptions& o);
/// Throws ValidationError naming every rejected field; serveMavlink calls it.
const SimVehicleOptions& requireValid(const SimVehicleOptions& o);

struct SimVehicleResult {
  std::vector<sim::LogRow> log;  ///< ground truth, per 100 Hz tick
  /// Metrics against the scenario's reference started at the take-over (when there was one).
  std::optional<sim::Metrics> metrics;
  std::optional<double> offboard_at;    ///< [s] sim time of the first OFFBOARD entry
  std::optional<double> offboard_lost;  ///< [s] first offboard loss
  double offboard_gap = 0.0;            ///< time without set-points when it was lost [s]
  long setpoints = 0, ignored_setpoints = 0;
  long mode_requests = 0, arm_requests = 0;  ///< DO_SET_MODE / COMPONENT_ARM_DISARM received
  int physics_warnings = 0;
  /// Real time kept: each control tick starts on the wall clock. One the machine delayed by
  /// more than two control periods is a stall: the simulated world paused for it (its clock,
  /// and the stamps it sends, fell behind the wall clock by as much). Count, longest [s], sum [s].
  long ticks = 0, stalls = 0;
  double max_stall = 0.0, stalled = 0.0;
};

/// Runs until scenario.duration of simulated time (real time but for stalls) has passed or `stop` is set. Throws on setup
/// errors (bad scenario, the port cannot be bound).
SimVehicleResult serveMavlink(const sim::Scenario& scenario, const SimVehicleOptions& options);

}  // namespace slung::bridge
