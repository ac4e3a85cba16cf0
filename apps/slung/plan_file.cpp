#include "plan_file.hpp"

#include "slung/io/file_kind.hpp"
#include "slung/io/mpc_yaml.hpp"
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
    // The vehicle file's generator: keys, read by the same reader. A plan is made once, so the
    // planner's thread and re-plan period have nothing to act on here.
    if (s->has("planner")) s->fail("planner", "a plan file plans once; the planner belongs to a vehicle file's generator: section");
    in.settings = io::readGeneratorSettings(*s, in.settings);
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
