#pragma once
// Runs a scenario in closed loop: physics at 1/plant.timestep, the flight controller's inner
// loop at inner_loop.rate_hz, sensors at their rates, Controller::update at controller_rate_hz
// (100 Hz). The controller sees only the sensors' measurements — unless it implements
// control::GroundTruthInput and wantsGroundTruth(): then it gets the true state (state.hpp yaw
// layout, cable angles of the attachment→payload direction) right before every update().
#include "slung/control/controller.hpp"
#include "slung/sim/log.hpp"
#include "slung/sim/metrics.hpp"
#include "slung/sim/plant.hpp"
#include "slung/sim/scenario.hpp"

#include <functional>
#include <iosfwd>
#include <string>
#include <vector>

namespace slung::sim {

struct RunOptions {
  /// Prints a progress line to this stream every ~10 % (nullptr: silent).
  std::ostream* progress = nullptr;
  /// Called every `frame_interval` simulated seconds with the plant (for rendering frames).
  std::function<void(const Plant&)> on_frame;
  double frame_interval = 0.5;  ///< [s]
};

struct Result {
  std::vector<LogRow> log;   ///< one row per controller tick
  Metrics metrics;
  std::string controller;    ///< Controller::name()
  int physics_warnings = 0;  ///< MuJoCo warnings (should be 0)
  bool waypoints_accepted = true;  ///< Controller::setWaypoints returned true
};

/// What the metrics need of `scenario` beside the log: `start` [m], the true cable and gravity,
/// the time of the first scripted impulse on the payload [s] (the estimator's convergence is
/// timed from it) and the payload's resting lean in the mean wind at the final heading.
MetricsContext metricsContext(const Scenario& scenario, const Eigen::Vector3d& start);

/// Runs `scenario` with `controller` (already constructed for scenario.vehicle). Validates the
/// scenario first (throws std::invalid_argument); the run itself never throws.
Result runScenario(const Scenario& scenario, control::Controller& controller,
                   const RunOptions& options = {});

}  // namespace slung::sim
