#pragma once
// Helpers of the sweep tests: scenarios from text, runs built by hand, unique temp folders.
#include "slung/sim/metrics.hpp"
#include "slung/sim/runner.hpp"
#include "slung/sim/scenario_yaml.hpp"

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <functional>
#include <string>

namespace slung::sweep::testing {

inline const std::string kSweeps = std::string(SLUNG_SOURCE_DIR) + "/sweeps";

/// A scenario from YAML text (vehicle: the shipped f450), e.g. "reference: {type: figure8}".
inline sim::Scenario scenarioFrom(const std::string& body) {
  return sim::parseScenario("vehicle: ../config/f450.yaml\n" + body, "test.yaml", kSweeps).scenario;
}

/// What a constructed run does at time t.
struct Trace {
  std::function<Eigen::Vector3d(double)> position;                     ///< UAV [m]
  std::function<Eigen::Vector2d(double)> angles = [](double) { return Eigen::Vector2d::Zero(); };  ///< (φ_l, θ_l)
  std::function<double(double)> thrust = [](double) { return 24.5; };  ///< commanded [N]
};

/// A run of `s` that follows `trace` exactly, logged at 100 Hz, with the simulator's metrics.
inline sim::Result constructedRun(const sim::Scenario& s, const Trace& trace) {
  sim::Result r;
  const double l = s.plant.cable_length;
  for (int k = 0; k <= static_cast<int>(std::lround(s.duration * 100.0)); ++k) {
    const double t = k * 0.01;
    sim::LogRow row;
    row.t = t;
    const Eigen::Vector3d p = trace.position(t);
    const Eigen::Vector2d a = trace.angles(t);
    row.x = p.x(); row.y = p.y(); row.z = p.z();
    row.phi_l = a.x(); row.theta_l = a.y();
    const Eigen::Vector3d payload =
        p + l * Eigen::Vector3d(-std::sin(a.y()), std::sin(a.x()) * std::cos(a.y()), -std::cos(a.x()) * std::cos(a.y()));
    row.payload_x = payload.x(); row.payload_y = payload.y(); row.payload_z = payload.z();
    const Eigen::Vector3d target = s.reference.target(t);
    row.target_x = target.x(); row.target_y = target.y(); row.target_z = target.z();
    row.cmd_thrust = trace.thrust(t);
    r.log.push_back(row);
  }
  sim::MetricsContext ctx;
  ctx.start = s.initial_position.value_or(s.reference.initialPosition());
  ctx.cable_length = l;
  ctx.gravity = s.plant.gravity;
  r.metrics = sim::computeMetrics(r.log, s.reference, ctx, 1.0);
  return r;
}

/// A fresh folder under the system's temp dir, named for this test and process.
inline std::string tempDir(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("slung_sweep_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir.string();
}

}  // namespace slung::sweep::testing
