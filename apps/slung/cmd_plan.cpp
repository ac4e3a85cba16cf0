// `slung plan`: runs the sway-free trajectory generator alone (thesis 6.3) on waypoints from a
// plan file (plans/*.yaml) or the command line, writes the plan to CSV + PNG
// (scripts/plot_plan.py) and prints a table (peak swing, tilt, speed, arrival errors).
// --bench N times it.
#include "command.hpp"
#include "plan_file.hpp"
#include "scripts.hpp"

#include "slung/control/trajectory_generator.hpp"
#include "slung/model/state.hpp"

#include <algorithm>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

namespace ix = slung::model::ix;
using slung::app::PlanInput;
using slung::control::TrajectoryGenerator;

// The plot: scripts/plot_plan.py (position vs target, speed, cable and UAV angles, thrust).
bool writePlot(const std::string& csv, const std::string& png, const std::string& title) {
  return slung::app::runScript("plot_plan.py", {csv, png, title}, false).empty();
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
  if (!o.input.empty()) in = slung::app::loadPlanInput(o.input);
  for (const auto& w : o.waypoints) in.waypoints.push_back(slung::app::parseWaypoint(w));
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

  const slung::app::PlanSummary s = slung::app::summarise(tg);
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
  slung::app::writePlanCsv(tg, csv);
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
