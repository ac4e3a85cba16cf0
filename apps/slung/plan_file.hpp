#pragma once
// `slung plan`'s input (a plan file, plans/*.yaml, or waypoints from the command line) and what
// it reports about a plan: peak swing, tilt and speed, the end state and each waypoint's arrival
// error. Used by `slung plan` and `slung report`. Format: docs/file-formats.md, "Plan files".
#include "slung/control/trajectory_generator.hpp"
#include "slung/model/vehicle_params.hpp"

#include <Eigen/Core>

#include <string>
#include <vector>

namespace slung::app {

struct PlanInput {
  std::string name = "plan";
  model::VehicleParams vehicle;
  control::TrajectoryGeneratorSettings settings;
  Eigen::Vector3d start{0.0, 0.0, 2.0};  ///< UAV position at start_time, at rest [m]
  double start_time = 0.0;               ///< [s]
  std::vector<control::Waypoint> waypoints;
};

/// Reads a plan file. Throws io::YamlError naming file, line and key; a scenario file gets an
/// error saying that `slung sim` reads it.
PlanInput loadPlanInput(const std::string& path);

/// "t,x,y,z[,yaw]" → waypoint. Throws std::invalid_argument.
control::Waypoint parseWaypoint(const std::string& text);

struct PlanSummary {
  double max_swing = 0.0;       ///< [rad]
  double max_tilt = 0.0;        ///< max |θ|, |φ| [rad]
  double max_tilt_cmd = 0.0;    ///< max |θ_d|, |φ_d| [rad]
  double max_speed_axis = 0.0;  ///< max |vx|, |vy| [m/s]
  double max_speed = 0.0;       ///< max horizontal speed norm [m/s]
  double final_swing = 0.0, final_speed = 0.0, final_error = 0.0;  ///< at the plan's end
  std::vector<double> arrival_error;          ///< at the requested time [m]
  std::vector<double> arrival_error_retimed;  ///< at the re-timed arrival [m]
};

/// Summary of the generator's current plan.
PlanSummary summarise(const control::TrajectoryGenerator& tg);

/// Writes the plan (t, state, input, yaw, target, swing per knot) as CSV. Throws on I/O errors.
void writePlanCsv(const control::TrajectoryGenerator& tg, const std::string& path);

}  // namespace slung::app
