#include "slung/sim/scenario_run.hpp"

#include "slung/sim/controller_factory.hpp"

namespace slung::sim {

Result runScenarioFile(const ScenarioFile& file, const RunOptions& options) {
  const auto controller = makeController(file.scenario.controller, contextFor(file));
  return runScenario(file.scenario, *controller, options);
}

}  // namespace slung::sim
