// `slung plan`: runs the sway-free trajectory generator alone (thesis 6.3) on waypoints from a
// plan file (plans/*.yaml) or the command line, writes the plan to
// CSV + PNG and prints a table (peak swing, tilt, speed, arrival errors). --bench N times it.
#include "command.hpp"

#include "slung/control/trajectory_generator.hpp"
#include "slung/io/yaml_reader.hpp"
#include "slung/model/helpers.hpp"
#include "slung/model/validation.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

namespace ix = slung::model::ix;
namespace iu = slung::model::iu;
using slung::control::TrajectoryGenerator;
using slung::control::TrajectoryGeneratorSettings;
using slung::control::Waypoint;

struct PlanInput {
  std::string name = "plan";
  slung::model::VehicleParams vehicle;
  TrajectoryGeneratorSettings settings;
  Eigen::Vector3d start{0.0, 0.0, 2.0};
  double start_time = 0.0;
  std::vector<Waypoint> waypoints;
};

Eigen::Vector3d vec3(const slung::io::YamlMap& m, std::string_view key) {
  const auto v = m.get<std::vector<double>>(key);
  if (v.size() != 3) m.fail(key, "expected [x, y, z] (3 numbers), got " + std::to_string(v.size()));
  return {v[0], v[1], v[2]};
}

