#pragma once
// Validation of VehicleParams (the convention of slung/common/validation.hpp). Setup path only
// (allocates): the model objects validate once in their constructors, so the per-tick functions
// never re-check.
#include "slung/common/validation.hpp"
#include "slung/model/vehicle_params.hpp"

namespace slung::model {

/// Every violation of the ranges documented in vehicle_params.hpp; empty when valid.
/// Ranges: uav_mass, payload_mass, cable_length, gravity > 0; payload_drag ≥ 0;
/// {pitch,roll,yaw}.gain > 0 and .time_constant > 0; rotor_count an integer in [1, 16];
/// rotor_max_thrust > 0 and maxThrust() = rotor_count·rotor_max_thrust > hoverThrust() (reported
/// on rotor_max_thrust); every value finite.
FieldErrors validate(const VehicleParams& p);

/// Throws ValidationError listing every violation; returns p when valid.
const VehicleParams& requireValid(const VehicleParams& p);

}  // namespace slung::model
