// `slung report [--out DIR]`: regenerates docs/results.md and its figures from runs it makes now.
// It flies every shipped scenario (`slung sim`, as child processes, --jobs at a time), the
// comparison with the SE(3) baseline (`slung compare`), plans the shipped plan files (the
// generator in-process), times the QP solver (`slung bench qp`) and measures the Euler-vs-ZOH
// prediction error, then writes DIR/results.md with every table built from the metrics.json,
// log.csv and JSON lines of those runs, and the plots into DIR/figures/. The stamp names the
// machine and the compiler, never a commit. The runs' own files stay in --work.
#include "child_process.hpp"
#include "command.hpp"
#include "machine_stamp.hpp"
#include "plan_file.hpp"
#include "scripts.hpp"

#include "slung/control/trajectory_generator.hpp"
#include "slung/io/vehicle_yaml.hpp"
#include "slung/model/discretization.hpp"
#include "slung/model/dynamics.hpp"
#include "slung/model/helpers.hpp"
#include "slung/model/linearization.hpp"
#include "slung/model/prediction_error.hpp"
#include "slung/sim/log.hpp"
#include "slung/sim/scenario_yaml.hpp"

#include <Eigen/Eigenvalues>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

struct ReportOptions {
  std::string out;                     // default: <repository>/docs
  std::string work = "out/report";
  std::vector<std::string> scenarios;  // default: every scenarios/*.yaml
  unsigned jobs = 2;
  bool compare = true, plans = true, bench = true;
};

// Scenarios whose plots are shown, and which plots (scripts/plot_run.py's file names).
const std::map<std::string, std::vector<std::string>> kFeaturedPlots = {
    {"mpc_figure8", {"path", "positions", "payload_angles"}},
    {"mpc_impulse", {"payload_angles"}},
    {"estimator_impulse", {"payload_angles"}},
    {"mpc_wind", {"positions"}},
};
// Scenarios flown by `slung compare` (slung against the SE(3) baseline).
const std::vector<std::string> kComparisons = {"long_cable_step"};
// The thesis's Table 6.1 (figure-8, means): what mpc_figure8 is held against.
const std::vector<std::pair<std::string, double>> kThesisTable61 = {
    {"tg_err_mean", 0.296}, {"pos_err_mean", 0.427}, {"pos_err_ref_mean", 0.194},
    {"swing_mean", 0.183},  {"est_err_mean", 0.047}};

// ---- formatting ------------------------------------------------------------------------------

std::string fixed(double v, int decimals) {
  char b[64];
  std::snprintf(b, sizeof b, "%.*f", decimals, v);
  return b;
}

// A metrics.json value: "–" when null or absent (or `null_text`).
std::string num(const json& j, const std::string& key, int decimals, const std::string& null_text = "–") {
  if (!j.contains(key) || j[key].is_null()) return null_text;
  return fixed(j[key].get<double>(), decimals);
}

bool hasValue(const json& j, const std::string& key) { return j.contains(key) && !j[key].is_null(); }

json readJson(const fs::path& p) {
  std::ifstream f(p);
  if (!f) throw std::runtime_error("cannot read " + p.string());
  return json::parse(f);
}

// The last line of a child's output that parses as a JSON object (`slung bench qp` prints one).
json lastJsonLine(const fs::path& log) {
  std::ifstream f(log);
  json found;
  for (std::string line; std::getline(f, line);) {
    if (line.empty() || line.front() != '{') continue;
    try {
      found = json::parse(line);
    } catch (const json::exception&) {
    }
  }
  if (found.is_null()) throw std::runtime_error("no JSON result in " + log.string());
  return found;
}

// ---- where things are -----------------------------------------------------------------------

// The folder holding scenarios/, plans/ and docs/: the source tree of this build, or the
// installed share/slung.
fs::path findRoot() {
  std::vector<fs::path> candidates;
  if (const std::string exe = slung::app::executablePath(); !exe.empty()) {
    const fs::path bin = fs::path(exe).parent_path();
    candidates.push_back(bin / "../..");
    candidates.push_back(bin / "../share/slung");
  }
  candidates.emplace_back(SLUNG_SOURCE_DIR);
  for (const auto& c : candidates) {
    std::error_code ec;
    if (fs::is_directory(c / "scenarios", ec)) return c.lexically_normal();
  }
  throw std::runtime_error("slung report: no scenarios/ folder found next to the executable or in " +
                           std::string(SLUNG_SOURCE_DIR));
}

