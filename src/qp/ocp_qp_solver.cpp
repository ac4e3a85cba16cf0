// OcpQpSolver: settings checks, kernel selection, status names.
#include "slung/qp/ocp_qp_solver.hpp"

#include "ipm_core.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace slung::qp {

const char* toString(SolveStatus s) {
  switch (s) {
    case SolveStatus::solved: return "solved";
    case SolveStatus::max_iterations: return "max_iterations";
    case SolveStatus::time_limit: return "time_limit";
    case SolveStatus::step_failure: return "step_failure";
    case SolveStatus::nan_in_data: return "nan_in_data";
    case SolveStatus::infeasible: return "infeasible";
    case SolveStatus::invalid_input: return "invalid_input";
  }
  return "unknown";
}

InputCheck checkSettings(const OcpQpSettings& s) {
  auto bad = [](const char* field, double v, const char* range) {
    return InputCheck{InputError::invalid_settings,
                      std::string("settings.") + field + " = " + std::to_string(v) +
                          ", allowed " + range};
  };
  auto positive = [](double v) { return v > 0.0 && !std::isnan(v); };
  if (s.max_iterations < 1) return bad("max_iterations", s.max_iterations, ">= 1");
  if (!positive(s.tol_stat)) return bad("tol_stat", s.tol_stat, "> 0");
  if (!positive(s.tol_eq)) return bad("tol_eq", s.tol_eq, "> 0");
  if (!positive(s.tol_ineq)) return bad("tol_ineq", s.tol_ineq, "> 0");
  if (!positive(s.tol_comp)) return bad("tol_comp", s.tol_comp, "> 0");
  if (!positive(s.mu0) || !std::isfinite(s.mu0)) return bad("mu0", s.mu0, "> 0, finite");
  if (!positive(s.warm_start_min) || !std::isfinite(s.warm_start_min))
    return bad("warm_start_min", s.warm_start_min, "> 0, finite");
  if (!(s.fraction_to_boundary > 0.0 && s.fraction_to_boundary < 1.0))
    return bad("fraction_to_boundary", s.fraction_to_boundary, "(0, 1)");
  if (!(s.min_step > 0.0 && s.min_step < 1.0)) return bad("min_step", s.min_step, "(0, 1)");
  if (!(s.reg >= 0.0) || !std::isfinite(s.reg)) return bad("reg", s.reg, ">= 0, finite");
  if (!positive(s.time_limit)) return bad("time_limit", s.time_limit, "> 0 [s]");
  return {};
}

struct OcpQpSolver::Impl {
  OcpQpDims dims;
  OcpQpSettings settings;
  std::unique_ptr<detail::CoreBase> core;
};

OcpQpSolver::OcpQpSolver(const OcpQpDims& dims, const OcpQpSettings& settings)
    : impl_(std::make_unique<Impl>()) {
  if (auto c = checkDims(dims); !c.ok()) throw std::invalid_argument(c.message);
  if (auto c = checkSettings(settings); !c.ok()) throw std::invalid_argument(c.message);
  impl_->dims = dims;
  impl_->settings = settings;
  // Fixed-size kernels for the slung MPC/generator model (12 states, 3 inputs); any other size
  // runs the same algorithm on dynamic-size Eigen matrices.
  if (dims.nx == 12 && dims.nu == 3)
    impl_->core = std::make_unique<detail::Core<12, 3>>(dims);
  else
    impl_->core = std::make_unique<detail::Core<Eigen::Dynamic, Eigen::Dynamic>>(dims);
}

OcpQpSolver::~OcpQpSolver() = default;
OcpQpSolver::OcpQpSolver(OcpQpSolver&&) noexcept = default;
OcpQpSolver& OcpQpSolver::operator=(OcpQpSolver&&) noexcept = default;

const OcpQpDims& OcpQpSolver::dims() const { return impl_->dims; }
const OcpQpSettings& OcpQpSolver::settings() const { return impl_->settings; }

InputCheck OcpQpSolver::setSettings(const OcpQpSettings& settings) {
  InputCheck c = checkSettings(settings);
  if (c.ok()) impl_->settings = settings;
  return c;
}

SolveInfo OcpQpSolver::solve(const OcpQp& qp, OcpQpSolution& sol) {
  return impl_->core->solve(qp, sol, false, impl_->settings);
}

SolveInfo OcpQpSolver::solveWarm(const OcpQp& qp, OcpQpSolution& sol) {
  return impl_->core->solve(qp, sol, true, impl_->settings);
}

}  // namespace slung::qp
