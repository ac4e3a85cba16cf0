#pragma once
// The `mpc:` and `generator:` sections of a vehicle file: settings of the tracking MPC
// (control::MpcSettings), of the sway-free trajectory generator
// (control::TrajectoryGeneratorSettings) and of the planner that runs it beside the loop
// (control::PlannerSettings, `generator.planner`). Every key is optional: an absent key keeps
// the value of the `base` settings passed in (the struct defaults, thesis Table 5.3/5.4, or a
// caller's own, e.g. the simulator's deterministic planner). Unknown keys, wrong types and
// out-of-range values are errors naming the file, the line, the key, the value and the allowed
// range, e.g.
//
//   config/f450.yaml:31: mpc.weights.q.phi_l: mpc.weights.q.phi_l = -1 is out of range (allowed: finite, >= 0)
//
// Vectors over the state or the input are mappings by name (any subset), state names
// x y z phi_l theta_l vx vy vz dphi_l dtheta_l theta phi (docs/conventions.md order), input names
// theta_d phi_d thrust:
//
//   mpc:
//     horizon: 100              # N [-], [2, 400]
//     step: 0                   # T_d [s]: 0 = thesis rule clamp(2.5·T_l/N, 0.02, 0.15), or [0.001, 1]
//     tick: 0.01                # controller tick [s], (0, 0.1]
//     weights:
//       q: {x: 100, y: 100, z: 1000, phi_l: 100, theta_l: 100}   # >= 0
//       r: {theta_d: 50, phi_d: 50, thrust: 0.01}                # > 0
//       terminal_scale: 1.0     # P = scale · DARE solution, >= 0
//     limits: {tilt_max: 0.5, speed_max: 5.0, thrust_min_ratio: 0.3, thrust_max_ratio: 1.5,
//              tilt_reserve: 0.3, soft_quadratic: 1000, soft_linear: 1000}
//     use_disturbance: true     # filter's force estimate in the prediction (offset-free)
//     warm_start: true          # from the last tick's solution, moved to this tick's grid
//     max_iterations: 30        # QP iterations per tick, [1, 1000]
//     time_limit: 0.008         # QP wall-time budget per tick [s], > 0 (.inf: none)
//     tolerance: 1.0e-6         # QP KKT tolerances, (0, 1)
//     fallback_max_age: 0.5     # [s], [0, 10]
//   generator:
//     horizon: 250              # N [-], [10, 2000]
//     step: 0.1                 # T [s]: 0 = automatic in [step_min, step_max], or [0.01, 0.5]
//     q: {x: 1, y: 1, z: 100, phi_l: 100, theta_l: 100}
//     r: {theta_d: 0.01, phi_d: 0.01, thrust: 0.001}
//     tilt_max: 0.3             # [rad]
//     speed_max: 4.0            # [m/s]
//     max_iterations: 100       # interior-point iterations per plan (OcpQpSettings)
//     discretization: zoh       # or euler
//     planner: {mode: threaded, replan_period: 1.0, latency: 0.0}   # mode: threaded | synchronous
//   and step_min, step_max, terminal_scale, terminal_rate_weight, arrival_weight, arrival_ramp, swing_max,
//   thrust_min_ratio, thrust_max_ratio, soft_linear, soft_quadratic, retime_accel,
//   retime_settle, vz_nominal, yaw_rate_max, max_waypoints: the fields of
//   TrajectoryGeneratorSettings of the same name (config/f450.yaml lists them all with units).
//
// Setup path only (allocates, throws YamlError).
#include "slung/control/mpc_settings.hpp"
#include "slung/control/slung_controller.hpp"
#include "slung/control/trajectory_generator.hpp"
#include "slung/control/trajectory_planner.hpp"
#include "slung/io/yaml_reader.hpp"

#include <string>

namespace slung::io {

/// Reads and validates an `mpc:` mapping over `base`. Throws YamlError.
control::MpcSettings readMpcSettings(const YamlMap& mpc, const control::MpcSettings& base = {});
/// Reads and validates a `generator:` mapping (without its `planner` sub-map, which it accepts
/// and leaves to readPlannerSettings) over `base`. Throws YamlError.
control::TrajectoryGeneratorSettings readGeneratorSettings(const YamlMap& generator,
                                                           const control::TrajectoryGeneratorSettings& base = {});
/// Reads and validates a `generator.planner:` mapping over `base`. Throws YamlError.
control::PlannerSettings readPlannerSettings(const YamlMap& planner, const control::PlannerSettings& base = {});

/// The `mpc:`, `generator:` and `generator.planner:` sections of vehicle file `path` applied
/// over `base` (absent sections and keys keep base's values). base.estimator and
/// base.use_ground_truth are returned unchanged (the estimator has its own loader,
/// estimator_yaml.hpp). Throws YamlError.
control::SlungControllerSettings loadMpcStackSettings(const std::string& path,
                                                      const control::SlungControllerSettings& base = {});

}  // namespace slung::io
