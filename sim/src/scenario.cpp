#include "slung/sim/scenario.hpp"

#include "slung/model/validation.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace slung::sim {
namespace {

// n such that rate_high = n·rate_low exactly (to 1e-9), else 0.
int ratio(double high, double low) {
  const double r = high / low;
  const double n = std::round(r);
  return (n >= 1.0 && std::abs(r - n) < 1e-9 * n) ? static_cast<int>(n) : 0;
}

[[noreturn]] void fail(const std::string& field, double value, const std::string& allowed) {
  std::ostringstream msg;
  msg << "scenario: '" << field << "' = " << value << " is invalid: must be " << allowed;
  throw std::invalid_argument(msg.str());
}

}  // namespace

void Scenario::syncPlantWithVehicle() {
  plant.uav_mass = vehicle.uav_mass;
  plant.payload_mass = vehicle.payload_mass;
  plant.cable_length = vehicle.cable_length;
  plant.gravity = vehicle.gravity;
  syncRotorsWithVehicle();
}

void Scenario::syncRotorsWithVehicle() {
  // The plant is a quad-X: its four rotors share the vehicle's capacity, whatever its rotor count.
  plant.setRotorMaxThrust(vehicle.maxThrust() / static_cast<double>(plant.rotors().size()));
}

int Scenario::physicsStepsPerInnerTick() const { return ratio(1.0 / plant.timestep, inner_loop.rate_hz); }

int Scenario::physicsStepsPerControllerTick() const {
  return ratio(1.0 / plant.timestep, controller_rate_hz);
}

void Scenario::validate() const {
  model::requireValid(vehicle);
  plant.validate();
  inner_loop.validate();
  if (!(std::isfinite(duration) && duration > 0.0 && duration <= 3600.0)) {
    fail("duration", duration, "in (0, 3600] s");
  }
  if (!(std::isfinite(controller_rate_hz) && controller_rate_hz >= 1.0 &&
        controller_rate_hz <= inner_loop.rate_hz)) {
    fail("controller_rate", controller_rate_hz, "in [1, inner_loop.rate] Hz");
  }
  if (physicsStepsPerInnerTick() == 0) {
    fail("inner_loop.rate", inner_loop.rate_hz, "a divisor of the physics rate 1/plant.timestep");
  }
  if (physicsStepsPerControllerTick() == 0 ||
      physicsStepsPerControllerTick() % physicsStepsPerInnerTick() != 0) {
    fail("controller_rate", controller_rate_hz, "a divisor of the inner loop rate");
  }
  for (const auto* ch : {&sensors.position, &sensors.attitude}) {
    const char* nm = ch == &sensors.position ? "sensors.position" : "sensors.attitude";
    if (!(std::isfinite(ch->rate_hz) && ch->rate_hz > 0.0 && ch->rate_hz <= 1.0 / plant.timestep)) {
      fail(std::string(nm) + ".rate", ch->rate_hz, "in (0, physics rate] Hz");
    }
    if (!(std::isfinite(ch->noise_std) && ch->noise_std >= 0.0)) fail(std::string(nm) + ".noise_std", ch->noise_std, ">= 0");
    if (!(std::isfinite(ch->latency) && ch->latency >= 0.0 && ch->latency <= 1.0)) fail(std::string(nm) + ".latency", ch->latency, "in [0, 1] s");
    if (!(ch->dropout_probability >= 0.0 && ch->dropout_probability < 1.0)) {
      fail(std::string(nm) + ".dropout_probability", ch->dropout_probability, "in [0, 1)");
    }
  }
  if (!sensors.attitude_offset.allFinite()) fail("sensors.attitude.offset", sensors.attitude_offset.norm(), "finite");
  if (!wind.mean.allFinite()) fail("disturbances.wind.mean", wind.mean.norm(), "finite");
  if (!(wind.gust_std.allFinite() && wind.gust_std.minCoeff() >= 0.0)) {
    fail("disturbances.wind.gust_std", wind.gust_std.minCoeff(), ">= 0 on every axis");
  }
  if (!(std::isfinite(wind.gust_time_constant) && wind.gust_time_constant > 0.0)) {
    fail("disturbances.wind.gust_time_constant", wind.gust_time_constant, "> 0 s");
  }
  for (const auto& f : forces) {
    if (!(std::isfinite(f.start) && f.start >= 0.0)) fail("disturbances.forces[].time", f.start, ">= 0 s");
    if (!(f.duration > 0.0)) fail("disturbances.forces[].duration", f.duration, "> 0 s");
    if (f.kind == ScriptedForce::Kind::Impulse && !std::isfinite(f.duration)) {
      fail("disturbances.forces[].duration", f.duration, "finite for an impulse");
    }
    if (!f.value.allFinite()) fail("disturbances.forces[].value", f.value.norm(), "finite");
  }
  if (initial_position && !initial_position->allFinite()) fail("initial.position", initial_position->norm(), "finite");
  if (!(initial_tilt.allFinite() && initial_tilt.cwiseAbs().maxCoeff() < 1.0)) {
    fail("initial tilt", initial_tilt.cwiseAbs().maxCoeff(), "finite, |angle| < 1 rad (a wind the vehicle cannot hold?)");
  }
  if (!(initial_payload_angles.allFinite() && initial_payload_angles.cwiseAbs().maxCoeff() < 1.5)) {
    fail("initial.payload_angles", initial_payload_angles.cwiseAbs().maxCoeff(), "finite, |angle| < 1.5 rad");
  }
}

}  // namespace slung::sim
