#pragma once
// `slung sim SCENARIO --serve-mavlink URL`: the scenario's MuJoCo plant in real time behind a
// MAVLink endpoint that behaves like a PX4 multicopter:
//  - HEARTBEAT at 1 Hz with PX4's custom mode (main mode in bits 16–23), armed, in flight;
//  - telemetry in NED/FRD from the scenario's sensor models (their rates, noise, latency and
//    outages): LOCAL_POSITION_NED, ATTITUDE_QUATERNION, HIGHRES_IMU, stamped with the
//    vehicle's boot clock; TIMESYNC answered; SET_MESSAGE_INTERVAL acknowledged (the rates stay
//    the scenario's, as a real vehicle's sensors do);
//  - COMMAND_LONG DO_SET_MODE (OFFBOARD, POSCTL, AUTO.LOITER) and COMPONENT_ARM_DISARM answered
//    with COMMAND_ACK; OFFBOARD only after ≥ 1 s of set-points at > 2 Hz (PX4's rule);
//  - SET_ATTITUDE_TARGET (attitude + normalised thrust, ids 1/1 or 0) fed to the simulated
//    inner loop in OFFBOARD; a quaternion with |q| < 0.001 or non-finite values is ignored;
//  - offboard loss: no set-point for offboard_loss_timeout (COM_OF_LOSS_T, 1 s) → AUTO.LOITER,
//    holding where it is. Outside OFFBOARD the vehicle holds position on its own position loop
//    (slung's SE(3) controller on the true state standing in for PX4's).
// Normalised thrust u maps to F = u·F_max with F_max the plant's rotor count × max rotor thrust
// (PX4 with THR_MDL_FAC matched to the propulsion).
#include "slung/sim/log.hpp"
#include "slung/sim/metrics.hpp"
#include "slung/sim/scenario.hpp"

#include <atomic>
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

namespace slung::bridge {

struct SimVehicleOptions {
  std::string url;  ///< udp://127.0.0.1:PORT (listened on; PORT 0: the system picks one)
  double offboard_loss_timeout = 1.0;  ///< COM_OF_LOSS_T [s]
  double boot_time = 42.0;             ///< the vehicle's clock at the start [s]
  const std::atomic<bool>* stop = nullptr;
  std::ostream* out = nullptr;  ///< event lines ("listening on …", "mode OFFBOARD …", …)
};

struct SimVehicleResult {
  std::vector<sim::LogRow> log;  ///< ground truth, per 100 Hz tick
  /// Metrics against the scenario's reference started at the take-over (when there was one).
  std::optional<sim::Metrics> metrics;
  std::optional<double> offboard_at;    ///< [s] sim time of the first OFFBOARD entry
  std::optional<double> offboard_lost;  ///< [s] first offboard loss
  double offboard_gap = 0.0;            ///< time without set-points when it was lost [s]
  long setpoints = 0, ignored_setpoints = 0;
  int physics_warnings = 0;
};

/// Runs until scenario.duration of (real) time has passed or `stop` is set. Throws on setup
/// errors (bad scenario, the port cannot be bound).
SimVehicleResult serveMavlink(const sim::Scenario& scenario, const SimVehicleOptions& options);

}  // namespace slung::bridge
