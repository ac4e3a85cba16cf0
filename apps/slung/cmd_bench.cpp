// `slung bench qp [FILE.json] [--runs R] [--receding STEPS] [--horizon N] [--no-decompose]
// [--no-simd-pairs] [--reread-matrices]
// [--mu0 M] [--tol T] [--tol-stat T] [--warm-start-min M]`: times the OCP-QP solver on a problem
// file (slung/io/qp_problem_json.hpp; default: the shipped N = 100 UAV + payload MPC problem,
// data/qp/uav_payload_N100.json of the build or install tree) and prints one JSON line. Cold solves: median/min/max over R runs. --receding:
// a closed loop on the nominal model (apply u_0, shift, warm start) with per-step median/max;
// only x0 changes, so each step tells the solver so (DataChange::VectorsOnly) unless
// --reread-matrices.
// --horizon N rebuilds the problem for horizon N with T = 2.5·2π·sqrt(l/g)/N (exact ZOH).
// --no-decompose solves the coupled problem (OcpQpSettings::decompose = false); --no-simd-pairs
// solves the split path's sub-problems one after the other (OcpQpSettings::simd_pairs = false). The other
// options override the OcpQpSettings field of the same name (--tol: all four tolerances).
// Every time is given twice: wall clock (median_us, ...) and the thread's CPU time (cpu_median_us,
// ...), which a loaded machine's preemption does not inflate.
#include "command.hpp"

#include "slung/io/qp_problem_json.hpp"
#include "slung/qp/ocp_qp_solver.hpp"

#include <nlohmann/json.hpp>

#include <time.h>

#include <algorithm>
#include <chrono>
#include <iostream>
#include <numeric>
#include <string>
#include <vector>

namespace {

struct Options {
  std::string file;  // empty: the shipped reference problem
  int runs = 200;
  int receding = 0;
  int horizon = 0;
  double mu0 = slung::qp::OcpQpSettings{}.mu0;
  double tol = 0.0;       // 0: the defaults
  double tol_stat = 0.0;  // 0: the default (or --tol)
  double warm_start_min = slung::qp::OcpQpSettings{}.warm_start_min;
  bool no_decompose = false;
  bool no_simd_pairs = false;
  bool reread_matrices = false;  // receding steps with DataChange::Any
};

struct Stats {
  double median = 0, min = 0, max = 0, mean = 0;
};

Stats stats(std::vector<double> v) {
  Stats s;
  if (v.empty()) return s;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  s.median = n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
  s.min = v.front();
  s.max = v.back();
  s.mean = std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(n);
  return s;
}

double microseconds(std::chrono::steady_clock::duration d) {
  return std::chrono::duration<double, std::micro>(d).count();
}

/// CPU time of the calling thread [µs] (POSIX CLOCK_THREAD_CPUTIME_ID).
double threadCpuMicroseconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return 1e6 * static_cast<double>(ts.tv_sec) + 1e-3 * static_cast<double>(ts.tv_nsec);
}

