// `slung info [--vehicle FILE]`: what the model says about a vehicle — its parameters, the
// pendulum period and MPC step, the hover linear model's eigenvalues, and the measured
// prediction error of the Euler and ZOH discrete models. Bare `slung` runs it until the
// simulator registers a higher-priority default.
#include "command.hpp"
#include "slung/io/vehicle_yaml.hpp"
#include "slung/model/discretization.hpp"
#include "slung/model/dynamics.hpp"
#include "slung/model/helpers.hpp"
#include "slung/model/linearization.hpp"
#include "slung/model/prediction_error.hpp"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

using namespace slung::model;

struct InfoOptions {
  std::string vehicle;
  int horizon = 100;
  double dt = 0.05;
  int steps = 100;
  double swing = 0.2;
};

void printComparison(const Dynamics& model, const LinearModel& lin, const InfoOptions& o) {
  State x0 = State::Zero();
  x0(ix::THETA_L) = o.swing;
  x0(ix::PHI_L) = -0.5 * o.swing;
  const Input u = hoverInput(model.params());
  std::printf("\nprediction error vs RK4 of the nonlinear model (hover model, T = %.0f ms,\n"
              "from θ_l = %.2f, φ_l = %.2f rad at rest, hover thrust, N = %d steps):\n",
              o.dt * 1e3, x0(ix::THETA_L), x0(ix::PHI_L), o.steps);
  std::printf("  %-6s %12s %12s %14s %14s %9s\n", "method", "1 step", "1 step", "max over", "max over",
              "spectral");
  std::printf("  %-6s %12s %12s %14s %14s %9s\n", "", "pos [m]", "ang [rad]", "N: pos [m]", "N: ang [rad]",
              "radius");
  for (Discretization d : {Discretization::Euler, Discretization::ZeroOrderHold}) {
    const DiscreteModel dm = discretize(lin, o.dt, d);
    const PredictionComparison c = comparePrediction(model, dm, x0, u, o.steps);
    const double rho = Eigen::EigenSolver<Eigen::Matrix<double, ix::N, ix::N>>(dm.A, false)
                           .eigenvalues().cwiseAbs().maxCoeff();
    std::printf("  %-6s %12.3e %12.3e %14.3e %14.3e %9.5f%s\n", std::string(toString(d)).c_str(),
                c.one_step.position, c.one_step.angles, c.n_steps.position, c.n_steps.angles, rho,
                d == kDefaultDiscretization ? "  (default)" : "");
    if (c.status != ModelStatus::Ok) std::printf("  nonlinear reference status: %s\n", std::string(toString(c.status)).c_str());
  }
}

int runInfo(const InfoOptions& o) {
  std::string path = o.vehicle;
  if (path.empty()) {
    path = slung::io::findDefaultVehicleFile(SLUNG_SOURCE_DIR, slung::app::executablePath());
    if (path.empty()) throw std::runtime_error("no vehicle file given and config/f450.yaml not found");
  }
  const VehicleParams p = slung::io::loadVehicleParams(path);
  const Dynamics model(p);
  std::printf("vehicle file: %s\n", path.c_str());
  std::printf("  uav_mass      m_uav = %.4g kg\n", p.uav_mass);
  std::printf("  payload_mass  m_l   = %.4g kg\n", p.payload_mass);
  std::printf("  cable_length  l     = %.4g m\n", p.cable_length);
  std::printf("  payload_drag  d     = %.4g N·s/m\n", p.payload_drag);
  std::printf("  gravity       g     = %.4g m/s²\n", p.gravity);
  std::printf("  rotors        %d × %.4g N\n", p.rotor_count, p.rotor_max_thrust);
  std::printf("  inner loop    pitch K = %.4g, T = %.4g s; roll K = %.4g, T = %.4g s; yaw K = %.4g, T = %.4g s\n",
              p.pitch.gain, p.pitch.time_constant, p.roll.gain, p.roll.time_constant, p.yaw.gain,
              p.yaw.time_constant);
  std::printf("\nderived:\n");
  std::printf("  total mass M_t = %.4g kg, hover thrust M_t·g = %.4f N\n", p.totalMass(), p.hoverThrust());
  std::printf("  thrust capacity = %.4g N (hover at %.0f %% of it)\n", p.maxThrust(),
              100.0 * p.hoverThrust() / p.maxThrust());
  std::printf("  pendulum period T_l = 2π·sqrt(l/g) = %.4f s\n", pendulumPeriod(p));
  std::printf("  swing frequency ω = sqrt(M_t·g/(m_uav·l)) = %.4f rad/s (period %.4f s)\n",
              swingFrequency(p), 2 * 3.14159265358979323846 / swingFrequency(p));
  std::printf("  MPC step T_d = clamp(2.5·T_l/N, 20 ms, 150 ms) = %.1f ms for N = %d\n",
              1e3 * mpcStep(p, o.horizon), o.horizon);

  const LinearModel lin = hoverLinearization(p);
  Eigen::EigenSolver<Eigen::Matrix<double, ix::N, ix::N>> es(lin.A, false);
  std::vector<std::complex<double>> ev(es.eigenvalues().data(), es.eigenvalues().data() + ix::N);
  std::sort(ev.begin(), ev.end(), [](auto a, auto b) {
    return a.real() != b.real() ? a.real() < b.real() : a.imag() < b.imag();
  });
  std::printf("\nhover linear model ẋ = A·x + B·u + c (c[ż] = −g carries the hover thrust), eigenvalues of A:\n ");
  for (const auto& e : ev) std::printf(" %.4f%+.4fi", e.real(), e.imag());
  std::printf("\n");
  printComparison(model, lin, o);
  std::printf("\nreproduce with: slung info --vehicle %s --dt %g --steps %d --swing %g\n", path.c_str(), o.dt,
              o.steps, o.swing);
  return 0;
}

const bool registered = slung::app::registerCommand(
    {"info", "Print the vehicle model: parameters, T_l, T_d, hover eigenvalues, Euler vs ZOH",
     [](CLI::App& sub) -> slung::app::RunFn {
       auto o = std::make_shared<InfoOptions>();
       sub.add_option("--vehicle", o->vehicle, "vehicle file (default: config/f450.yaml)");
       sub.add_option("--horizon", o->horizon, "MPC horizon N for the step rule")->check(CLI::PositiveNumber);
       sub.add_option("--dt", o->dt, "step of the Euler-vs-ZOH comparison [s]")->check(CLI::PositiveNumber);
       sub.add_option("--steps", o->steps, "steps of the comparison")->check(CLI::PositiveNumber);
       sub.add_option("--swing", o->swing, "initial θ_l of the comparison [rad] (φ_l = −swing/2)")
           ->check(CLI::Range(0.0, 1.2));
       return [o] { return runInfo(*o); };
     },
     0});

}  // namespace
