#include "slung/control/controller.hpp"

namespace slung::control {

std::string_view toString(Status s) {
  switch (s) {
    case Status::Ok: return "ok";
    case Status::SolverFallback: return "solver_fallback";
    case Status::HoverFallback: return "hover_fallback";
    case Status::BadMeasurement: return "bad_measurement";
    case Status::NotInitialised: return "not_initialised";
  }
  return "unknown";
}

}  // namespace slung::control
