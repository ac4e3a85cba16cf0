#pragma once
// A sweep expanded into its cases (one scenario each) and runs (a case flown by one
// controller). Every run's scenario is a scenario file's text, parsed by the simulator's own
// loader: `slung sim` on that text is the same run, and it is what summary.json points to.
#include "slung/sim/scenario_yaml.hpp"
#include "slung/sweep/criteria.hpp"
#include "slung/sweep/sweep_file.hpp"

#include <string>
#include <utility>
#include <vector>

namespace slung::sweep {

struct Case {
  int id = 0;              ///< 0-based, in group order, then grid point, then sample
  std::size_t group = 0;   ///< index into SweepFile::groups
  int sample = 0;          ///< index within the group
  /// The varied values, (column, value as YAML text or option label), in the group's order.
  std::vector<std::pair<std::string, std::string>> values;
};

struct PlannedRun {
  int id = 0;               ///< case id × controllers + controller index
  int case_id = 0;
  std::size_t controller = 0;  ///< index into SweepFile::controllers
  std::string scenario_yaml;   ///< the scenario file of this run
  sim::ScenarioFile file;      ///< scenario_yaml, parsed
  Limits limits;               ///< what feasibility is judged against
};

struct SweepPlan {
  SweepFile sweep;
  std::vector<Case> cases;
  std::vector<PlannedRun> runs;             ///< case-major
  std::vector<std::string> columns;  ///< every varied column, in first-seen order
};

/// Draws the Monte-Carlo values, builds every case's scenario and parses it. Every value the
/// sweep can produce is checked here, the ends of each range too, before anything runs. Throws
/// io::YamlError naming the sweep file's line of the key whose value makes a bad scenario (a
/// bad base scenario: its own file and line).
SweepPlan planSweep(const SweepFile& sweep);

/// The name each case's scenario gets: "<sweep name>_<case id, 4 digits>".
std::string caseName(const SweepFile& sweep, int case_id);

}  // namespace slung::sweep
