#include "slung/sim/runner.hpp"

#include "slung/control/mpc_ground_truth.hpp"
#include "slung/model/attitude.hpp"

#include "slung/sim/disturbances.hpp"
#include "slung/sim/inner_loop.hpp"
#include "slung/sim/sensors.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <ostream>

namespace slung::sim {
namespace {

/// The truth's columns of a log row: UAV and payload in W [m, m/s], UAV attitude [rad] and body
/// rates [rad/s], cable angles [rad] and rates, tension [N], rotor thrusts [N].
void fillTruth(LogRow& row, const TruthState& s) {
  row.x = s.uav_position.x(); row.y = s.uav_position.y(); row.z = s.uav_position.z();
  row.vx = s.uav_velocity.x(); row.vy = s.uav_velocity.y(); row.vz = s.uav_velocity.z();
  row.roll = s.uav_attitude.x(); row.pitch = s.uav_attitude.y(); row.yaw = s.uav_attitude.z();
  row.p = s.uav_body_rates.x(); row.q = s.uav_body_rates.y(); row.r = s.uav_body_rates.z();
  row.payload_x = s.payload_position.x(); row.payload_y = s.payload_position.y();
  row.payload_z = s.payload_position.z();
  row.payload_vx = s.payload_velocity.x(); row.payload_vy = s.payload_velocity.y();
  row.payload_vz = s.payload_velocity.z();
  row.phi_l = s.payload_angles.x(); row.theta_l = s.payload_angles.y();
  row.dphi_l = s.payload_angle_rates.x(); row.dtheta_l = s.payload_angle_rates.y();
  row.cable_tension = s.cable_tension; row.cable_taut = s.cable_taut ? 1.0 : 0.0;
  row.rotor0 = s.rotor_thrust[0]; row.rotor1 = s.rotor_thrust[1];
  row.rotor2 = s.rotor_thrust[2]; row.rotor3 = s.rotor_thrust[3];
}

/// The log row of one controller tick at t [s]: the truth, what the controller measured and
/// answered, the requested target [m, W] and the wind [m/s, W] blowing at t.
LogRow logRow(double t, const TruthState& truth, const control::Measurement& m,
              const control::Output& out, const Eigen::Vector3d& target, const Eigen::Vector3d& wind) {
  LogRow row;
  row.t = t;
  fillTruth(row, truth);
  row.meas_x = m.position.x(); row.meas_y = m.position.y(); row.meas_z = m.position.z();
  row.meas_roll = m.attitude.x(); row.meas_pitch = m.attitude.y(); row.meas_yaw = m.attitude.z();
  row.meas_position_valid = m.position_valid; row.meas_attitude_valid = m.attitude_valid;
  row.est_phi_l = out.payload_angles_estimate.x(); row.est_theta_l = out.payload_angles_estimate.y();
  row.target_x = target.x(); row.target_y = target.y(); row.target_z = target.z();
  row.ref_x = out.reference_position.x(); row.ref_y = out.reference_position.y();
  row.ref_z = out.reference_position.z();
  row.cmd_roll = out.command.roll; row.cmd_pitch = out.command.pitch; row.cmd_yaw = out.command.yaw;
  row.cmd_thrust = out.command.thrust;
  row.status = static_cast<double>(static_cast<int>(out.status));
  row.solve_time_us = out.solve_time_us;
  row.plan_solve_time_ms = out.plan_solve_time_ms;
  row.wind_x = wind.x(); row.wind_y = wind.y(); row.wind_z = wind.z();
  return row;
}

/// The true state in the controller's 13-state layout (state.hpp + ψ, body Euler tilt).
model::StateYaw truthAsState(const TruthState& s) {
  model::StateYaw x;
  x << s.uav_position, s.payload_angles.x(), s.payload_angles.y(), s.uav_velocity,
      s.payload_angle_rates.x(), s.payload_angle_rates.y(), s.uav_attitude.y(), s.uav_attitude.x(),
      s.uav_attitude.z();
  return x;
}

/// The controller's view of the truth when it asks for it (control/mpc_ground_truth.hpp, thesis
/// 6.4 runs), else nullptr.
control::GroundTruthInput* groundTruthInput(control::Controller& controller) {
  auto* truth_input = dynamic_cast<control::GroundTruthInput*>(&controller);
  return truth_input != nullptr && truth_input->wantsGroundTruth() ? truth_input : nullptr;
}

/// The attitude the flight controller flies on: the true body → W rotation followed by the
/// sensors' attitude offset (a rotation in the body frame).
Eigen::Quaterniond flightControllerAttitude(const TruthState& truth, const Eigen::Matrix3d& offset) {
  return Eigen::Quaterniond(truth.uav_orientation.toRotationMatrix() * offset);
}

/// One physics step of dt [s] from t [s]: the wind and the scripted forces applied, then the
/// plant advanced (the rotor commands stay as last set).
void stepPhysics(Plant& plant, Wind& wind, const std::vector<ScriptedForce>& forces, double t, double dt) {
  const Eigen::Vector3d& w = wind.step(dt);
  plant.setWind(w, w);
  Eigen::Vector3d f_uav, f_payload;
  scriptedForces(forces, t, dt, f_uav, f_payload);
  plant.setExternalForces(f_uav, f_payload);
  plant.step();
}

/// Prints "  NN %  t = T / D s" each time step k of `steps` completes another tenth of the run.
void reportProgress(std::ostream& os, long k, long steps, double t_done, double duration, int& decile_shown) {
  if (steps < 10) return;
  const int decile = static_cast<int>(10 * (k + 1) / steps);
  if (decile <= decile_shown) return;
  decile_shown = decile;
  char buf[96];
  std::snprintf(buf, sizeof buf, "  %3d %%  t = %6.1f / %.1f s\n", 10 * decile, t_done, duration);
  os << buf << std::flush;
}

}  // namespace

MetricsContext metricsContext(const Scenario& scenario, const Eigen::Vector3d& start) {
  MetricsContext context;
  context.start = start;
  context.cable_length = scenario.plant.cable_length;
  context.gravity = scenario.plant.gravity;
  context.rest_payload_angles =
      restingState(scenario.plant, scenario.wind.mean, scenario.reference.yaw(scenario.reference.lastChangeTime()))
          .payload_angles;
  for (const auto& f : scenario.forces) {
    if (f.kind == ScriptedForce::Kind::Impulse && f.target == ScriptedForce::Target::Payload &&
        (!context.payload_impulse_time || f.start < *context.payload_impulse_time)) {
      context.payload_impulse_time = f.start;
    }
  }
  return context;
}

Result runScenario(const Scenario& scenario, control::Controller& controller,
                   const RunOptions& options) {
  requireValid(scenario);
  const auto wall_start = std::chrono::steady_clock::now();
  Result result;
  result.controller = std::string(controller.name());

  Plant plant(scenario.plant);
  const Eigen::Vector3d start = scenario.initial_position.value_or(scenario.reference.initialPosition());
  plant.reset(start, scenario.reference.yaw(0.0), scenario.initial_payload_angles, scenario.initial_tilt);
  InnerLoop inner(scenario.inner_loop, scenario.plant);
  Sensors sensors(scenario.sensors, scenario.seed);
  Wind wind(scenario.wind, scenario.seed * 0x9E3779B97F4A7C15ULL + 3);
  control::GroundTruthInput* truth_input = groundTruthInput(controller);
  result.waypoints_accepted = controller.setWaypoints(scenario.reference.waypoints());

  const double dt = scenario.plant.timestep;
  const int inner_every = scenario.physicsStepsPerInnerTick();
  const int ctrl_every = scenario.physicsStepsPerControllerTick();
  const auto steps = static_cast<long>(std::llround(scenario.duration / dt));
  const auto frame_every = static_cast<long>(std::max(1.0, std::round(options.frame_interval / dt)));
  result.log.reserve(static_cast<std::size_t>(steps / ctrl_every + 2));

  const Eigen::Matrix3d offset = model::rotationFromEuler(scenario.sensors.attitude_offset);
  // Hover set-point until the controller's first tick (which comes at t = 0).
  control::Command command{0.0, 0.0, scenario.reference.yaw(0.0), scenario.plant.hoverThrust()};
  int progress_decile = 0;

  for (long k = 0; k <= steps; ++k) {
    const double t = static_cast<double>(k) * dt;  // exact tick times, no drift
    const TruthState truth = plant.truth();
    const Eigen::Quaterniond fc_attitude = flightControllerAttitude(truth, offset);
    const Eigen::Matrix3d fc_rotation = fc_attitude.toRotationMatrix();
    sensors.sample(t, truth.uav_position, truth.uav_velocity, model::eulerFromRotation(fc_rotation),
                   fc_rotation, scenario.plant.gravity);

    if (k % ctrl_every == 0) {
      const control::Measurement m = sensors.measure(t);
      if (truth_input != nullptr) truth_input->setGroundTruth(t, truthAsState(truth));
      const control::Output out = controller.update(m);
      command = out.command;
      result.log.push_back(logRow(t, truth, m, out, scenario.reference.target(t), wind.velocity()));
    }
    if (options.on_frame && k % frame_every == 0) options.on_frame(plant);
    if (k == steps) break;

    if (k % inner_every == 0) {
      plant.setRotorCommands(inner.update(command, fc_attitude, truth.uav_body_rates));
    }
    stepPhysics(plant, wind, scenario.forces, t, dt);
    if (options.progress) reportProgress(*options.progress, k, steps, t + dt, scenario.duration, progress_decile);
  }
  result.physics_warnings = plant.warningCount();
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  result.metrics = computeMetrics(result.log, scenario.reference, metricsContext(scenario, start), wall);
  return result;
}

}  // namespace slung::sim
