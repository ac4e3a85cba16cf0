#pragma once
// Vehicle files (config/*.yaml): one YAML mapping whose top-level keys are sections, each read
// strictly by its own loader:
//
//   vehicle:            # this file's loader: model::VehicleParams (all keys required)
//     uav_mass: 2.0          # [kg]
//     payload_mass: 0.5      # [kg]
//     cable_length: 1.0      # [m]
//     payload_drag: 0.0      # [N*s/m]
//     gravity: 9.81          # [m/s^2]
//     pitch: {gain: 1.0, time_constant: 0.15}   # inner loop K [-], T [s]
//     roll:  {gain: 1.0, time_constant: 0.15}
//     yaw:   {gain: 1.0, time_constant: 0.15}
//   estimator: ...      # read by the estimator's loader, and so on
//
// kVehicleFileSections is the one list of allowed top-level sections: a new section is added
// there, and read by its own loader from openVehicleFile(path).root().optionalMap("<section>").
#include "slung/io/yaml_reader.hpp"
#include "slung/model/vehicle_params.hpp"

#include <array>
#include <string>
#include <string_view>

namespace slung::io {

/// Allowed top-level sections of a vehicle file ("vehicle" is required, the others optional).
inline constexpr std::array<std::string_view, 7> kVehicleFileSections = {
    "vehicle",    // physical parameters + inner loop (this file)
    "estimator",  // Kalman filter tuning
    "mpc",        // MPC weights, horizon, limits
    "generator",  // trajectory generator settings
    "se3",        // SE(3) baseline controller gains
    "autopilot",     // slung fly: PX4 / ArduPilot profile (bridge/src/fly_yaml.cpp)
    "thrust_model",  // slung fly: newtons -> normalised thrust (bridge/src/fly_yaml.cpp)
};

/// Parses a vehicle file and checks its top-level sections against kVehicleFileSections.
YamlFile openVehicleFile(const std::string& path);

/// Reads and validates a `vehicle:` mapping. Throws YamlError: unknown/missing key, wrong type,
/// or a value out of range (validation message at the key's line, e.g.
/// "f450.yaml:4: vehicle.payload_mass: payload_mass = -1 is out of range: must be > 0 kg").
model::VehicleParams readVehicleParams(const YamlMap& vehicle);

/// openVehicleFile(path) + readVehicleParams of its `vehicle` section.
model::VehicleParams loadVehicleParams(const std::string& path);

/// The default vehicle file, config/f450.yaml: looked up under `source_dir` (if not empty), then
/// relative to `executable` (../../config, ../share/slung/config), then the working directory.
/// Returns "" when none exists.
std::string findDefaultVehicleFile(const std::string& source_dir, const std::string& executable);

}  // namespace slung::io
