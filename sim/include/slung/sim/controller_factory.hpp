#pragma once
// Which position controller a scenario flies (`controller: se3`). The table lives in
// controller_factory.cpp; adding a controller is one entry there:
//
//   {"mpc", "QP model predictive controller with Kalman filter and sway-free generator",
//    [](const ControllerContext& c) -> std::unique_ptr<control::Controller> {
//      return std::make_unique<control::MpcController>(c.vehicle, loadMpcParams(c.vehicle_file));
//    }},
//
// and the scenario loader, `slung sim` and `slung compare` accept the new name at once.
#include "slung/control/controller.hpp"
#include "slung/estimation/estimator_settings.hpp"
#include "slung/model/vehicle_params.hpp"

#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace slung::sim {

/// What a controller is built from.
struct ControllerContext {
  model::VehicleParams vehicle;  ///< what the controller is told (scenario overrides applied)
  std::string vehicle_file;      ///< the vehicle file, for the controller's own tuning section
  estimation::EstimatorSettings estimator;  ///< filter tuning (Scenario::estimator)
  /// Run a filter beside a controller that has none (Scenario::observe).
  bool observe = false;
};

struct Scenario;
struct ScenarioFile;
/// The context a scenario file asks for (vehicle, its file, the filter tuning and `observe`).
ControllerContext contextFor(const ScenarioFile& file);
/// Same, for a scenario built in code; `vehicle_file` may be empty (defaults).
ControllerContext contextFor(const Scenario& scenario, const std::string& vehicle_file);

struct ControllerEntry {
  std::string_view name;     ///< the scenario's `controller:` value
  std::string_view summary;  ///< one line for help texts
  std::function<std::unique_ptr<control::Controller>(const ControllerContext&)> make;
};

/// Every known controller, in table order.
const std::vector<ControllerEntry>& controllerTable();
/// Their names, e.g. {"se3"}.
std::vector<std::string> controllerNames();
/// "se3, mpc" — for error messages.
std::string controllerNameList();
/// Builds `name`. Throws std::invalid_argument listing the known names if unknown; the
/// controller's own constructor may throw std::invalid_argument on bad parameters.
std::unique_ptr<control::Controller> makeController(std::string_view name, const ControllerContext& context);

}  // namespace slung::sim