std::vector<fs::path> yamlFiles(const fs::path& dir) {
  std::vector<fs::path> files;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec))
    if (e.path().extension() == ".yaml") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  return files;
}

// ---- the runs -------------------------------------------------------------------------------

struct ScenarioRun {
  fs::path file;
  std::string name;        // file stem: what a user types
  std::string controller;  // the scenario's controller
  double duration = 0.0;
  fs::path dir;            // the run's log.csv, metrics.json, plots
  bool plots = false;
  int exit_code = 0;
  json metrics;
};

struct CompareRun {
  std::string name;
  fs::path file, dir;
  double duration = 0.0;
  int exit_code = 0;
  json mpc, se3;
  double residual_mpc = 0.0, residual_se3 = 0.0, window = 0.0;
};

struct BenchRun {
  std::string label;
  std::vector<std::string> args;  // after `slung bench qp`
  int exit_code = 0;
  json result;
};

// Largest swing over the last `window` seconds of a log.csv [rad] (as `slung compare` prints).
double residualSwing(const fs::path& log, double window) {
  const slung::sim::CsvTable t = slung::sim::readCsv(log.string());
  const auto& time = t.column("t");
  const auto& phi = t.column("phi_l");
  const auto& theta = t.column("theta_l");
  if (time.empty()) return 0.0;
  double m = 0.0;
  for (std::size_t i = 0; i < time.size(); ++i)
    if (time[i] >= time.back() - window) m = std::max(m, slung::model::swing(phi[i], theta[i]));
  return m;
}

void copyFigure(const fs::path& from, const fs::path& to, std::vector<std::string>& missing) {
  std::error_code ec;
  if (!fs::exists(from, ec)) {
    missing.push_back(from.string());
    return;
  }
  fs::copy_file(from, to, fs::copy_options::overwrite_existing, ec);
  if (ec) missing.push_back(from.string() + " (" + ec.message() + ")");
}

// ---- sections -------------------------------------------------------------------------------

