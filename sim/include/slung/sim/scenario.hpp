#pragma once
// A simulation scenario: vehicle, plant, inner loop, controller, reference, disturbances,
// sensors, duration and seed. Loaded from YAML by loadScenario (scenario_yaml.hpp) or built in
// code (tests, `slung compare`).
#include "slung/estimation/estimator_settings.hpp"
#include "slung/model/vehicle_params.hpp"
#include "slung/sim/disturbances.hpp"
#include "slung/sim/inner_loop.hpp"
#include "slung/sim/plant_params.hpp"
#include "slung/sim/reference.hpp"
#include "slung/sim/sensors.hpp"

#include <Eigen/Core>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace slung::sim {

struct Scenario {
  std::string name = "scenario";  ///< for tables and plot titles
  /// What the controller is told about the vehicle (vehicle file + payload/cable overrides).
  model::VehicleParams vehicle;
  /// The physical plant. Its uav_mass, payload_mass and cable_length follow `vehicle` unless the
  /// scenario sets a plant mismatch on purpose (see syncPlantWithVehicle).
  PlantParams plant;
  InnerLoopSettings inner_loop;
  std::string controller = "se3";  ///< a name known to makeController (controller_factory.hpp)
  /// Kalman filter tuning: the vehicle file's `estimator:` section, then the scenario's own
  /// `estimator:` keys on top.
  estimation::EstimatorSettings estimator;
  /// The scenario has an `estimator:` section: a controller without a filter of its own (se3)
  /// gets one beside it (control::ObservedController), so the log and metrics carry est_err_*.
  bool observe = false;
  Reference reference = Reference::fromWaypoints({{0.0, Eigen::Vector3d(0, 0, 2), 0.0}});
  WindParams wind;
  std::vector<ScriptedForce> forces;
  SensorParams sensors;
  double duration = 20.0;           ///< simulated time [s], > 0
  std::uint64_t seed = 1;           ///< seeds wind and sensor noise
  double controller_rate_hz = 100.0;  ///< Controller::update rate [Hz]
  /// Initial UAV position [m] (default: the reference's target at t = 0) and cable angles
  /// (φ_l, θ_l) [rad] (default: hanging at rest).
  std::optional<Eigen::Vector3d> initial_position;
  Eigen::Vector2d initial_payload_angles = Eigen::Vector2d::Zero();
  /// Initial UAV (roll, pitch) [rad] (default level; `initial.at_rest` tilts it against the wind).
  Eigen::Vector2d initial_tilt = Eigen::Vector2d::Zero();

  /// Copies uav_mass, payload_mass, cable_length and gravity from `vehicle` into `plant`, and
  /// syncRotorsWithVehicle().
  void syncPlantWithVehicle();
  /// Sets the plant's rotor speed limit so that its four rotors give the vehicle's thrust
  /// capacity maxThrust() in all (the plant is a quad-X; a vehicle with another rotor count is
  /// flown as the quad-X of the same capacity).
  void syncRotorsWithVehicle();
  /// Number of physics steps per inner-loop tick and per controller tick.
  int physicsStepsPerInnerTick() const;
  int physicsStepsPerControllerTick() const;
};

/// Every field outside its range (slung/common/validation.hpp): the vehicle, plant and inner
/// loop under "vehicle.", "plant.", "inner_loop."; the rates (the controller rate divides the
/// inner-loop rate, which divides the physics rate), duration, sensors, disturbances and the
/// initial state under their YAML key paths. Empty when valid.
FieldErrors validate(const Scenario& s);
/// Throws ValidationError when validate(s) is not empty; returns s.
const Scenario& requireValid(const Scenario& s);

}  // namespace slung::sim
