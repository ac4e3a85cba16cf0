#pragma once
// One run of a scenario file as `slung sim` flies it: the controller its `controller:` key names,
// built by the simulator's factory from the file's vehicle and filter tuning, then runScenario.
// `slung sim` and `slung sweep` both go through here, so a sweep's run is the same run.
#include "slung/sim/runner.hpp"
#include "slung/sim/scenario_yaml.hpp"

namespace slung::sim {

/// Builds file.scenario.controller with makeController(contextFor(file)) and runs the scenario.
/// Throws what the controller's constructor and runScenario's validation throw. Every call
/// builds its own plant (MuJoCo model and data) and controller: calls on different threads
/// share nothing.
Result runScenarioFile(const ScenarioFile& file, const RunOptions& options = {});

}  // namespace slung::sim
