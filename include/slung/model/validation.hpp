#pragma once
// Validation of VehicleParams. Setup path only (allocates): the model objects validate once in
// their constructors, so the per-tick functions never re-check.
//
// Two forms:
//  - validate(p) returns every violation (empty: valid) — for tools that report all at once;
//  - requireValid(p) throws InvalidParameters listing them all — what constructors call.
#include "slung/model/vehicle_params.hpp"

#include <stdexcept>
#include <string>
#include <vector>

namespace slung::model {

/// One rejected field.
struct ParamError {
  std::string field;    ///< struct path, e.g. "payload_mass" or "pitch.time_constant"
  double value;         ///< the rejected value (may be NaN/inf)
  std::string message;  ///< e.g. "payload_mass = -1 is out of range: must be > 0 kg"
};

/// All violations of the allowed ranges documented in vehicle_params.hpp; empty when valid.
/// Ranges: uav_mass, payload_mass, cable_length, gravity > 0; payload_drag ≥ 0;
/// {pitch,roll,yaw}.gain > 0 and .time_constant > 0; rotor_count an integer in [1, 16];
/// rotor_max_thrust > 0 and maxThrust() = rotor_count·rotor_max_thrust > hoverThrust() (reported
/// on rotor_max_thrust); every value finite.
std::vector<ParamError> validate(const VehicleParams& p);

/// Thrown by requireValid(); what() joins every message with "; ".
class InvalidParameters : public std::invalid_argument {
 public:
  explicit InvalidParameters(std::vector<ParamError> errors);
  const std::vector<ParamError>& errors() const noexcept { return errors_; }

 private:
  std::vector<ParamError> errors_;
};

/// Throws InvalidParameters when validate(p) is not empty.
void requireValid(const VehicleParams& p);

}  // namespace slung::model
