#include "slung/sim/controller_factory.hpp"

#include "slung/control/observed_controller.hpp"
#include "slung/control/se3_controller.hpp"
#include "slung/control/slung_controller.hpp"
#include "slung/io/mpc_yaml.hpp"
#include "slung/sim/scenario.hpp"
#include "slung/sim/scenario_yaml.hpp"

#include <limits>
#include <stdexcept>

namespace slung::sim {

namespace {
/// The MPC stack's settings in the simulator: the vehicle file's `mpc:` and `generator:`
/// sections (io/mpc_yaml.hpp) over the simulator's own defaults — a synchronous planner and no
/// QP wall-time budget (max_iterations still bounds each solve), so that a run depends on its
/// seed only, never on the machine's speed or load — which stay unless the file sets them.
/// The `_no_dhat` entry then turns the disturbance estimate off whatever the file says.
control::SlungControllerSettings mpcSimSettings(const ControllerContext& c, bool truth, bool use_disturbance) {
  control::SlungControllerSettings s;
  s.planner.mode = control::PlannerMode::Synchronous;
  // Receding re-plan from the estimate: one plan spans only N·T = 25 s, and a scenario longer than
  // that (the 40 s figure-8) would otherwise track the plan's frozen last knot after it ends.
  s.planner.replan_period = 1.0;
  s.mpc.time_limit = std::numeric_limits<double>::infinity();
  if (!c.vehicle_file.empty()) s = io::loadMpcStackSettings(c.vehicle_file, s);
  s.estimator = c.estimator;
  if (!use_disturbance) s.mpc.use_disturbance = false;
  s.use_ground_truth = truth;
  return s;
}
}  // namespace

const std::vector<ControllerEntry>& controllerTable() {
  // One entry per controller (see controller_factory.hpp for how to add one).
  static const std::vector<ControllerEntry> table = {
      {"se3", "geometric SE(3) baseline with a payload-unaware shaped reference (thesis 6.5.2)",
       [](const ControllerContext& c) -> std::unique_ptr<control::Controller> {
         std::unique_ptr<control::Controller> se3 =
             std::make_unique<control::Se3Controller>(c.vehicle, control::Se3Settings{});
         if (!c.observe) return se3;
         return std::make_unique<control::ObservedController>(std::move(se3), c.vehicle, c.estimator);
       }},
      // MPC stack: synchronous planner and no QP time budget (mpcSimSettings), so that a run
      // depends on the seed only, never on the machine's load.
      {"mpc", "MPC stack: Kalman filter + sway-free generator + tracking MPC (offset-free)",
       [](const ControllerContext& c) -> std::unique_ptr<control::Controller> {
         return std::make_unique<control::SlungController>(c.vehicle, mpcSimSettings(c, false, true));
       }},
      {"mpc_truth", "MPC stack flying on the simulator's true state (thesis 6.4)",
       [](const ControllerContext& c) -> std::unique_ptr<control::Controller> {
         return std::make_unique<control::SlungController>(c.vehicle, mpcSimSettings(c, true, true));
       }},
      {"mpc_no_dhat", "MPC stack without the disturbance estimate in the prediction",
       [](const ControllerContext& c) -> std::unique_ptr<control::Controller> {
         return std::make_unique<control::SlungController>(c.vehicle, mpcSimSettings(c, false, false));
       }},
  };
  return table;
}

ControllerContext contextFor(const Scenario& scenario, const std::string& vehicle_file) {
  ControllerContext c;
  c.vehicle = scenario.vehicle;
  c.vehicle_file = vehicle_file;
  c.estimator = scenario.estimator;
  c.observe = scenario.observe;
  return c;
}

ControllerContext contextFor(const ScenarioFile& file) { return contextFor(file.scenario, file.vehicle_file); }

std::vector<std::string> controllerNames() {
  std::vector<std::string> names;
  for (const auto& e : controllerTable()) names.emplace_back(e.name);
  return names;
}

std::string controllerNameList() {
  std::string s;
  for (const auto& e : controllerTable()) s += (s.empty() ? "" : ", ") + std::string(e.name);
  return s;
}

std::unique_ptr<control::Controller> makeController(std::string_view name, const ControllerContext& context) {
  for (const auto& e : controllerTable()) {
    if (e.name == name) return e.make(context);
  }
  throw std::invalid_argument("unknown controller '" + std::string(name) + "': known are " + controllerNameList());
}

}  // namespace slung::sim
