#pragma once
// Scenario files (scenarios/*.yaml), read strictly: an unknown key, a wrong type or a value out
// of range is an error naming the file, line, key, value and what is allowed, e.g.
//   scenarios/bad.yaml:4: duration: -5 is out of range: must be in (0, 3600] s
// The format is documented in docs/file-formats.md and by the shipped scenarios.
#include "slung/sim/scenario.hpp"

#include <string>

namespace slung::sim {

/// A loaded scenario and where its vehicle came from.
struct ScenarioFile {
  Scenario scenario;
  std::string path;          ///< the scenario file
  std::string vehicle_file;  ///< resolved vehicle file (relative paths: from the scenario's folder)
};

/// Reads and validates a scenario file. Throws io::YamlError (file, line, key) or
/// std::invalid_argument / std::runtime_error with a message naming the problem.
ScenarioFile loadScenario(const std::string& path);
/// The same from text; `name` stands for the file in messages, `base_dir` resolves the vehicle.
ScenarioFile parseScenario(const std::string& text, const std::string& name, const std::string& base_dir);

/// scenarios/mpc_figure8.yaml (slung's MPC on the figure-8), found under the source tree or next to the executable; "" if none.
std::string findDefaultScenario(const std::string& executable);

}  // namespace slung::sim
