#pragma once
// The `estimator:` section of a vehicle file: tuning of estimation::SwingEstimator. Every key is
// optional (default: EstimatorSettings' default); unknown keys, wrong types, wrong vector lengths
// and out-of-range values are errors naming the file, line and key:
//
//   estimator:
//     process_std: [0.001, 0.001, 0.001, 0.001, 0.001, 0.1, 0.1, 0.1, 0.1, 0.1, 0.05, 0.05]
//                               # 12, state.hpp order, [unit/sqrt(s)]
//     position_std: [0.01, 0.01, 0.01]   # [m]
//     attitude_std: [0.005, 0.005]       # (pitch, roll) [rad]
//     position_latency: 0.05             # [s]
//     estimate_force: true
//     force_std: [0.05, 0.05, 0.05]      # [N/sqrt(s)]
//     estimate_attitude_bias: false
//     attitude_bias_std: [0.002, 0.002]  # [rad/sqrt(s)]
//     initial_std: {position: 1.0, swing: 0.3, velocity: 1.0, swing_rate: 1.0,
//                   attitude: 0.1, force: 2.0, attitude_bias: 0.05}
//     max_gap: 0.5                       # [s]
//     dt_reuse_tolerance: 1.0e-6         # [s]
//     discretization: zoh                # or euler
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