void writeScenarioTables(std::ostream& md, const std::vector<ScenarioRun>& runs) {
  md << "## Scenarios\n"
        "Every file of `scenarios/`, flown once at its shipped seed. Reproduce one with\n"
        "`build/bin/slung sim scenarios/NAME.yaml`; the figures are its `metrics.json`\n"
        "([file-formats.md](file-formats.md#metricsjson) says what each means).\n\n"
        "### Tracking\n"
        "| scenario | controller | pos. error mean / max [m] | swing mean / max [rad] | settle [s] | "
        "overshoot UAV / payload [m] | real time |\n|---|---|---|---|---|---|---|\n";
  for (const auto& r : runs) {
    const json& m = r.metrics;
    md << "| `" << r.name << "` | " << r.controller << " | " << num(m, "pos_err_mean", 3) << " / "
       << num(m, "pos_err_max", 3) << " | " << num(m, "swing_mean", 3) << " / " << num(m, "swing_max", 3)
       << " | " << num(m, "settle_time", 2, "never") << " | " << num(m, "overshoot_uav", 3) << " / "
       << num(m, "overshoot_payload", 3) << " | " << num(m, "real_time_factor", 1) << "× |\n";
  }
  md << "\n### Estimation\n"
        "The payload-angle error of the Kalman filter (in the MPC, or beside the baseline when the\n"
        "scenario has an `estimator:` section); convergence after the first knock on the payload,\n"
        "in pendulum periods T_l.\n\n"
        "| scenario | controller | est. error mean / max [rad] | converged after [T_l] |\n|---|---|---|---|\n";
  for (const auto& r : runs) {
    if (!hasValue(r.metrics, "est_err_mean")) continue;
    md << "| `" << r.name << "` | " << r.controller << " | " << num(r.metrics, "est_err_mean", 3) << " / "
       << num(r.metrics, "est_err_max", 3) << " | " << num(r.metrics, "est_converge_time", 2) << " |\n";
  }
  md << "\n### MPC and generator\n"
        "| scenario | controller | generator vs target [m] | UAV vs generator mean [m] | "
        "MPC solve median / max [µs] | longest plan [ms] |\n|---|---|---|---|---|---|\n";
  for (const auto& r : runs) {
    if (!hasValue(r.metrics, "tg_err_mean") && !hasValue(r.metrics, "mpc_solve_us_median")) continue;
    md << "| `" << r.name << "` | " << r.controller << " | " << num(r.metrics, "tg_err_mean", 3) << " | "
       << num(r.metrics, "pos_err_ref_mean", 3) << " | " << num(r.metrics, "mpc_solve_us_median", 0)
       << " / " << num(r.metrics, "mpc_solve_us_max", 0) << " | " << num(r.metrics, "tg_solve_ms_max", 1)
       << " |\n";
  }
  md << "\nSolve and plan times are wall times inside the simulation, on the machine of the stamp\n"
        "above, with the other runs of the report beside them.\n";

  const auto f8 = std::find_if(runs.begin(), runs.end(), [](const ScenarioRun& r) { return r.name == "mpc_figure8"; });
  if (f8 != runs.end()) {
    md << "\n### Figure-8 against the thesis\n"
          "`mpc_figure8` (slung's controller with its filter) against the means of the thesis's\n"
          "Table 6.1.\n\n| metric | slung | thesis |\n|---|---|---|\n";
    for (const auto& [key, thesis] : kThesisTable61)
      md << "| `" << key << "` | " << num(f8->metrics, key, 3) << " | " << fixed(thesis, 3) << " |\n";
  }

  bool any = false;
  for (const auto& r : runs) {
    const auto it = kFeaturedPlots.find(r.name);
    if (it == kFeaturedPlots.end() || !r.plots) continue;
    if (!any) md << "\n### Plots\n";
    any = true;
    md << "`" << r.name << "`:\n\n";
    for (const auto& plot : it->second)
      md << "![" << r.name << " " << plot << "](figures/" << r.name << "_" << plot << ".png)\n";
    md << "\n";
  }
}

void writeComparisons(std::ostream& md, const std::vector<CompareRun>& runs) {
  md << "\n## Comparison with the SE(3) baseline\n"
        "The same scenario, plant and seed flown by slung (`controller: mpc`) and by the SE(3)\n"
        "baseline (`controller: se3`), as `slung compare` does.\n";
  for (const auto& c : runs) {
    md << "\n`build/bin/slung compare scenarios/" << c.name << ".yaml`:\n\n"
       << "| | slung | SE(3) |\n|---|---|---|\n"
       << "| settling time [s] | " << num(c.mpc, "settle_time", 2, "never") << " | "
       << num(c.se3, "settle_time", 2, "never") << " |\n"
       << "| overshoot UAV [m] | " << num(c.mpc, "overshoot_uav", 3) << " | " << num(c.se3, "overshoot_uav", 3) << " |\n"
       << "| overshoot payload [m] | " << num(c.mpc, "overshoot_payload", 3) << " | "
       << num(c.se3, "overshoot_payload", 3) << " |\n"
       << "| peak swing [rad] | " << num(c.mpc, "swing_max", 3) << " | " << num(c.se3, "swing_max", 3) << " |\n"
       << "| largest swing over the last " << fixed(c.window, 1) << " s [rad] | " << fixed(c.residual_mpc, 4)
       << " | " << fixed(c.residual_se3, 4) << " |\n"
       << "| tracking error mean / max [m] | " << num(c.mpc, "pos_err_mean", 3) << " / "
       << num(c.mpc, "pos_err_max", 3) << " | " << num(c.se3, "pos_err_mean", 3) << " / "
       << num(c.se3, "pos_err_max", 3) << " |\n\n"
       << "![" << c.name << ": slung vs SE(3)](figures/compare_" << c.name << ".png)\n";
  }
}