int runQp(const Options& o) {
  using namespace slung::qp;
  using Clock = std::chrono::steady_clock;
  std::string file = o.file;
  if (file.empty()) {
    file = slung::io::findReferenceQpProblem(slung::app::executablePath(), SLUNG_SOURCE_DIR);
    if (file.empty())
      throw std::runtime_error(
          "no problem file given and the shipped data/qp/uav_payload_N100.json was not found "
          "beside the program; pass FILE.json");
  }
  const OcpQp qp0 = slung::io::loadQpProblem(file, o.horizon);
  if (const InputCheck c = checkData(qp0); !c.ok())
    throw std::runtime_error(file + ": " + c.message);
  OcpQpSettings set;
  set.mu0 = o.mu0;
  set.decompose = !o.no_decompose;
  set.simd_pairs = !o.no_simd_pairs;
  set.warm_start_min = o.warm_start_min;
  if (o.tol > 0) set.tol_stat = set.tol_eq = set.tol_ineq = set.tol_comp = o.tol;
  if (o.tol_stat > 0) set.tol_stat = o.tol_stat;
  requireValid(set);
  OcpQpSolver solver(qp0.dims, set);
  OcpQpSolution sol(qp0.dims);
  solver.prepare(qp0);  // setup: find the independent sub-problems, size their workspaces

  // Cold solves (a few untimed first, to warm the caches).
  SolveInfo info;
  for (int i = 0; i < std::min(o.runs, 5); ++i) info = solver.solve(qp0, sol);
  std::vector<double> times, cpu_times;
  times.reserve(static_cast<std::size_t>(o.runs));
  cpu_times.reserve(static_cast<std::size_t>(o.runs));
  for (int i = 0; i < o.runs; ++i) {
    const double c0 = threadCpuMicroseconds();
    const auto t0 = Clock::now();
    info = solver.solve(qp0, sol);
    times.push_back(microseconds(Clock::now() - t0));
    cpu_times.push_back(threadCpuMicroseconds() - c0);
  }
  const Stats cold = stats(times), cold_cpu = stats(cpu_times);
  nlohmann::json out = {{"problem", file},
                        {"N", qp0.dims.N},
                        {"nx", qp0.dims.nx},
                        {"nu", qp0.dims.nu},
                        {"runs", o.runs},
                        {"mu0", o.mu0},
                        {"tol_stat", set.tol_stat},
                        {"tol_eq", set.tol_eq},
                        {"median_us", cold.median},
                        {"min_us", cold.min},
                        {"max_us", cold.max},
                        {"cpu_median_us", cold_cpu.median},
                        {"cpu_min_us", cold_cpu.min},
                        {"iterations", info.iterations},
                        {"components", info.components},
                        {"simd_pairs", info.simd_pairs},
                        {"objective", info.objective},
                        {"status", toString(info.status)}};

  if (o.receding > 0) {
    // Closed loop on the nominal model, warm-started from the shifted previous solution.
    OcpQp qp = qp0;
    solver.solve(qp, sol);
    std::vector<double> step_us, step_cpu_us, iters;
    int failures = 0, restarts = 0;
    const DataChange change = o.reread_matrices ? DataChange::Any : DataChange::VectorsOnly;
    for (int step = 0; step < o.receding; ++step) {
      qp.x0 = qp.stage[0].A * qp.x0 + qp.stage[0].B * sol.u[0] + qp.stage[0].b;
      shiftSolution(sol);
      const double c0 = threadCpuMicroseconds();
      const auto t0 = Clock::now();
      const SolveInfo w = solver.solveWarm(qp, sol, change);
      step_us.push_back(microseconds(Clock::now() - t0));
      step_cpu_us.push_back(threadCpuMicroseconds() - c0);
      iters.push_back(w.iterations);
      failures += w.status != SolveStatus::Solved;
      restarts += w.cold_restart;
    }
    const Stats s = stats(step_us), sc = stats(step_cpu_us), it = stats(iters);
    out["receding"] = {{"steps", o.receding},       {"median_us", s.median},
                       {"cpu_median_us", sc.median},
                       {"max_us", s.max},           {"min_us", s.min},
                       {"mean_iterations", it.mean}, {"max_iterations", it.max},
                       {"not_solved", failures},     {"cold_restarts", restarts},
                       {"data_change", o.reread_matrices ? "any" : "vectors_only"}};
  }
  std::cout << out.dump() << "\n";
  return info.status == SolveStatus::Solved ? 0 : 2;
}

const bool registered = slung::app::registerCommand(
    {"bench", "Benchmarks (qp: the OCP-QP solver on a JSON problem)",
     [](CLI::App& sub) -> slung::app::RunFn {
       auto o = std::make_shared<Options>();
       sub.require_subcommand(1);
       CLI::App* qp = sub.add_subcommand("qp", "Time the OCP-QP solver; prints one JSON line");
       qp->add_option("file", o->file,
                      "problem file (default: the shipped data/qp/uav_payload_N100.json, beside the program or in its source tree)")->check(CLI::ExistingFile);
       qp->add_option("--runs", o->runs, "timed cold solves")->check(CLI::Range(1, 1000000));
       qp->add_option("--receding", o->receding, "closed-loop warm-started steps (0: none)")
           ->check(CLI::Range(0, 1000000));
       qp->add_option("--horizon", o->horizon,
                      "rebuild for this horizon, T = 2.5*2*pi*sqrt(l/g)/N (0: the file's N)")
           ->check(CLI::Range(0, 100000));
       qp->add_option("--mu0", o->mu0, "initial barrier of the cold start")->check(CLI::PositiveNumber);
       qp->add_option("--tol", o->tol, "all four termination tolerances")
           ->check(CLI::PositiveNumber);
       qp->add_option("--tol-stat", o->tol_stat, "stationarity tolerance")
           ->check(CLI::PositiveNumber);
       qp->add_option("--warm-start-min", o->warm_start_min,
                      "floor of the warm-started slacks and multipliers")
           ->check(CLI::PositiveNumber);
       qp->add_flag("--no-decompose", o->no_decompose,
                    "solve the coupled problem, not its independent sub-problems");
       qp->add_flag("--no-simd-pairs", o->no_simd_pairs,
                    "solve equal-size sub-problems one after the other, not in SIMD lanes");
       qp->add_flag("--reread-matrices", o->reread_matrices,
                    "receding steps read and check every matrix again (DataChange::Any)");
       return [o, qp] { return qp->parsed() ? runQp(*o) : 1; };
     }});

}  // namespace
