// `slung compare SCENARIO [--out DIR]`: flies the scenario twice on the same MuJoCo plant and
// seed — the MPC stack (filter + sway-free generator + MPC, control/slung_controller.hpp) and
// the SE(3) baseline, both built by sim::makeController exactly as `slung sim` builds
// `controller: mpc` and `controller: se3` — and prints a side-by-side table (settling time, overshoot of UAV and
// payload, peak and residual swing, tracking error, solve times). Writes DIR/mpc/ and DIR/se3/
// (log.csv, metrics.json) and DIR/compare.png with both runs in one plot (scripts/plot_compare.py).
#include "command.hpp"
#include "scripts.hpp"

#include "slung/model/helpers.hpp"
#include "slung/sim/controller_factory.hpp"
#include "slung/sim/outputs.hpp"
#include "slung/sim/runner.hpp"
#include "slung/sim/scenario_yaml.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

namespace {

struct CompareOptions {
  std::string scenario;
  std::string out;
  bool plots = true;
};

/// Largest swing over the last `window` seconds of the log [rad].
double residualSwing(const std::vector<slung::sim::LogRow>& log, double window) {
  if (log.empty()) return 0.0;
  const double t_end = log.back().t;
  double m = 0.0;
  for (const auto& r : log)
    if (r.t >= t_end - window) m = std::max(m, slung::model::swing(r.phi_l, r.theta_l));
  return m;
}

std::string fmtOpt(const std::optional<double>& v) {
  if (!v) return "never";
  char b[32];
  std::snprintf(b, sizeof b, "%.2f", *v);
  return b;
}

int runCompare(const CompareOptions& opt) {
  namespace fs = std::filesystem;
  const slung::sim::ScenarioFile file = slung::sim::loadScenario(opt.scenario);
  const slung::sim::Scenario& s = file.scenario;
  const std::string out = opt.out.empty() ? (fs::path("out") / ("compare_" + s.name)).string() : opt.out;

  // The simulator's own factory, so that each half equals `slung sim` with `controller: mpc` /
  // `controller: se3` on this file (same settings: vehicle file sections, planner, budget).
  const slung::sim::ControllerContext context = slung::sim::contextFor(file);
  const std::unique_ptr<slung::control::Controller> mpc_ptr = slung::sim::makeController("mpc", context);
  const std::unique_ptr<slung::control::Controller> se3_ptr = slung::sim::makeController("se3", context);
  slung::control::Controller& mpc = *mpc_ptr;
  slung::control::Controller& se3 = *se3_ptr;

  std::cout << "slung compare: " << s.name << " (" << opt.scenario << "), " << s.duration
            << " s, seed " << s.seed << "\n";
  const slung::sim::Result a = slung::sim::runScenario(s, mpc);
  const slung::sim::Result b = slung::sim::runScenario(s, se3);
  slung::sim::writeRunFiles((fs::path(out) / "mpc").string(), a);
  slung::sim::writeRunFiles((fs::path(out) / "se3").string(), b);

  const double window = std::min(5.0, 0.2 * s.duration);
  std::printf("%-28s %12s %12s\n", "", "mpc", "se3");
  std::printf("%-28s %12s %12s\n", "settling time [s]", fmtOpt(a.metrics.settle_time).c_str(),
              fmtOpt(b.metrics.settle_time).c_str());
  std::printf("%-28s %12.3f %12.3f\n", "overshoot UAV [m]", a.metrics.overshoot_uav, b.metrics.overshoot_uav);
  std::printf("%-28s %12.3f %12.3f\n", "overshoot payload [m]", a.metrics.overshoot_payload,
              b.metrics.overshoot_payload);
  std::printf("%-28s %12.3f %12.3f\n", "peak swing [rad]", a.metrics.swing_max, b.metrics.swing_max);
  std::printf("%-28s %12.4f %12.4f\n", "residual swing, last s [rad]", residualSwing(a.log, window),
              residualSwing(b.log, window));
  std::printf("%-28s %12.3f %12.3f\n", "tracking error mean [m]", a.metrics.pos_err_mean, b.metrics.pos_err_mean);
  std::printf("%-28s %12.3f %12.3f\n", "tracking error max [m]", a.metrics.pos_err_max, b.metrics.pos_err_max);
  std::printf("%-28s %12.0f %12s\n", "MPC solve median [us]", a.metrics.mpc_solve_us_median.value_or(0.0), "-");
  std::printf("%-28s %12.0f %12s\n", "MPC solve max [us]", a.metrics.mpc_solve_us_max.value_or(0.0), "-");
  std::printf("(residual swing: largest swing over the last %.1f s)\n", window);
  if (opt.plots) {
    const std::string why = slung::app::runScript("plot_compare.py", {out, s.name + ": mpc vs se3"}, true);
    if (!why.empty()) std::cerr << "slung compare: warning: no plot (python3/matplotlib): " << why << "\n";
  }
  std::cout << "wrote " << out << "/mpc, " << out << "/se3" << (opt.plots ? ", compare.png" : "") << "\n";
  return a.metrics.nan_commands + b.metrics.nan_commands > 0 ? 2 : 0;
}

const bool registered = slung::app::registerCommand(
    {"compare", "Fly a scenario with the MPC stack and with the SE(3) baseline; side-by-side table",
     [](CLI::App& sub) -> slung::app::RunFn {
       auto opt = std::make_shared<CompareOptions>();
       sub.add_option("scenario", opt->scenario, "scenario file, e.g. scenarios/long_cable_step.yaml")
           ->required();
       sub.add_option("--out", opt->out, "output folder (default: out/compare_<scenario name>)");
       sub.add_flag("!--no-plots", opt->plots, "skip the comparison plot");
       return [opt] { return runCompare(*opt); };
     }});

}  // namespace
