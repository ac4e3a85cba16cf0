#pragma once
// A controller for plant tests that must not depend on any closed-loop tuning: it commands a
// fixed attitude and thrust.
#include "slung/control/controller.hpp"

#include <span>

namespace slung::sim::testing {

/// Commands a fixed attitude and thrust: with level attitude and hover thrust the UAV is free
/// to move horizontally, so the payload swings at the model's free-swing frequency.
class OpenLoop final : public control::Controller {
 public:
  explicit OpenLoop(control::Command c) : command_(c) {}
  bool setWaypoints(std::span<const control::Waypoint>) override { return true; }
  control::Output update(const control::Measurement&) noexcept override {
    control::Output o;
    o.command = command_;
    o.status = control::Status::Ok;
    return o;
  }
  std::string_view name() const override { return "open_loop"; }

 private:
  control::Command command_;
};

}  // namespace slung::sim::testing