// Planner-input file:
//   plan:
//     name: step_2m_preview
//     start: [0, 0, 2]          # UAV position at start_time, at rest [m]
//     start_time: 0.0           # [s]
//     waypoints:                # t [s], position [m], yaw [rad] (optional)
//       - {t: 0.0, position: [0, 0, 2]}
//       - {t: 7.5, position: [2, 0, 2]}
//     vehicle: {uav_mass: 2.0, payload_mass: 0.5, cable_length: 1.0}   # optional
//     settings: {swing_weight: 100, tilt_max: 0.3, speed_max: 4, step: 0.1, horizon: 250,
//                arrival_weight: 100}                                   # optional
PlanInput loadPlanInput(const std::string& path) {
  const auto file = slung::io::YamlFile::load(path);
  const auto root = file.root();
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
    v->allowOnly({"uav_mass", "payload_mass", "cable_length", "payload_drag"});
    in.vehicle.uav_mass = v->get<double>("uav_mass", in.vehicle.uav_mass);
    in.vehicle.payload_mass = v->get<double>("payload_mass", in.vehicle.payload_mass);
    in.vehicle.cable_length = v->get<double>("cable_length", in.vehicle.cable_length);
    in.vehicle.payload_drag = v->get<double>("payload_drag", in.vehicle.payload_drag);
  }
  if (auto s = p.optionalMap("settings")) {
    s->allowOnly({"swing_weight", "tilt_max", "speed_max", "step", "horizon", "arrival_weight",
                  "soft_linear", "soft_quadratic", "terminal_scale", "solver_mu0",
                  "solver_max_iterations", "solver_tol"});
    auto& st = in.settings;
    if (s->has("swing_weight"))
      st.q(ix::PHI_L) = st.q(ix::THETA_L) = s->get<double>("swing_weight");
    st.tilt_max = s->get<double>("tilt_max", st.tilt_max);
    st.speed_max = s->get<double>("speed_max", st.speed_max);
    st.step = s->get<double>("step", st.step);
    st.horizon = s->get<int>("horizon", st.horizon);
    st.arrival_weight = s->get<double>("arrival_weight", st.arrival_weight);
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

struct Summary {
  double max_swing = 0.0, max_tilt = 0.0, max_tilt_cmd = 0.0, max_speed_axis = 0.0,
         max_speed = 0.0, final_swing = 0.0, final_speed = 0.0, final_error = 0.0;
  std::vector<double> arrival_error;          // at the requested time [m]
  std::vector<double> arrival_error_retimed;  // at the re-timed arrival [m]
};

Summary summarise(const TrajectoryGenerator& tg) {
  const auto& tr = tg.trajectory();
  Summary s;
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

void writeCsv(const TrajectoryGenerator& tg, const std::string& path) {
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

// matplotlib via /usr/bin/python3: position vs target, speed, cable and UAV angles, thrust.
bool writePlot(const std::string& csv, const std::string& png, const std::string& title) {
  const std::string script = png + ".py";
  std::ofstream py(script);
  py << R"PY(import sys, numpy as np
import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
d = np.genfromtxt(sys.argv[1], delimiter=",", names=True)
fig, ax = plt.subplots(4, 1, figsize=(8, 10), sharex=True)
for c, lab in (("x", "x"), ("y", "y"), ("z", "z")):
    l, = ax[0].plot(d["t"], d[c], label=lab)
    ax[0].plot(d["t"], d["target_" + c], "--", color=l.get_color(), lw=0.8)
ax[0].set_ylabel("position [m]\n(dashed: target)"); ax[0].legend(loc="best")
ax[1].plot(d["t"], d["vx"], label="vx"); ax[1].plot(d["t"], d["vy"], label="vy")
ax[1].plot(d["t"], d["vz"], label="vz"); ax[1].set_ylabel("velocity [m/s]"); ax[1].legend(loc="best")
ax[2].plot(d["t"], d["theta_l"], label="theta_l (load)"); ax[2].plot(d["t"], d["phi_l"], label="phi_l (load)")
ax[2].plot(d["t"], d["theta"], "--", label="theta (UAV)"); ax[2].plot(d["t"], d["phi"], "--", label="phi (UAV)")
ax[2].plot(d["t"], d["theta_d"], ":", label="theta_d"); ax[2].set_ylabel("angle [rad]"); ax[2].legend(loc="best", fontsize=8)
ax[3].plot(d["t"], d["F"]); ax[3].set_ylabel("thrust F [N]"); ax[3].set_xlabel("t [s]")
for a in ax: a.grid(True, alpha=0.3)
fig.suptitle(sys.argv[3]); fig.tight_layout(); fig.savefig(sys.argv[2], dpi=100)
)PY";
  py.close();
  const std::string cmd =
      "/usr/bin/python3 '" + script + "' '" + csv + "' '" + png + "' '" + title + "' 2>&1";
  const int rc = std::system(cmd.c_str());
  std::filesystem::remove(script);
  return rc == 0;
}

struct Options {
  std::string input;
  std::vector<std::string> waypoints;
  std::vector<double> start;
  std::string out_dir = "plan_out";
  int bench = 0;
  double swing_weight = -1.0;
  bool no_plot = false;
};

int run(const Options& o) {
  PlanInput in;
  if (!o.input.empty()) in = loadPlanInput(o.input);
  for (const auto& w : o.waypoints) in.waypoints.push_back(parseWaypoint(w));
  if (!o.start.empty()) {
    if (o.start.size() != 3) throw std::invalid_argument("--start: expected x y z");
    in.start = {o.start[0], o.start[1], o.start[2]};
  }
  if (o.swing_weight >= 0.0)
    in.settings.q(ix::PHI_L) = in.settings.q(ix::THETA_L) = o.swing_weight;
  if (in.waypoints.empty())
    throw std::invalid_argument("no waypoints: give a plan file (plans/*.yaml) or --waypoint t,x,y,z");

  TrajectoryGenerator tg(in.vehicle, in.settings);
  if (!tg.setWaypoints(in.waypoints, in.start_time)) {
    std::cerr << "slung plan: rejected waypoints: " << tg.lastError() << '\n';
    return 2;
  }
  slung::model::State x0 = slung::model::State::Zero();
  x0.head<3>() = in.start;
  const auto info = tg.plan(in.start_time, x0);
  if (!info.ok()) {
    std::cerr << "slung plan: planning failed: " << slung::control::toString(info.status)
              << " (solver: " << slung::qp::toString(info.solver_status) << ", "
              << info.iterations << " iterations)\n";
    return 3;
  }

  const Summary s = summarise(tg);
  std::cout << "plan '" << in.name << "': N = " << tg.settings().horizon << ", T = " << info.step
            << " s (horizon " << tg.settings().horizon * info.step << " s), "
            << info.iterations << " IPM iterations, solve " << std::fixed << std::setprecision(1)
            << info.solve_time * 1e3 << " ms, plan " << info.plan_time * 1e3 << " ms\n";
  std::cout << std::setprecision(3);
  std::cout << "  max swing        " << s.max_swing << " rad\n"
            << "  max tilt θ,φ     " << s.max_tilt << " rad   (limit " << tg.settings().tilt_max << ")\n"
            << "  max tilt θd,φd   " << s.max_tilt_cmd << " rad\n"
            << "  max speed |vx|,|vy| " << s.max_speed_axis << " m/s (limit " << tg.settings().speed_max
            << "), horizontal norm " << s.max_speed << " m/s\n"
            << "  end: swing " << s.final_swing << " rad, speed " << s.final_speed
            << " m/s, error to last waypoint " << s.final_error << " m\n";
  std::cout << "  waypoint      t [s]   arrival [s]   error at t [m]   error at arrival [m]\n";
  for (std::size_t i = 0; i < tg.waypoints().size(); ++i) {
    std::cout << "  " << std::setw(8) << i << std::setw(11) << tg.waypoints()[i].t << std::setw(14)
              << tg.arrivalTimes()[i] << std::setw(17) << s.arrival_error[i] << std::setw(23)
              << s.arrival_error_retimed[i] << (tg.arrivalTimes()[i] > tg.waypoints()[i].t + 1e-9 ? "  (re-timed)" : "")
              << '\n';
  }

  std::filesystem::create_directories(o.out_dir);
  const std::string csv = (std::filesystem::path(o.out_dir) / (in.name + ".csv")).string();
  writeCsv(tg, csv);
  std::cout << "  wrote " << csv << '\n';
  if (!o.no_plot) {
    const std::string png = (std::filesystem::path(o.out_dir) / (in.name + ".png")).string();
    if (writePlot(csv, png, "slung plan: " + in.name))
      std::cout << "  wrote " << png << '\n';
    else
      std::cerr << "  plot failed (needs /usr/bin/python3 with matplotlib)\n";
  }

  if (o.bench > 0) {
    // Cold solves (waypoints re-set each time) and warm re-plans 0.1 s later on the same plan.
    std::vector<double> cold, warm;
    for (int r = 0; r < o.bench; ++r) {
      tg.setWaypoints(in.waypoints, in.start_time);
      cold.push_back(tg.plan(in.start_time, x0).plan_time);
      slung::model::State x1;
      slung::model::Input u1;
      double y1 = 0.0;
      const double t1 = in.start_time + tg.trajectory().dt;
      tg.trajectory().sample(t1, x1, u1, y1);
      warm.push_back(tg.plan(t1, x1).plan_time);
    }
    auto report = [](const char* what, std::vector<double> v) {
      std::sort(v.begin(), v.end());
      std::cout << "  " << what << ": median " << v[v.size() / 2] * 1e3 << " ms, min "
                << v.front() * 1e3 << " ms, max " << v.back() * 1e3 << " ms (" << v.size()
                << " runs)\n";
    };
    std::cout << "bench (N = " << tg.settings().horizon << ", whole plan() incl. set-up):\n";
    report("cold plan", cold);
    report("warm re-plan", warm);
  }
  return 0;
}

const bool registered = slung::app::registerCommand(
    {"plan", "Run the sway-free trajectory generator on waypoints; CSV + PNG + table",
     [](CLI::App& sub) -> slung::app::RunFn {
       auto o = std::make_shared<Options>();
       sub.add_option("input", o->input, "plan file (plans/*.yaml)");
       sub.add_option("--waypoint,-w", o->waypoints, "waypoint t,x,y,z[,yaw] (repeatable)");
       sub.add_option("--start", o->start, "start position x y z [m] (default 0 0 2)")->expected(3);
       sub.add_option("--out,-o", o->out_dir, "output directory for <name>.csv/.png")
           ->capture_default_str();
       sub.add_option("--bench", o->bench, "also time N cold plans and N warm re-plans");
       sub.add_option("--swing-weight", o->swing_weight, "weight on φ_l, θ_l (Table 5.3: 100)");
       sub.add_flag("--no-plot", o->no_plot, "skip the PNG");
       return [o] {
         try {
           return run(*o);
         } catch (const std::exception& e) {
           std::cerr << "slung plan: " << e.what() << '\n';
           return 2;
         }
       };
     }});

}  // namespace
