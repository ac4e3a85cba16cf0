#include "plan_file.hpp"

#include "slung/io/file_kind.hpp"
#include "slung/io/yaml_reader.hpp"
#include "slung/model/helpers.hpp"
#include "slung/model/state.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <stdexcept>

namespace slung::app {
namespace {

namespace ix = model::ix;
namespace iu = model::iu;
using control::TrajectoryGenerator;
using control::Waypoint;

Eigen::Vector3d vec3(const slung::io::YamlMap& m, std::string_view key) {
  const auto v = m.get<std::vector<double>>(key);
  if (v.size() != 3) m.fail(key, "expected [x, y, z] (3 numbers), got " + std::to_string(v.size()));
  return {v[0], v[1], v[2]};
}

}  // namespace

PlanInput loadPlanInput(const std::string& path) {
  const auto file = slung::io::YamlFile::load(path);
  const auto root = file.root();
  io::requireFileKind(root, io::FileKind::Plan);
  root.allowOnly({"plan"});
  const auto p = root.map("plan");
  p.allowOnly({"name", "start", "start_time", "waypoints", "vehicle", "settings"});
  PlanInput in;
  in.name = p.get<std::string>("name", std::filesystem::path(path).stem().string());
  if (p.has("start")) in.start = vec3(p, "start");
  in.start_time = p.get<double>("start_time", 0.0);
  for (const auto& w : p.maps("waypoints")) {
    w.allowOnly({"t", "position", "yaw"});
    in.waypoints.push_back({w.get<double>("t"), vec3(w, "position"), w.get<double>("yaw", 0.0)});
  }
  if (auto v = p.optionalMap("vehicle")) {
    v->allowOnly({"uav_mass", "payload_mass", "cable_length", "payload_drag", "rotor_count",
                  "rotor_max_thrust"});
    in.vehicle.uav_mass = v->get<double>("uav_mass", in.vehicle.uav_mass);
    in.vehicle.payload_mass = v->get<double>("payload_mass", in.vehicle.payload_mass);
    in.vehicle.cable_length = v->get<double>("cable_length", in.vehicle.cable_length);
    in.vehicle.payload_drag = v->get<double>("payload_drag", in.vehicle.payload_drag);
    in.vehicle.rotor_count = v->get<int>("rotor_count", in.vehicle.rotor_count);
    in.vehicle.rotor_max_thrust = v->get<double>("rotor_max_thrust", in.vehicle.rotor_max_thrust);
  }
  if (auto s = p.optionalMap("settings")) {
    s->allowOnly({"swing_weight", "tilt_max", "speed_max", "step", "horizon", "arrival_weight",
                  "arrival_ramp", "tilt_rate_weight", "hold_weight", "soft_linear", "soft_quadratic", "terminal_scale", "solver_mu0",
                  "solver_max_iterations", "solver_tol"});
    auto& st = in.settings;
    if (s->has("swing_weight"))
      st.q(ix::PHI_L) = st.q(ix::THETA_L) = s->get<double>("swing_weight");
    st.tilt_max = s->get<double>("tilt_max", st.tilt_max);
    st.speed_max = s->get<double>("speed_max", st.speed_max);
    st.step = s->get<double>("step", st.step);
    st.horizon = s->get<int>("horizon", st.horizon);
    st.arrival_weight = s->get<double>("arrival_weight", st.arrival_weight);
    st.arrival_ramp = s->get<double>("arrival_ramp", st.arrival_ramp);
    st.tilt_rate_weight = s->get<double>("tilt_rate_weight", st.tilt_rate_weight);
    st.hold_weight = s->get<double>("hold_weight", st.hold_weight);
    st.soft_linear = s->get<double>("soft_linear", st.soft_linear);
    st.soft_quadratic = s->get<double>("soft_quadratic", st.soft_quadratic);
    st.terminal_scale = s->get<double>("terminal_scale", st.terminal_scale);
    st.solver.mu0 = s->get<double>("solver_mu0", st.solver.mu0);
    st.solver.max_iterations = s->get<int>("solver_max_iterations", st.solver.max_iterations);
    if (s->has("solver_tol")) {
      const double tol = s->get<double>("solver_tol");
      st.solver.tol_stat = st.solver.tol_eq = st.solver.tol_ineq = st.solver.tol_comp = tol;
    }
  }
  return in;
}

// "t,x,y,z[,yaw]" → waypoint.
Waypoint parseWaypoint(const std::string& text) {
  std::vector<double> v;
  std::stringstream ss(text);
  for (std::string item; std::getline(ss, item, ',');) {
    char* end = nullptr;
    const double d = std::strtod(item.c_str(), &end);
    if (end == item.c_str() || *end != '\0')
      throw std::invalid_argument("--waypoint '" + text + "': '" + item + "' is not a number");
    v.push_back(d);
  }
  if (v.size() != 4 && v.size() != 5)
    throw std::invalid_argument("--waypoint '" + text + "': expected t,x,y,z[,yaw]");
  return {v[0], {v[1], v[2], v[3]}, v.size() == 5 ? v[4] : 0.0};
}


PlanSummary summarise(const TrajectoryGenerator& tg) {
  const auto& tr = tg.trajectory();
  PlanSummary s;
  for (int k = 0; k < tr.count; ++k) {
    const auto& x = tr.x[static_cast<std::size_t>(k)];
    const auto& u = tr.u[static_cast<std::size_t>(k)];
    s.max_swing = std::max(s.max_swing, slung::model::swing(x));
    s.max_tilt = std::max({s.max_tilt, std::abs(x(ix::THETA)), std::abs(x(ix::PHI))});
    s.max_tilt_cmd = std::max({s.max_tilt_cmd, std::abs(u(iu::THETA_D)), std::abs(u(iu::PHI_D))});
    s.max_speed_axis = std::max({s.max_speed_axis, std::abs(x(ix::VX)), std::abs(x(ix::VY))});
    s.max_speed = std::max(s.max_speed, x.segment<2>(ix::VX).norm());
  }
  const auto& xe = tr.x[static_cast<std::size_t>(tr.count - 1)];
  s.final_swing = slung::model::swing(xe);
  s.final_speed = xe.segment<3>(ix::VX).norm();
  s.final_error = (xe.head<3>() - tg.waypoints().back().position).norm();
  slung::model::State x;
  slung::model::Input u;
  double yaw = 0.0;
  for (std::size_t i = 0; i < tg.waypoints().size(); ++i) {
    const auto& w = tg.waypoints()[i];
    tr.sample(w.t, x, u, yaw);
    s.arrival_error.push_back((x.head<3>() - w.position).norm());
    tr.sample(tg.arrivalTimes()[i], x, u, yaw);
    s.arrival_error_retimed.push_back((x.head<3>() - w.position).norm());
  }
  return s;
}

void writePlanCsv(const TrajectoryGenerator& tg, const std::string& path) {
  std::ofstream f(path);
  if (!f) throw std::runtime_error("cannot write " + path);
  f << "t,x,y,z,phi_l,theta_l,vx,vy,vz,dphi_l,dtheta_l,theta,phi,theta_d,phi_d,F,yaw,"
       "target_x,target_y,target_z,swing\n";
  f << std::setprecision(9);
  const auto& tr = tg.trajectory();
  for (int k = 0; k < tr.count; ++k) {
    const double t = tr.t0 + k * tr.dt;
    const auto& x = tr.x[static_cast<std::size_t>(k)];
    const auto& u = tr.u[static_cast<std::size_t>(k)];
    f << t;
    for (int i = 0; i < ix::N; ++i) f << ',' << x(i);
    for (int i = 0; i < iu::N; ++i) f << ',' << u(i);
    const Eigen::Vector3d p = tg.target(t);
    f << ',' << tr.yaw[static_cast<std::size_t>(k)] << ',' << p.x() << ',' << p.y() << ',' << p.z()
      << ',' << slung::model::swing(x) << '\n';
  }
}

}  // namespace slung::app
