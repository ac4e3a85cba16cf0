#pragma once
// The `estimator:` section of a vehicle file: tuning of estimation::SwingEstimator. Every key is
// optional (default: EstimatorSettings' default); unknown keys, wrong types, wrong vector lengths
// and out-of-range values are errors naming the file, line and key:
//
//   estimator:
//     process_std: [0.001, 0.001, 0.001, 0.001, 0.001, 0.03, 0.03, 0.1, 0.05, 0.05, 0.05, 0.05]
//                               # 12, state.hpp order, [unit/sqrt(s)]
//     position_std: [0.01, 0.01, 0.01]   # [m]
//     attitude_std: [0.005, 0.005]       # (pitch, roll) [rad]
//     position_latency: 0.05             # [s]
//     estimate_force: true
//     force_std: [0.15, 0.15, 0.15]      # [N/sqrt(s)]
//     force_adapt_max_scale: 4           # gusts: up to this x force_std horizontally (1: off)
//     force_adapt_time: 3                # [s]
//     estimate_attitude_bias: false
//     attitude_bias_std: [0.002, 0.002]  # [rad/sqrt(s)]
//     estimate_attitude_offset: true     # the offset the flight controller flies on, body frame
//     attitude_offset_std: [0.001, 0.001]  # [rad/sqrt(s)]
//     start_at_rest: true                # the start: hovering at rest, the payload hanging
//     at_rest_std: {velocity: 0.1, swing: 0.05, swing_rate: 0.1}
//     initial_std: {position: 1.0, swing: 0.3, velocity: 1.0, swing_rate: 1.0,
//                   attitude: 0.1, force: 2.0, attitude_bias: 0.05, attitude_offset: 0.05}
//     max_gap: 0.5                       # [s]
//     dt_reuse_tolerance: 1.0e-6         # [s]
//     discretization: zoh                # or euler
//     specific_force_std: [0.2, 0.2]     # accelerometer (x, y) [m/s^2]
//     specific_force_std_z: 0.5          # accelerometer, vertical [m/s^2]
//     specific_force_start_delay: 0.0    # [s]
//     specific_force_max_tilt: 0.6       # [rad]
//     cable_tension_from_accelerometer: true   # learn the cable's pull (swing_estimator.hpp)
//     cable_tension_time_constant: 2.0   # [s]
//     hover_speed: 0.5                   # [m/s]; hover tuning (estimator_settings.hpp)
//     hover_velocity_scale: 0.5
//     hover_position_scale: 3.0
//     detect_kicks: true                 # GLR kick detector (jump_detector.hpp)
//     kick_threshold: 25                 # on a chi-square(2) statistic
//     kick_window: 0.9                   # [s]
//     kick_confirm: 0.1                  # [s]
//     kick_holdoff: 0.5                  # [s]
//     kick_max_jump: 3.0                 # [rad/s]
//     kick_max_tilt: 0.1                 # [rad]
//     kick_max_speed: 1.0                # [m/s]
#include "slung/estimation/estimator_settings.hpp"
#include "slung/io/yaml_reader.hpp"

#include <string>

namespace slung::io {

/// Reads and validates an `estimator:` mapping. Throws YamlError.
estimation::EstimatorSettings readEstimatorSettings(const YamlMap& estimator);
/// Same, with the keys present in `estimator` replacing those of `base` (a scenario's overrides
/// of the vehicle file's tuning).
estimation::EstimatorSettings readEstimatorSettings(const YamlMap& estimator,
                                                    const estimation::EstimatorSettings& base);

/// The `estimator` section of vehicle file `path` (defaults when the section is absent).
estimation::EstimatorSettings loadEstimatorSettings(const std::string& path);

}  // namespace slung::io