struct PlanRow {
  std::string name;
  slung::app::PlanSummary summary;
  int horizon = 0;
  double step = 0.0, last_arrival = 0.0, last_due = 0.0, cold_median_ms = 0.0;
  bool plot = false;
};

PlanRow planOne(const fs::path& file, const fs::path& work, const fs::path& figures) {
  using slung::control::TrajectoryGenerator;
  const slung::app::PlanInput in = slung::app::loadPlanInput(file.string());
  TrajectoryGenerator tg(in.vehicle, in.settings);
  if (!tg.setWaypoints(in.waypoints, in.start_time))
    throw std::runtime_error(file.string() + ": rejected waypoints: " + tg.lastError());
  slung::model::State x0 = slung::model::State::Zero();
  x0.head<3>() = in.start;
  // Cold plans (waypoints re-set each time); the last one is the plan reported.
  std::vector<double> cold;
  slung::control::PlanInfo info;
  for (int r = 0; r < 10; ++r) {
    tg.setWaypoints(in.waypoints, in.start_time);
    info = tg.plan(in.start_time, x0);
    if (!info.ok()) throw std::runtime_error(file.string() + ": planning failed");
    cold.push_back(info.plan_time);
  }
  std::sort(cold.begin(), cold.end());
  PlanRow row;
  row.name = file.stem().string();
  row.summary = slung::app::summarise(tg);
  row.horizon = tg.settings().horizon;
  row.step = info.step;
  row.last_due = tg.waypoints().back().t;
  row.last_arrival = tg.arrivalTimes().back();
  row.cold_median_ms = 1e3 * cold[cold.size() / 2];
  const fs::path csv = work / (row.name + ".csv");
  slung::app::writePlanCsv(tg, csv.string());
  row.plot = slung::app::runScript("plot_plan.py",
                                   {csv.string(), (figures / ("plan_" + row.name + ".png")).string(),
                                    "slung plan: " + row.name},
                                   true)
                 .empty();
  return row;
}

void writePlans(std::ostream& md, const std::vector<PlanRow>& rows) {
  md << "\n## Trajectory generator\n"
        "The generator alone on the shipped plan files (thesis 6.3 and 6.4.1); reproduce with\n"
        "`build/bin/slung plan plans/NAME.yaml` (`--bench 10` for the timing). A waypoint that\n"
        "cannot be reached in time is re-timed: \"arrival\" is when the plan gets there.\n\n"
        "| plan | N × T | peak swing [rad] | peak tilt θ, φ [rad] | max \\|vx\\|, \\|vy\\| [m/s] | "
        "last waypoint due / arrival [s] | error at arrival [m] | cold plan, median of 10 [ms] |\n"
        "|---|---|---|---|---|---|---|---|\n";
  for (const auto& r : rows) {
    md << "| `" << r.name << "` | " << r.horizon << " × " << fixed(r.step, 3) << " s | "
       << fixed(r.summary.max_swing, 3) << " | " << fixed(r.summary.max_tilt, 3) << " | "
       << fixed(r.summary.max_speed_axis, 3) << " | " << fixed(r.last_due, 2) << " / "
       << fixed(r.last_arrival, 2) << " | " << fixed(r.summary.arrival_error_retimed.back(), 3) << " | "
       << fixed(r.cold_median_ms, 1) << " |\n";
  }
  md << "\n";
  for (const auto& r : rows)
    if (r.plot) md << "![plan " << r.name << "](figures/plan_" << r.name << ".png)\n";
}

