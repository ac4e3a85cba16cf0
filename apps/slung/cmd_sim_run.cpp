// `slung sim [SCENARIO] [--out DIR] [--render]`: runs a scenario on the MuJoCo plant and writes
// DIR/log.csv, DIR/metrics.json and PNG plots; prints the metrics table. With no arguments at
// all, `slung` runs this on the default scenario (the figure-8 flown by slung's MPC).
// With --serve-mavlink URL the plant runs in real time behind a MAVLink endpoint that behaves
// like a PX4 vehicle (bridge/include/slung/bridge/sim_vehicle.hpp), flown by `slung fly`.
#include "command.hpp"

#include "slung/bridge/sim_vehicle.hpp"

#include "slung/sim/outputs.hpp"
#include "slung/sim/render.hpp"
#include "slung/sim/scenario_run.hpp"
#include "slung/sim/scenario_yaml.hpp"

#include <atomic>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <fstream>
#include <filesystem>
#include <iostream>
#include <memory>
#include <stdexcept>
#include <string>

namespace {

struct SimOptions {
  std::string scenario;
  std::string out;
  bool render = false;
  double render_every = 1.0;
  bool plots = true;
  std::string serve_mavlink;
  std::string autopilot = "px4";
  int guid_options = 8;
  bool disarmed = false;
  double pilot_mode_at = -1.0;
  std::vector<double> gcs_target;
  double duration = 0.0;  ///< [s] > 0: instead of the scenario's
};

std::atomic<bool> g_stop{false};
void onSignal(int) { g_stop.store(true); }

/// The scenario's plant as a PX4 vehicle over MAVLink, in real time, until its duration ends or
/// a signal stops it; writes DIR/log.csv (truth) and DIR/metrics.json (from the take-over on).
int serve(const slung::sim::Scenario& s, const SimOptions& opt, const std::string& out) {
  namespace fs = std::filesystem;
  struct sigaction sa {};
  sa.sa_handler = onSignal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  slung::bridge::SimVehicleOptions o;
  o.url = opt.serve_mavlink;
  o.autopilot = opt.autopilot == "ardupilot" ? slung::bridge::AutopilotType::ArduPilot : slung::bridge::AutopilotType::Px4;
  o.guid_options = opt.guid_options;
  o.armed = !opt.disarmed;
  if (opt.pilot_mode_at >= 0.0) o.pilot_mode_at = opt.pilot_mode_at;
  if (!opt.gcs_target.empty()) {
    o.gcs_target = slung::bridge::GcsTarget{opt.gcs_target[0],
                                            Eigen::Vector3d(opt.gcs_target[1], opt.gcs_target[2], opt.gcs_target[3])};
  }
  o.stop = &g_stop;
  o.out = &std::cout;
  std::cout << "slung sim: " << s.name << " served as " << (opt.autopilot == "ardupilot" ? "an ArduCopter" : "a PX4")
            << " vehicle, " << s.duration << " s in real time\n";
  const slung::bridge::SimVehicleResult r = slung::bridge::serveMavlink(s, o);
  fs::create_directories(out);
  slung::sim::writeLogCsv((fs::path(out) / "log.csv").string(), r.log);
  std::cout << "set-points: " << r.setpoints << " flown, " << r.ignored_setpoints << " ignored; " << r.mode_requests
            << " mode requests, " << r.arm_requests << " arm requests\n";
  // Stalls explain a run: slung saw the link fall silent for as long.
  char late[200];
  std::snprintf(late, sizeof late, "real time: %ld stalls of the simulator in %ld ticks (longest %.3f s, %.3f s in all), the simulated world paused for them\n",
                r.stalls, r.ticks, r.max_stall, r.stalled);
  std::cout << late;
  if (r.metrics) {
    std::ofstream((fs::path(out) / "metrics.json").string()) << slung::sim::metricsJson(*r.metrics) << "\n";
    slung::sim::printMetricsTable(std::cout, *r.metrics, "metrics from the take-over (" + s.name + ", over MAVLink):");
  } else {
    std::cout << "no take-over: no metrics\n";
  }
  std::cout << "wrote " << out << "/log.csv" << (r.metrics ? ", metrics.json" : "") << "\n";
  return r.physics_warnings > 0 ? 2 : 0;
}

int runSim(const SimOptions& opt) {
  namespace fs = std::filesystem;
  std::string path = opt.scenario;
  if (path.empty()) {
    path = slung::sim::findDefaultScenario(slung::app::executablePath());
    if (path.empty()) throw std::runtime_error("no scenario given and scenarios/mpc_figure8.yaml was not found");
  }
  slung::sim::ScenarioFile file = slung::sim::loadScenario(path);
  if (opt.duration > 0.0) file.scenario.duration = opt.duration;
  const slung::sim::Scenario& s = file.scenario;
  const std::string out = opt.out.empty() ? (fs::path("out") / s.name).string() : opt.out;
  if (!opt.serve_mavlink.empty()) return serve(s, opt, out);

  std::cout << "slung sim: " << s.name << " (" << path << "), controller " << s.controller
            << ", " << s.duration << " s simulated\n";
  slung::sim::RunOptions run;
  if (s.duration >= 20.0) run.progress = &std::cerr;  // long runs show progress
  std::unique_ptr<slung::sim::OffscreenRenderer> renderer;
  int frame = 0;
  if (opt.render) {
    fs::create_directories(fs::path(out) / "frames");
    run.frame_interval = opt.render_every;
    run.on_frame = [&](const slung::sim::Plant& plant) {
      if (!renderer) renderer = std::make_unique<slung::sim::OffscreenRenderer>(plant);
      char name[32];
      std::snprintf(name, sizeof name, "frame_%04d.png", frame++);
      renderer->renderPng(plant, (fs::path(out) / "frames" / name).string());
    };
  }
  const slung::sim::Result result = slung::sim::runScenarioFile(file, run);
  slung::sim::writeRunFiles(out, result);
  if (opt.plots) {
    const std::string why = slung::sim::makePlots(out, s.name + " (" + result.controller + ")",
                                                  slung::app::executablePath());
    if (!why.empty()) std::cerr << "slung sim: warning: no plots: " << why << "\n";
  }
  slung::sim::printMetricsTable(std::cout, result.metrics, "metrics (" + s.name + ", " + result.controller + "):");
  if (!result.waypoints_accepted) std::cerr << "slung sim: warning: the controller rejected the waypoints\n";
  if (result.physics_warnings > 0) {
    std::cerr << "slung sim: warning: MuJoCo reported " << result.physics_warnings << " warnings\n";
  }
  std::cout << "wrote " << out << "/log.csv, metrics.json" << (opt.plots ? ", plots" : "")
            << (opt.render ? ", frames/" : "") << "\n";
  return result.metrics.nan_commands > 0 ? 2 : 0;
}

const bool registered = slung::app::registerCommand(
    {"sim", "Run a scenario on the MuJoCo plant (default: the figure-8 under slung's MPC)",
     [](CLI::App& sub) -> slung::app::RunFn {
       auto opt = std::make_shared<SimOptions>();
       sub.add_option("scenario", opt->scenario, "scenario file (default: scenarios/mpc_figure8.yaml)");
       sub.add_option("--out", opt->out, "output folder (default: out/<scenario name>)");
       sub.add_flag("--render", opt->render, "write frames of the scene (MuJoCo offscreen, OSMesa) to DIR/frames/");
       sub.add_option("--render-every", opt->render_every, "simulated seconds between frames (default 1)")
           ->check(CLI::Range(0.01, 3600.0));
       sub.add_flag("!--no-plots", opt->plots, "skip the PNG plots");
       sub.add_option("--duration", opt->duration, "simulated (served: real) time [s] instead of the scenario's")
           ->check(CLI::Range(0.01, 3600.0));
       sub.add_option("--serve-mavlink", opt->serve_mavlink,
                      "udp://127.0.0.1:PORT or pty://: serve the plant as a PX4 (or ArduCopter) vehicle in real "
                      "time instead of flying the scenario's controller (PORT 0: any free port; pty://: a serial "
                      "port on a new pseudo-terminal, named on the first line)");
       sub.add_option("--autopilot", opt->autopilot, "with --serve-mavlink: px4 (default) or ardupilot")
           ->check(CLI::IsMember({"px4", "ardupilot"}));
       sub.add_option("--guid-options", opt->guid_options,
                      "with --serve-mavlink --autopilot ardupilot: GUID_OPTIONS (default 8: thrust read as thrust)")
           ->check(CLI::Range(0, 65535));
       sub.add_flag("--disarmed", opt->disarmed, "with --serve-mavlink: start disarmed, standing still until armed");
       sub.add_option("--pilot-mode-at", opt->pilot_mode_at,
                      "with --serve-mavlink: the pilot selects OFFBOARD / GUIDED_NOGPS at this time [s]")
           ->check(CLI::Range(0.0, 86400.0));
       sub.add_option("--gcs-target", opt->gcs_target,
                      "with --serve-mavlink: T,X,Y,Z: T s after the take-over a ground station sends slung "
                      "SET_POSITION_TARGET_LOCAL_NED to (X, Y, Z) m ENU")
           ->expected(4)->delimiter(',');
       return [opt] { return runSim(*opt); };
     },
     10});

}  // namespace
