#pragma once
// Generates the MuJoCo model (MJCF XML) of the plant from its parameters, so that no model file
// has to be kept in sync with the vehicle file.
#include "slung/sim/plant_params.hpp"

#include <string>

namespace slung::sim {

/// Names of the MJCF elements the plant looks up after loading.
namespace mjcf_names {
inline constexpr const char* kUav = "uav";
inline constexpr const char* kPayload = "payload";
inline constexpr const char* kAttachSite = "cable_attach";
inline constexpr const char* kPayloadSite = "payload_centre";
inline constexpr const char* kRotorSitePrefix = "rotor";  ///< rotor0 … rotor3
inline constexpr const char* kCablePrefix = "cable";      ///< cable0 … cable{n−1}
inline constexpr const char* kRopeNodePrefix = "rope";    ///< rope1 … rope{n−1}
}  // namespace mjcf_names

/// MJCF text of the plant: a free UAV body with four rotor sites driven by thrust actuators
/// (gear carries the drag torque k_m/k_f), a payload sphere on a free joint, and the cable as
/// spatial tendon(s) with a one-sided length limit (slack below, stiff limit at full length).
/// World z up, gravity (0, 0, −g). Contacts are disabled (a ground plane is drawn only).
/// The params must be valid (PlantParams::validate).
std::string buildMjcf(const PlantParams& p);

}  // namespace slung::sim