void writeBench(std::ostream& md, const std::vector<BenchRun>& runs) {
  md << "\n## OCP-QP solver\n"
        "`slung bench qp` on the shipped N = 100 MPC problem (`tests/qp/data/uav_payload_N100.json`);\n"
        "times are per solve, wall clock, median / min / max over the runs. \"Warm\" is a closed\n"
        "loop on the nominal model (apply u_0, shift, warm start), per step.\n\n"
        "| case | command | iterations | median [ms] | min [ms] | max [ms] | warm step median [ms] | "
        "warm iterations (mean) | warm steps not solved |\n|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& b : runs) {
    const json& r = b.result;
    std::string cmd = "`slung bench qp";
    for (const auto& a : b.args) cmd += " " + a;
    cmd += "`";
    md << "| " << b.label << " | " << cmd << " | " << r.value("iterations", 0) << " | "
       << fixed(r.value("median_us", 0.0) / 1e3, 3) << " | " << fixed(r.value("min_us", 0.0) / 1e3, 3) << " | "
       << fixed(r.value("max_us", 0.0) / 1e3, 3) << " | ";
    if (r.contains("receding")) {
      const json& w = r["receding"];
      md << fixed(w.value("median_us", 0.0) / 1e3, 3) << " | " << fixed(w.value("mean_iterations", 0.0), 2)
         << " | " << w.value("not_solved", 0) << " |\n";
    } else {
      md << "– | – | – |\n";
    }
  }
  md << "\nThe solver's objective on this problem: "
     << (runs.empty() ? std::string("–") : fixed(runs.front().result.value("objective", 0.0), 6))
     << " (HPIPM: 171825.152525).\n";
}

void writeModel(std::ostream& md, const fs::path& vehicle_file) {
  using namespace slung::model;
  const VehicleParams p = slung::io::loadVehicleParams(vehicle_file.string());
  const Dynamics model(p);
  const LinearModel lin = hoverLinearization(p);
  constexpr double kDt = 0.05;
  constexpr int kSteps = 100;
  constexpr double kSwing = 0.2;
  State x0 = State::Zero();
  x0(ix::THETA_L) = kSwing;
  x0(ix::PHI_L) = -0.5 * kSwing;
  md << "\n## Model\n"
        "Prediction error of the discretised hover model against RK4 of the nonlinear model, for\n"
        "the shipped vehicle, T = 50 ms, from θ_l = 0.2, φ_l = −0.1 rad at rest under hover thrust;\n"
        "reproduce with `build/bin/slung info` ([model.md](model.md)).\n\n"
        "| method | 1 step: position [m] | 1 step: angles [rad] | max over 100 steps: position [m] | "
        "max over 100 steps: angles [rad] | spectral radius |\n|---|---|---|---|---|---|\n";
  for (Discretization d : {Discretization::Euler, Discretization::ZeroOrderHold}) {
    const DiscreteModel dm = discretize(lin, kDt, d);
    const PredictionComparison c = comparePrediction(model, dm, x0, hoverInput(p), kSteps);
    const double rho = Eigen::EigenSolver<Eigen::Matrix<double, ix::N, ix::N>>(dm.A, false)
                           .eigenvalues().cwiseAbs().maxCoeff();
    char b[200];
    std::snprintf(b, sizeof b, "| %s%s | %.1e | %.1e | %.1e | %.1e | %.4f |\n", std::string(toString(d)).c_str(),
                  d == kDefaultDiscretization ? " (default)" : "", c.one_step.position, c.one_step.angles,
                  c.n_steps.position, c.n_steps.angles, rho);
    md << b;
  }
}

// ---- the command ----------------------------------------------------------------------------

// The 1-minute load average (/proc/loadavg), "?" if unreadable: timings depend on it.
std::string loadAverage() {
  std::ifstream f("/proc/loadavg");
  std::string first;
  return (f >> first) ? first : std::string("?");
}

std::string today() {
  const std::time_t now = std::time(nullptr);
  char b[32];
  std::strftime(b, sizeof b, "%Y-%m-%d", std::gmtime(&now));
  return b;
}

