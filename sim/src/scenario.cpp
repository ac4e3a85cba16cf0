#include "slung/sim/scenario.hpp"

#include "slung/model/validation.hpp"

#include <cmath>
#include <string>

namespace slung::sim {
namespace {

// n such that rate_high = n·rate_low exactly (to 1e-9), else 0.
int ratio(double high, double low) {
  const double r = high / low;
  const double n = std::round(r);
  return (n >= 1.0 && std::abs(r - n) < 1e-9 * n) ? static_cast<int>(n) : 0;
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

FieldErrors validate(const Scenario& s) {
  FieldChecker c;
  c.nested("vehicle", model::validate(s.vehicle));
  c.nested("plant", validate(s.plant));
  c.nested("inner_loop", validate(s.inner_loop));
  c.check("duration", s.duration, s.duration > 0.0 && s.duration <= 3600.0, "in (0, 3600]", "s");
  c.check("controller_rate", s.controller_rate_hz,
          s.controller_rate_hz >= 1.0 && s.controller_rate_hz <= s.inner_loop.rate_hz,
          "in [1, inner_loop.rate]", "Hz");
  if (c.errors().empty()) {  // the rates below divide by each other
    c.check("inner_loop.rate", s.inner_loop.rate_hz, s.physicsStepsPerInnerTick() != 0,
            "a divisor of the physics rate 1/plant.timestep");
    c.check("controller_rate", s.controller_rate_hz,
            s.physicsStepsPerInnerTick() == 0 ||
                (s.physicsStepsPerControllerTick() != 0 &&
                 s.physicsStepsPerControllerTick() % s.physicsStepsPerInnerTick() == 0),
            "a divisor of the inner loop rate");
  }
  const double physics_rate = 1.0 / s.plant.timestep;
  for (const auto* ch : {&s.sensors.position, &s.sensors.attitude}) {
    const std::string nm = ch == &s.sensors.position ? "sensors.position" : "sensors.attitude";
    c.check(nm + ".rate", ch->rate_hz, ch->rate_hz > 0.0 && ch->rate_hz <= physics_rate,
            "in (0, physics rate]", "Hz");
    c.nonNegative(nm + ".noise_std", ch->noise_std);
    c.inRange(nm + ".latency", ch->latency, 0.0, 1.0, "s");
    c.check(nm + ".dropout_probability", ch->dropout_probability,
            ch->dropout_probability >= 0.0 && ch->dropout_probability < 1.0, "in [0, 1)");
  }
  c.eachFinite("sensors.attitude.offset", s.sensors.attitude_offset, "rad");
  c.eachFinite("disturbances.wind.mean", s.wind.mean, "m/s");
  c.eachNonNegative("disturbances.wind.gust_std", s.wind.gust_std, "m/s");
  c.positive("disturbances.wind.gust_time_constant", s.wind.gust_time_constant, "s");
  for (std::size_t i = 0; i < s.forces.size(); ++i) {
    const ScriptedForce& f = s.forces[i];
    const std::string nm = "disturbances.forces[" + std::to_string(i) + "]";
    c.nonNegative(nm + ".time", f.start, "s");
    if (f.kind == ScriptedForce::Kind::Impulse)
      c.positive(nm + ".duration", f.duration, "s");
    else
      c.checkNotNan(nm + ".duration", f.duration, f.duration > 0.0, "> 0 (inf: to the end)", "s");
    c.eachFinite(nm + ".value", f.value);
  }
  if (s.initial_position) c.eachFinite("initial.position", *s.initial_position, "m");
  for (int i = 0; i < 2; ++i) {
    const double a = s.initial_tilt(i);
    c.check("initial tilt[" + std::to_string(i) + "]", a, std::abs(a) < 1.0,
            "in (-1, 1) (a wind the vehicle cannot hold?)", "rad");
  }
  for (int i = 0; i < 2; ++i) {
    const double a = s.initial_payload_angles(i);
    c.check("initial.payload_angles[" + std::to_string(i) + "]", a, std::abs(a) < 1.5,
            "in (-1.5, 1.5)", "rad");
  }
  return c.take();
}

const Scenario& requireValid(const Scenario& s) {
  throwIfInvalid("Scenario", validate(s));
  return s;
}

}  // namespace slung::sim