int runReport(const ReportOptions& opt) {
  const auto t_start = std::chrono::steady_clock::now();
  const std::string load_start = loadAverage();
  const fs::path root = findRoot();
  const fs::path out = opt.out.empty() ? root / "docs" : fs::path(opt.out);
  const fs::path work = opt.work;
  const fs::path figures = out / "figures";
  const std::string self = slung::app::executablePath();
  if (self.empty()) throw std::runtime_error("slung report: cannot find its own executable (/proc/self/exe)");
  for (const auto& d : {out, figures, work / "scenarios", work / "compare", work / "plans", work / "bench"})
    fs::create_directories(d);

  // Scenarios, loaded here first so that a bad file stops the report before any run.
  std::vector<ScenarioRun> runs;
  const std::vector<fs::path> files = opt.scenarios.empty()
                                          ? yamlFiles(root / "scenarios")
                                          : std::vector<fs::path>(opt.scenarios.begin(), opt.scenarios.end());
  for (const auto& f : files) {
    const slung::sim::ScenarioFile sf = slung::sim::loadScenario(f.string());
    ScenarioRun r;
    r.file = f;
    r.name = f.stem().string();
    r.controller = sf.scenario.controller;
    r.duration = sf.scenario.duration;
    r.dir = work / "scenarios" / r.name;
    r.plots = kFeaturedPlots.count(r.name) > 0;
    runs.push_back(std::move(r));
  }
  std::vector<CompareRun> compares;
  if (opt.compare) {
    for (const auto& name : kComparisons) {
      CompareRun c;
      c.name = name;
      c.file = root / "scenarios" / (name + ".yaml");
      c.dir = work / "compare" / name;
      c.duration = slung::sim::loadScenario(c.file.string()).scenario.duration;
      compares.push_back(std::move(c));
    }
  }

  // Runs: one child per scenario or comparison, --jobs at a time; longest first.
  struct Job {
    std::vector<std::string> argv;
    fs::path log;
    int* exit_code;
    double cost;
  };
  std::vector<Job> jobs;
  for (auto& r : runs) {
    std::vector<std::string> a = {self, "sim", r.file.string(), "--out", r.dir.string()};
    if (!r.plots) a.push_back("--no-plots");
    jobs.push_back({a, work / "scenarios" / (r.name + ".txt"), &r.exit_code, r.duration});
  }
  for (auto& c : compares)
    jobs.push_back({{self, "compare", c.file.string(), "--out", c.dir.string()},
                    work / "compare" / (c.name + ".txt"), &c.exit_code, 2.0 * c.duration});
  std::stable_sort(jobs.begin(), jobs.end(), [](const Job& a, const Job& b) { return a.cost > b.cost; });
  std::cout << "slung report: " << runs.size() << " scenarios, " << compares.size() << " comparisons, "
            << opt.jobs << " at a time; output in " << work.string() << std::endl;
  for (const auto& j : jobs) fs::remove(j.log);
  slung::app::forEachParallel(jobs.size(), opt.jobs, [&](std::size_t i) {
    *jobs[i].exit_code = slung::app::runChild(jobs[i].argv, jobs[i].log.string());
  });
  std::vector<std::string> failed;
  for (const auto& j : jobs)
    if (*j.exit_code != 0) failed.push_back(j.log.string() + " (exit status " + std::to_string(*j.exit_code) + ")");
  if (!failed.empty()) {
    std::cerr << "slung report: runs failed, see:\n";
    for (const auto& f : failed) std::cerr << "  " << f << "\n";
    return 1;
  }

  std::vector<std::string> missing;
  for (auto& r : runs) {
    r.metrics = readJson(r.dir / "metrics.json");
    const auto it = kFeaturedPlots.find(r.name);
    if (it != kFeaturedPlots.end())
      for (const auto& plot : it->second)
        copyFigure(r.dir / (plot + ".png"), figures / (r.name + "_" + plot + ".png"), missing);
  }
  for (auto& c : compares) {
    c.mpc = readJson(c.dir / "mpc" / "metrics.json");
    c.se3 = readJson(c.dir / "se3" / "metrics.json");
    c.window = std::min(5.0, 0.2 * c.duration);  // as `slung compare` prints it
    c.residual_mpc = residualSwing(c.dir / "mpc" / "log.csv", c.window);
    c.residual_se3 = residualSwing(c.dir / "se3" / "log.csv", c.window);
    copyFigure(c.dir / "compare.png", figures / ("compare_" + c.name + ".png"), missing);
  }

  std::vector<PlanRow> plans;
  if (opt.plans) {
    std::cout << "slung report: plans" << std::endl;
    for (const auto& f : yamlFiles(root / "plans")) {
      plans.push_back(planOne(f, work / "plans", figures));
      if (!plans.back().plot) missing.push_back("plan plot " + plans.back().name);
    }
  }

  // The solver alone, after the simulations, so that nothing of the report runs beside it.
  std::vector<BenchRun> bench;
  if (opt.bench) {
    std::cout << "slung report: solver benchmarks" << std::endl;
    auto add = [&](std::string label, std::vector<std::string> args) {
      BenchRun b;
      b.label = std::move(label);
      b.args = std::move(args);
      bench.push_back(std::move(b));
    };
    add("cold and warm, N = 100", {"--runs", "200", "--receding", "300"});
    add("cold, N = 250", {"--runs", "50", "--horizon", "250"});
    add("coupled (no split), N = 100", {"--runs", "100", "--receding", "300", "--no-decompose"});
    for (std::size_t i = 0; i < bench.size(); ++i) {
      std::vector<std::string> argv = {self, "bench", "qp"};
      argv.insert(argv.end(), bench[i].args.begin(), bench[i].args.end());
      const fs::path log = work / "bench" / ("qp_" + std::to_string(i) + ".txt");
      fs::remove(log);
      bench[i].exit_code = slung::app::runChild(argv, log.string());
      if (bench[i].exit_code != 0)
        throw std::runtime_error("slung bench qp failed (exit status " + std::to_string(bench[i].exit_code) +
                                 "), see " + log.string());
      bench[i].result = lastJsonLine(log);
    }
  }

  const double minutes =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count() / 60.0;
  const slung::app::MachineStamp m = slung::app::machineStamp();
  std::ostringstream md;
  md << "# Results\n\n"
        "Generated by `build/bin/slung report` (" << fixed(minutes, 1) << " min); do not edit by hand:\n"
        "run it again to regenerate this page and `figures/`. Every table is built from the runs it\n"
        "made.\n\n"
     << "- Machine: " << m.cpu << ", " << m.cores << " hardware threads, " << m.os << "\n"
     << "- Compiler: " << m.compiler << ", " << m.build << "\n"
     << "- Date: " << today() << "\n"
     << "- Runs: " << opt.jobs << " at a time; load average (1 min) " << load_start << " at the start, "
     << loadAverage() << " at the end\n\n";
  writeScenarioTables(md, runs);
  if (opt.compare) writeComparisons(md, compares);
  if (opt.plans) writePlans(md, plans);
  if (opt.bench) writeBench(md, bench);
  const std::string vehicle = slung::io::findDefaultVehicleFile(root.string(), self);
  if (!vehicle.empty()) writeModel(md, vehicle);

  const fs::path results = out / "results.md";
  std::ofstream f(results);
  if (!f) throw std::runtime_error("cannot write " + results.string());
  f << md.str();
  f.close();
  if (!f) throw std::runtime_error("writing " + results.string() + " failed");
  for (const auto& x : missing) std::cerr << "slung report: warning: no figure: " << x << "\n";
  std::cout << "wrote " << results.string() << " and " << figures.string() << "/ in " << fixed(minutes, 1)
            << " min\n";
  return 0;
}

const bool registered = slung::app::registerCommand(
    {"report", "Fly the shipped scenarios, plans and benchmarks; rewrite docs/results.md and its figures",
     [](CLI::App& sub) -> slung::app::RunFn {
       auto opt = std::make_shared<ReportOptions>();
       sub.add_option("--out", opt->out, "folder of results.md and figures/ (default: the repository's docs/)");
       sub.add_option("--work", opt->work, "folder for the runs' own files")->capture_default_str();
       sub.add_option("--scenario", opt->scenarios, "fly only these scenario files (repeatable)");
       sub.add_option("--jobs,-j", opt->jobs, "simulations run at a time")
           ->check(CLI::Range(1u, 64u))
           ->capture_default_str();
       sub.add_flag("!--no-compare", opt->compare, "skip the comparison with the SE(3) baseline");
       sub.add_flag("!--no-plans", opt->plans, "skip the trajectory generator's plans");
       sub.add_flag("!--no-bench", opt->bench, "skip the solver benchmarks");
       return [opt] { return runReport(*opt); };
     }});

}  // namespace
